/// A water column on a clamped elastic plate (validation.md section "Water column on a clamped
/// elastic plate"): the two-way FE-SPH coupled check.  The plate (coupling::PlateStructure, a
/// deal.II plane-strain strip of span L and thickness t clamped at both ends) is the bottom of a
/// tank of frictionless water of height H between two free-slip dummy-particle walls at x = 0 and
/// x = L; there are no bottom wall particles: the water sees the plate through the contact model
/// only, and the plate is loaded by the mapped contact reactions.
///
/// Reference, after settling (time averages over the last plateau_fraction of the run):
///  - errors.deflection_rel: the mid-span deflection against Timoshenko beam theory for the
///    clamped-clamped strip under the uniform load q = W / L, W = sum m g the weight of the
///    water particles (plus rho_p g t if the plate has a density):
///      w_mid = q L^4 / (384 D) + q L^2 / (8 kappa G t),  D = E t^3 / (12 (1 - nu^2)),
///    kappa = 5/6 (the shear term is 3.4 % of the bending term at L/t = 20);
///  - errors.deflection_fe_rel: against the same FE model under the uniform pressure q (the
///    coupling's error alone: load transfer and its distribution);
///  - errors.contact_force_rel: |mean downward contact force on the plate - W| / W.
///
/// deal.II's MPI (for Trilinos) is initialised here when the scene is built, unless the program
/// has done it already, and finalised when the scene is destroyed (after the plate).

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>

#include "apps/scene.h"
#include "apps/scene_types/fe_setup.h"
#include "apps/scene_types/water_setup.h"
#include "common/files.h"
#include "coupling/coupled_step.h"
#include "coupling/plate_structure.h"
#include "sph/core/lattice.h"

namespace caisson::app {

namespace {

class ElasticPlateScene : public ParticleScene {
public:
  std::string type() const override { return "elastic_plate"; }

  void declare(ParameterVisitor& v) override {
    {
      Section s(v, "ElasticPlate");
      v.real("water_height", height_, "m", Range::positive(), "Height H of the water column");
      v.real("dx", dx_, "m", Range::positive(),
             "Particle spacing; Plate/span must be a whole number of spacings");
      v.choice("initial_state", initial_,
               {{"preloaded", InitialState::preloaded}, {"flat", InitialState::flat}},
               "preloaded: the plate starts in its static state under the uniform load q = W/L "
               "and the water column rests on it (each particle moved down by the plate's "
               "deflection below it); flat: the plate starts undeformed and the run shows the "
               "coupled settling (a slower start: the column's acoustic mode is excited)");
      v.real("plateau_fraction", plateau_, "-", Range::open_closed(0.0, 1.0),
             "The last fraction of the run over which the deflection and the contact force are "
             "averaged (after settling)");
    }
    {
      Section s(v, "Plate");
      plate_parameters_.declare(v);
    }
    {
      Section s(v, "Water");
      water_.declare(v);
    }
    {
      Section s(v, "Contact");
      contact_.declare(v);
    }
    declare_common(v);
  }

  void check() const override {
    plate_parameters_.check("Plate");
    const double L = plate_parameters_.span;
    const double limit = 0.25 * std::min(L, height_);
    if (dx_ > limit)
      throw_out_of_range("ElasticPlate/dx", dx_, Range::open_closed(0, limit), "m",
                         "at least 4 particles across the span and the height");
    const double n = L / dx_;
    if (std::abs(n - std::round(n)) > 1e-6 * n)
      throw InputError("Parameter 'ElasticPlate/dx' = " + format_real(dx_) +
                       " must divide Plate/span = " + format_real(L) +
                       " into a whole number of particle spacings (the water fills the tank "
                       "from wall to wall); Plate/span / dx = " +
                       format_real(n) + ".");
  }

