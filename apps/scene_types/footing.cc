/// A smooth rigid strip footing pushed at constant speed into a weightless cohesive soil
/// (phi = 0): the bearing pressure q_u approaches Prandtl's q_u / c = N_c = 2 + pi = 5.142
/// (validation.md section 5).  Half model: the symmetry plane x = 0 is a free-slip wall.

#include <cmath>
#include <fstream>

#include "apps/scene.h"
#include "apps/scene_types/soil_setup.h"
#include "apps/scene_types/water_setup.h"
#include "common/files.h"
#include "coupling/coupled_step.h"
#include "coupling/rigid_polygon.h"
#include "sph/core/lattice.h"

namespace caisson::app {

namespace {

class FootingScene : public ParticleScene {
public:
  std::string type() const override { return "footing"; }

  void declare(ParameterVisitor& v) override {
    {
      Section s(v, "Footing");
      v.real("width", width_, "m", Range::positive(), "Footing width B (the half model has B/2)");
      v.real("soil_width", soil_width_, "m", Range::positive(),
             "Width of the soil block of the half model");
      v.real("soil_depth", soil_depth_, "m", Range::positive(), "Depth of the soil block");
      v.real("dx", dx_, "m", Range::positive(), "Particle spacing");
      v.real("speed", speed_, "m/s", Range::positive(), "Downward speed of the footing");
      v.real("plateau_fraction", plateau_, "-", Range::open_closed(0.0, 1.0),
             "The last fraction of the run over which q_u is averaged");
    }
    {
      Section s(v, "Soil");
      soil_.declare(v);
    }
    {
      Section s(v, "Contact");
      contact_.declare(v);
    }
    declare_common(v);
  }

  void check() const override {
    if (soil_width_ < 2 * width_)
      throw_out_of_range("Footing/soil_width", soil_width_, Range::at_least(2 * width_), "m",
                         "the failure mechanism reaches about B beyond the footing's edge");
    if (dx_ > 0.1 * width_)
      throw_out_of_range("Footing/dx", dx_, Range::open_closed(0, 0.1 * width_), "m",
                         "at least 5 particles under the half footing");
  }

  void build() override {
    make_system(dx_, "Footing/dx");
    auto& sys = *system_;
    sys.soil_model = std::make_unique<sph::SoilModel<2>>(soil_, sys.gravity(), dx_);
    const sph::Vec<2> lo(0, 0), hi(soil_width_, soil_depth_);
    add_soil(sys, sph::lattice_in_box<2>(lo, hi, dx_), dx_);
    add_tank_walls(sys, lo, sph::Vec<2>(soil_width_, 1.5 * soil_depth_), dx_,
                   [&](const sph::Vec<2>& p) {
                     return p[1] < 0 ? sph::WallSlip::no_slip : sph::WallSlip::free_slip;
                   });
    sys.contact = std::make_unique<sph::ContactModel<2>>(contact_, dx_, sys.kernel().support());
    // The footing: from beyond the symmetry plane to B/2, its base at the contact distance
    // above the soil surface.
    const double y0 = soil_depth_ + sys.contact->contact_distance();
    const double half = 0.5 * width_;
    const double speed = speed_;
    footing_ = std::make_unique<coupling::RigidPolygon>(
        std::vector<double>{-half, y0, half, y0, half, y0 + half, -half, y0 + half}, 0.5 * dx_,
        [speed](double) {
          return std::array<double, 2>{0.0, -speed};
        });
    sys.set_structure_surface(footing_->surface());
    sys.initialise();
  }

  sph::TimeStepChoice step() override {
    return coupling::coupled_step(*system_, *footing_, end_time());
  }

  std::vector<OutputMesh> output_meshes() const override {
    return {outline_mesh("footing", footing_->surface())};
  }

  std::vector<std::string> columns() const override {
    return {"settlement", "q", "q_over_c", "contacts"};
  }

  std::vector<double> values() override {
    // settlement of the footing base below the soil surface y = soil_depth (the base starts at
    // the contact distance above it)
    const double settlement = -footing_->displacement()[1] - system_->contact->contact_distance();
    // the soil pushes the footing up: the vertical reaction on the half footing per width B/2
    const double q = footing_->force()[1] / (0.5 * width_);
    s_.push_back(settlement);
    q_.push_back(q);
    return {settlement, q, q / soil_.constitutive.cohesion,
            static_cast<double>(system_->contacts().size())};
  }

  void finish(const std::string& out_dir, Json& summary) override {
    const std::size_t first =
        static_cast<std::size_t>(std::floor((1.0 - plateau_) * static_cast<double>(q_.size())));
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t k = first; k < q_.size(); ++k, ++n)
      sum += q_[k];
    const double qu = n ? sum / static_cast<double>(n) : NAN;
    const double nc = 2.0 + 3.14159265358979323846;
    summary["q_u"] = qu;
    summary["q_u_over_c"] = qu / soil_.constitutive.cohesion;
    summary["N_c_reference"] = nc;
    summary["errors"]["bearing_capacity_rel"] =
        std::abs(qu / soil_.constitutive.cohesion - nc) / nc;
    summary["reference"] = "Prandtl N_c = 2 + pi for a smooth strip footing on weightless "
                           "cohesive soil (validation.md section 5)";
    std::ofstream f(out_dir + "/load_settlement.csv");
    f << "settlement,q,q_over_c\n";
    for (std::size_t k = 0; k < q_.size(); ++k)
      f << format_real(s_[k]) << "," << format_real(q_[k]) << ","
        << format_real(q_[k] / soil_.constitutive.cohesion) << "\n";
  }

  std::string plot_script() const override { return "plot_footing.py"; }

private:
  double width_ = 2.0, soil_width_ = 5.0, soil_depth_ = 3.0, dx_ = 0.1, speed_ = 0.05,
         plateau_ = 0.3;
  sph::SoilParameters soil_;
  sph::ContactParameters contact_;
  std::unique_ptr<coupling::RigidPolygon> footing_;
  std::vector<double> s_, q_;
};

} // namespace

std::unique_ptr<Scene> make_footing_scene() {
  return std::make_unique<FootingScene>();
}

} // namespace caisson::app