  void build() override {
    // MPI for deal.II (Trilinos): this scene's alone, unless already up.
    mpi_ = start_mpi(static_cast<unsigned int>(std::max(1, omp_get_max_threads())));

    make_system(dx_, "ElasticPlate/dx");
    auto& sys = *system_;
    const double L = plate_parameters_.span;
    sys.contact = std::make_unique<sph::ContactModel<2>>(contact_, dx_, sys.kernel().support());
    // The lowest water layer at the contact distance above the plate's top face y = 0.
    const double base = sys.contact->contact_distance() - 0.5 * dx_;
    sys.water_model = std::make_unique<sph::WaterModel<2>>(water_, sys.gravity(), base + height_);
    add_hydrostatic_water(sys, sph::lattice_in_box<2>({0.0, base}, {L, base + height_}, dx_), dx_);
    // The tank walls: dummy layers beside the column only, on the water's lattice (no bottom:
    // the plate is the bottom).  Starting at the water's lowest layer, every pair of a water and
    // a wall particle has its mirror pair at swapped heights, so the walls carry no weight.
    const int layers = wall_layers(sys);
    const double top = base + 1.5 * height_;
    const auto left = sph::lattice_in_box<2>({-layers * dx_, base}, {0.0, top}, dx_);
    const auto right = sph::lattice_in_box<2>({L, base}, {L + layers * dx_, top}, dx_);
    add_walls(sys, left, std::vector<sph::Vec<2>>(left.size(), sph::Vec<2>(1.0, 0.0)), dx_,
              sph::WallSlip::free_slip);
    add_walls(sys, right, std::vector<sph::Vec<2>>(right.size(), sph::Vec<2>(-1.0, 0.0)), dx_,
              sph::WallSlip::free_slip);

    water_weight_ = 0;
    for (std::size_t i = 0; i < sys.water->size(); ++i)
      water_weight_ += sys.water->m[i] * gravity_;
    q_water_ = water_weight_ / L;

    // The plate, with ledges under the walls (no particle slips between a wall and the plate).
    plate_ = std::make_unique<coupling::PlateStructure>(plate_parameters_, dx_, layers * dx_);
    if (initial_ == InitialState::preloaded) {
      plate_->preload(q_water_);
      for (auto& x : sys.water->x)
        x[1] -= plate_->deflection_at(x[0]);
    }
    sys.set_structure_surface(plate_->surface());
    sys.initialise();
    const double self_weight = plate_parameters_.elastic.density *
                               -plate_parameters_.elastic.gravity[1] * plate_parameters_.thickness;
    reference_ = coupling::clamped_plate_deflection(plate_parameters_, q_water_ + self_weight);
    reference_bending_ =
        coupling::clamped_plate_deflection(plate_parameters_, q_water_ + self_weight, false);
    reference_fe_ = plate_->uniform_load_deflection(q_water_);
  }

  sph::TimeStepChoice step() override {
    const sph::TimeStepChoice choice = coupling::coupled_step(*system_, *plate_, end_time());
    // Time averages over the plateau: the step's contact force (held over dt) and the
    // deflection after the step.
    if (system_->time() > (1.0 - plateau_) * end_time()) {
      if (sum_dt_ == 0)
        momentum_start_ = water_momentum_y();
      sum_dt_ += choice.dt;
      sum_deflection_ += choice.dt * plate_->mid_deflection();
      sum_force_ += choice.dt * -plate_->contact_resultant().force[1];
      const auto& t = plate_->last_tractions();
      sum_tractions_.resize(t.size(), 0.0);
      for (std::size_t i = 0; i < t.size(); ++i)
        sum_tractions_[i] += choice.dt * t[i];
    }
    ++steps_;
    return choice;
  }

  std::vector<OutputMesh> output_meshes() const override {
    return {outline_mesh("plate", plate_->surface())};
  }

  std::vector<std::string> columns() const override {
    return {"mid_deflection", "reference_deflection", "contact_force", "water_weight",
            "contacts",       "kinetic_energy"};
  }

  std::vector<double> values() override {
    return {plate_->mid_deflection(),
            reference_,
            -plate_->contact_resultant().force[1],
            water_weight_,
            static_cast<double>(system_->contacts().size()),
            Motion().add(*system_->water).kinetic_energy};
  }

  void finish(const std::string& out_dir, Json& summary) override {
    const double w = sum_dt_ > 0 ? sum_deflection_ / sum_dt_ : NAN;
    const double f = sum_dt_ > 0 ? sum_force_ / sum_dt_ : NAN;
    summary["mid_deflection"] = w;
    summary["reference_deflection"] = reference_;
    summary["reference_deflection_euler_bernoulli"] = reference_bending_;
    summary["fe_reference_deflection"] = reference_fe_;
    summary["contact_force"] = f;
    summary["water_weight"] = water_weight_;
    summary["load_q"] = q_water_;
    // The water's momentum balance over the plateau, dP/dt = F_plate + F_walls - W: the mean
    // vertical force of the walls on the water follows from the measured momentum change.
    const double momentum_rate =
        sum_dt_ > 0 ? (water_momentum_y() - momentum_start_) / sum_dt_ : NAN;
    summary["water_momentum_rate"] = momentum_rate;
    summary["wall_force_on_water"] = momentum_rate + water_weight_ - f;
    summary["errors"]["deflection_rel"] = std::abs(w - reference_) / reference_;
    summary["errors"]["deflection_fe_rel"] = std::abs(w - reference_fe_) / reference_fe_;
    summary["errors"]["contact_force_rel"] = std::abs(f - water_weight_) / water_weight_;
    summary["reference"] =
        "Timoshenko clamped-clamped strip under q = W/L (W: weight of the water particles): "
        "q L^4/(384 D) + q L^2/(8 kappa G t), D = E t^3/(12 (1 - nu^2)) (plane strain), "
        "kappa = 5/6; deflection_fe_rel: the same FE model under the uniform pressure q; "
        "contact_force_rel: mean downward contact force on the plate against W "
        "(validation.md, water column on a clamped elastic plate)";
    Json fe = Json::object();
    fe["dofs"] = plate_->n_dofs();
    fe["solves"] = plate_->n_solves();
    fe["solve_seconds"] = plate_->solve_seconds();
    fe["solve_seconds_per_step"] =
        steps_ > 0 ? plate_->solve_seconds() / static_cast<double>(steps_) : 0.0;
    fe["relaxation_time"] = plate_parameters_.relaxation_time;
    fe["solve_every"] = plate_parameters_.solve_every;
    summary["plate"] = fe;

    // The time-averaged load on the plate: the downward traction at the quadrature points of
    // the top face over the plateau, against q.
    {
      const InterfaceQuadrature& quad = plate_->interface_quadrature();
      std::ofstream load(out_dir + "/plate_load.csv");
      load << "x,pressure,q\n";
      for (std::size_t k = quad.size(); sum_dt_ > 0 && k-- > 0;)
        load << format_real(quad.points[2 * k]) << ","
             << format_real(-sum_tractions_[2 * k + 1] / sum_dt_) << "," << format_real(q_water_)
             << "\n";
    }
    // The deflection profile of the top face for the plot: now, and the FE reference.
    const auto x = plate_->top_face_x();
    const auto now = plate_->top_face_deflection();
    const auto ref = plate_->uniform_load_profile(q_water_);
    std::ofstream csv(out_dir + "/plate_profile.csv");
    csv << "x,deflection,fe_reference\n";
    for (std::size_t i = x.size(); i-- > 0;)
      csv << format_real(x[i]) << "," << format_real(now[i]) << "," << format_real(ref[i]) << "\n";
  }

  std::string plot_script() const override { return "plot_elastic_plate.py"; }

private:
  /// The total vertical momentum of the water, sum m v_y (leapfrog half-level velocities) [N s/m].
  double water_momentum_y() const {
    const auto& w = *system_->water;
    double p = 0;
    for (std::size_t i = 0; i < w.size(); ++i)
      p += w.m[i] * w.v_half[i][1];
    return p;
  }

  // MPI first: destroyed after the plate (members are destroyed in reverse order).
  std::unique_ptr<dealii::Utilities::MPI::MPI_InitFinalize> mpi_;
  double height_ = 1.0, dx_ = 0.02, plateau_ = 0.6;
  /// Initial state of the plate and the column (ElasticPlate/initial_state).
  enum class InitialState { preloaded, flat };
  InitialState initial_ = InitialState::preloaded;
  coupling::PlateParameters plate_parameters_;
  sph::WaterParameters water_;
  sph::ContactParameters contact_;
  std::unique_ptr<coupling::PlateStructure> plate_;
  double water_weight_ = 0, q_water_ = 0, reference_ = 0, reference_bending_ = 0, reference_fe_ = 0;
  double sum_dt_ = 0, sum_deflection_ = 0, sum_force_ = 0, momentum_start_ = 0;
  std::vector<double> sum_tractions_;
  long steps_ = 0;
};

} // namespace

std::unique_ptr<Scene> make_elastic_plate_scene() {
  return std::make_unique<ElasticPlateScene>();
}

} // namespace caisson::app
