/// Earth pressure on a rigid vertical wall (issue 14, items 1 and 2): a horizontal soil layer of
/// height H and length L behind a wall, dry or saturated (water table at the soil surface), in
/// one of three modes (EarthPressure/mode):
///   at_rest   the wall is held: sigma'_h = K0 sigma'_v on the wall (K0 of the initial state,
///             Soil/earth_pressure);
///   active    the wall translates away from the soil (-x): Rankine K_a for a smooth wall,
///             Coulomb's K_a cos(delta) (the normal component) for a rough one;
///   passive   the wall is pushed into the soil (+x): Rankine K_p for a smooth wall, for a rough
///             one Lancellotta's (2002) closed form (the normal component; below).
/// The wall is a coupling::RigidPolygon (the CoupledStructure interface) with a prescribed
/// horizontal velocity, loaded through the caisson's contact model (eqs 20-22) whose Coulomb
/// coefficient Contact/soil_friction is the wall friction, tan(delta) (0: a smooth wall).  The
/// floor is a dummy-particle wall (EarthPressure/floor), the far end a free-slip one.
///
/// Two measures of the wall pressure, both averaged over the declared window (the last
/// EarthPressure/window of the hold, or of the wall's travel) and in depth bins of
/// EarthPressure/bin_width:
///   contact   the horizontal reactions of the soil's contact forces on the wall per bin height
///             (what the caisson's sidewall_pressure_dXm.csv measures today);
///   stress    the soil's effective stress interpolated at points on the wall face,
///             p_n = -n . sigma' n (sph::sample_wall_stress, sph/soil/wall_stress.h).
/// The thrust coefficient of each is K = 2 P / (gamma' H^2) with P the horizontal thrust (the
/// integral of the normal pressure over the face) and gamma' H^2 / 2 the integral of the
/// reference sigma'_v over the height (buoyant and weakly compressible when saturated).
///
/// The reference friction angle (EarthPressure/reference_friction): plane_strain_flow, the angle
/// the Drucker-Prager cone mobilises in plane-strain plastic flow, sin(phi_ps) =
/// 3 alpha_phi sqrt(1 - 3 alpha_psi^2) / (1 - 3 alpha_phi alpha_psi) (34.0 deg for the caisson's
/// phi = 36.2 deg with psi = 0; phi itself for associated flow), or soil, Soil/friction_angle.
/// Rough passive wall: plane Coulomb (a planar slip surface) overestimates K_p more and more as
/// delta grows (9.35 against 6.28 at phi = 34, delta = 25.3 deg); the exact slip surface is
/// curved (a log spiral near the wall, Caquot & Kerisel 1948).  The reference is the closed form
/// of Lancellotta (2002, Geotechnique 52(8):617-619), a lower-bound stress field of a Rankine
/// zone and a log-spiral (Prandtl) fan that follows Caquot-Kerisel's characteristics:
///   K_p,n = cos(delta) / (1 - sin(phi)) [cos(delta) + sqrt(sin^2(phi) - sin^2(delta))]
///           exp(2 theta tan(phi)),   2 theta = asin(sin(delta) / sin(phi)) + delta,
/// which gives the normal component (Rankine's K_p at delta = 0).  delta is capped at phi (the
/// soil then shears beside the wall instead of sliding on it).
///
/// Also recorded: the wall displacement that mobilises each state (50% and 90% of the change
/// of K from the start of the motion to its window mean), and the odd-even column offset of
/// the lattice (the second difference of the column-mean displacement across neighbouring
/// columns of the initial lattice, largest over the interior columns; the square lattice's
/// column-shear mode, issue 13).

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>

#include "apps/scene.h"
#include "apps/scene_types/mixture_setup.h"
#include "apps/scene_types/soil_setup.h"
#include "apps/scene_types/water_setup.h"
#include "common/files.h"
#include "coupling/coupled_step.h"
#include "coupling/rigid_polygon.h"
#include "sph/core/lattice.h"
#include "sph/soil/wall_stress.h"

namespace caisson::app {

namespace {

constexpr double pi = 3.14159265358979323846;

/// Rankine's active coefficient tan^2(45 - phi/2) (phi in radians).
double rankine_ka(double phi) {
  return std::pow(std::tan(0.25 * pi - 0.5 * phi), 2);
}
/// Rankine's passive coefficient tan^2(45 + phi/2).
double rankine_kp(double phi) {
  return std::pow(std::tan(0.25 * pi + 0.5 * phi), 2);
}
/// Coulomb's active coefficient of a vertical wall with wall friction delta under a horizontal
/// surface (the inclined thrust; its normal component is K cos(delta)).
double coulomb_ka(double phi, double delta) {
  const double r = std::sqrt(std::sin(phi + delta) * std::sin(phi) / std::cos(delta));
  return std::pow(std::cos(phi), 2) / (std::cos(delta) * std::pow(1.0 + r, 2));
}
/// Coulomb's passive coefficient (planar slip surface; for comparison only).
double coulomb_kp(double phi, double delta) {
  const double r = std::sqrt(std::sin(phi + delta) * std::sin(phi) / std::cos(delta));
  return std::pow(std::cos(phi), 2) / (std::cos(delta) * std::pow(1.0 - r, 2));
}
/// Lancellotta (2002): the normal component of the passive coefficient, vertical wall,
/// horizontal surface, wall friction delta <= phi.
double lancellotta_kp(double phi, double delta) {
  const double two_theta = std::asin(std::sin(delta) / std::sin(phi)) + delta;
  return std::cos(delta) / (1.0 - std::sin(phi)) *
         (std::cos(delta) + std::sqrt(std::pow(std::sin(phi), 2) - std::pow(std::sin(delta), 2))) *
         std::exp(two_theta * std::tan(phi));
}

class EarthPressureScene : public ParticleScene {
public:
  /// The wall's motion (EarthPressure/mode).
  enum class Mode { at_rest, active, passive };
  /// The friction angle of the references (EarthPressure/reference_friction).
  enum class ReferenceFriction { plane_strain_flow, soil };

  EarthPressureScene() {
    kernel_.smoothing_ratio = 1.41;
    output_.particle_interval = 0;
    output_.timeseries_interval = 0.05;
  }

  std::string type() const override { return "earth_pressure"; }

  void declare(ParameterVisitor& v) override {
    {
      Section s(v, "EarthPressure");
      v.choice("mode", mode_,
               {{"at_rest", Mode::at_rest}, {"active", Mode::active}, {"passive", Mode::passive}},
               "at_rest: the wall is held (K0); active: it translates away from the soil (K_a); "
               "passive: it is pushed into the soil (K_p)");
      v.real("height", height_, "m", Range::positive(), "Height H of the soil layer and wall");
      v.real("length", length_, "m", Range::positive(),
             "Length L of the soil layer behind the wall (the passive wedge reaches ~3 H)");
      v.real("dx", dx_, "m", Range::positive(), "Particle spacing");
      v.flag("saturated", saturated_,
             "Saturated soil (pore water, water table at the soil surface) instead of dry");
      v.real("speed", speed_, "m/s", Range::positive(),
             "Horizontal speed of the wall in the active and passive modes");
      v.real("travel", travel_, "-", Range::open_closed(0.0, 0.5),
             "Wall travel in the active and passive modes, as a fraction of H");
      v.real("settle_time", settle_, "s", Range::non_negative(),
             "Time the wall is held before it moves (at_rest: the whole run)");
      v.real("ramp_time", ramp_, "s", Range::non_negative(),
             "Time over which the wall's speed ramps up linearly from 0");
      v.real("window", window_, "-", Range::open_closed(0.0, 1.0),
             "Averaging window: the last fraction of the hold (at_rest) or of the wall's travel "
             "(active, passive)");
      v.real("bin_width", bin_width_, "m", Range::positive(),
             "Height of the depth bins of the wall-pressure profiles");
      v.choice("floor", floor_slip_,
               sph::wall_slip_options(
                   {sph::WallSlip::free_slip, sph::WallSlip::no_slip, sph::WallSlip::friction}),
               "Condition of the soil on the floor: free_slip (a smooth base, no shear on "
               "horizontal planes: Rankine's conditions), no_slip, friction "
               "(Soil/wall_friction_angle)");
      v.choice("reference_friction", reference_friction_,
               {{"plane_strain_flow", ReferenceFriction::plane_strain_flow},
                {"soil", ReferenceFriction::soil}},
               "Friction angle of the K_a and K_p references: plane_strain_flow (the angle the "
               "Drucker-Prager cone mobilises in plane-strain plastic flow, 34.0 deg for "
               "phi = 36.2, psi = 0) or soil (Soil/friction_angle)");
      v.real("stress_offset", stress_offset_, "-", Range::closed(0.0, 5.0),
             "Distance of the stress sample points from the wall face, in particle spacings "
             "(0: on the face; the soil within a kernel support of a contact face, 2.8 dx, is "
             "unloaded, so the default 3 samples beyond it: docs/validation.md)");
      v.choice("stress_sampling", interpolation_,
               {{"linear", sph::WallStressInterpolation::linear},
                {"shepard", sph::WallStressInterpolation::shepard}},
               "Interpolation of the soil stress at the wall face (sph/soil/wall_stress.h)");
    }
    declare_saturated(v, soil_, water_, mixture_);
    {
      Section s(v, "Contact");
      contact_.declare(v);
    }
    declare_common(v);
  }

  void check() const override {
    if (dx_ > 0.1 * height_)
      throw_out_of_range("EarthPressure/dx", dx_, Range::open_closed(0, 0.1 * height_), "m",
                         "at least 10 particles over the height");
    if (length_ < height_)
      throw_out_of_range("EarthPressure/length", length_, Range::at_least(height_), "m",
                         "the failure wedges reach beyond H from the wall");
    if (saturated_)
      check_saturated_soil(soil_, mixture_);
  }

  double end_time() const override {
    return settle_ + (mode_ == Mode::at_rest ? 0.0 : ramp_ + travel_ * height_ / speed_);
  }

  void build() override {
    make_system(dx_, "EarthPressure/dx");
    auto& sys = *system_;
    sys.soil_model = std::make_unique<sph::SoilModel<2>>(soil_, sys.gravity(), dx_);
    if (saturated_) {
      sys.water_model = std::make_unique<sph::WaterModel<2>>(water_, sys.gravity(), height_);
      sys.mixture = std::make_unique<sph::MixtureModel<2>>(mixture_, soil_.grain_density,
                                                           water_.reference_density, gravity_);
    }
    const sph::Vec<2> lo(0, 0), hi(length_, height_);
    const auto points = sph::lattice_in_box<2>(lo, hi, dx_);
    if (saturated_)
      add_saturated_soil(sys, points, dx_);
    else
      add_soil(sys, points, dx_);
    // The floor reaches under the wall, by the active travel and a kernel support more, so the
    // soil that follows the wall stays on it; the far end and the left end are free-slip.
    const double support = sys.kernel().support();
    const double reach =
        std::ceil(((mode_ == Mode::active ? travel_ * height_ : 0.0) + 2 * support) / dx_) * dx_;
    add_tank_walls(
        sys, sph::Vec<2>(-reach, 0), sph::Vec<2>(length_, 1.5 * height_), dx_,
        [&](const sph::Vec<2>& p) { return p[1] < 0 ? floor_slip_ : sph::WallSlip::free_slip; });
    sys.contact = std::make_unique<sph::ContactModel<2>>(contact_, dx_, support);
    // The wall: its face x = 0 on the soil's edge (the first particles sit at dx/2 = the
    // contact distance at the default Contact/distance), from the bottom of the floor's
    // dummies to 1.5 H, two spacings thick.
    const double bottom = -wall_layers(sys) * dx_;
    const double top = 1.5 * height_;
    const double thick = 2 * dx_;
    const double sign = mode_ == Mode::active ? -1.0 : (mode_ == Mode::passive ? 1.0 : 0.0);
    const double speed = speed_, settle = settle_, ramp = ramp_;
    wall_ = std::make_unique<coupling::RigidPolygon>(
        std::vector<double>{-thick, bottom, 0.0, bottom, 0.0, top, -thick, top}, 0.5 * dx_,
        [=](double t) {
          const double s = t <= settle ? 0.0 : ramp > 0 ? std::min(1.0, (t - settle) / ramp) : 1.0;
          return std::array<double, 2>{sign * speed * s, 0.0};
        });
    sys.set_structure_surface(wall_->surface());
    const double k0 = soil_.initial_k0();
    if (saturated_) {
      initialise_saturated(sys, dx_, height_, k0); // initialises the system
    } else {
      sys.soil_model->set_geostatic_stress(*sys.soil, height_, soil_.dry_density() * gravity_, k0);
      sys.initialise();
    }
    contact_bins_.assign(n_bins(), 0.0);
    contact_shear_bins_.assign(n_bins(), 0.0);
    stress_bins_ = std::make_unique<sph::WallStressBins>(bin_width_, n_bins());
    // Reference: the integral of sigma'_v over the height, gamma' H^2 / 2.
    const int n = 2000;
    for (int k = 0; k < n; ++k)
      half_gamma_h2_ += vertical_stress((k + 0.5) * height_ / n) * height_ / n;
  }

  sph::TimeStepChoice step() override {
    // The face of the surface this step's contact sees (the wall moves in the step).
    face_x_ = wall_->displacement()[0];
    const auto choice = coupling::coupled_step(*system_, *wall_, end_time());
    record(choice.dt);
    return choice;
  }

  std::vector<std::string> columns() const override {
    return {"wall_displacement", "k_contact",      "k_stress",
            "wall_shear_force",  "kinetic_energy", "odd_even_offset"};
  }

  std::vector<double> values() override {
    const auto& s = *system_->soil;
    double ke = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      ke += 0.5 * s.m[i] * s.v[i].squaredNorm();
    const double offset = odd_even_offset();
    max_odd_even_ = std::max(max_odd_even_, offset);
    const double u = std::abs(wall_->displacement()[0]);
    if (moving() || mode_ == Mode::at_rest) {
      u_series_.push_back(u);
      k_series_.push_back(last_k_contact_);
      k_stress_series_.push_back(last_k_stress_);
      t_series_.push_back(system_->time());
    }
    return {u, last_k_contact_, last_k_stress_, last_shear_force_, ke, offset};
  }

  void finish(const std::string& out_dir, Json& summary) override {
    const double phi_soil = soil_.constitutive.friction_angle * pi / 180;
    const double phi_ps = plane_strain_friction_angle();
    const double phi =
        reference_friction_ == ReferenceFriction::plane_strain_flow ? phi_ps : phi_soil;
    const double delta_wall = std::atan(contact_.soil_friction);
    const double delta = std::min(delta_wall, phi);
    const bool rough = delta > 0;
    double k_ref = 0;
    std::string name, reference;
    switch (mode_) {
    case Mode::at_rest:
      k_ref = soil_.initial_k0();
      name = "k0";
      reference = "K0 of the initial state (Soil/earth_pressure)";
      break;
    case Mode::active:
      k_ref = rough ? coulomb_ka(phi, delta) * std::cos(delta) : rankine_ka(phi);
      name = "ka";
      reference = rough ? "Coulomb K_a cos(delta), the normal component" : "Rankine K_a";
      break;
    case Mode::passive:
      k_ref = rough ? lancellotta_kp(phi, delta) : rankine_kp(phi);
      name = "kp";
      reference = rough ? "Lancellotta (2002) K_p, the normal component (log-spiral fan, "
                          "Caquot-Kerisel characteristics)"
                        : "Rankine K_p";
      if (rough)
        summary["kp_coulomb_plane_normal"] = coulomb_kp(phi, delta) * std::cos(delta);
      break;
    }
    // Window means.
    const double k_contact = window_time_ > 0 ? k_contact_dt_ / window_time_ : NAN;
    const double k_stress = window_time_ > 0 ? k_stress_dt_ / window_time_ : NAN;
    summary["mode"] =
        mode_ == Mode::at_rest ? "at_rest" : (mode_ == Mode::active ? "active" : "passive");
    summary["saturated"] = saturated_;
    summary["wall_friction_delta_deg"] = delta_wall * 180 / pi;
    summary["reference_friction_deg"] = phi * 180 / pi;
    summary["plane_strain_friction_deg"] = phi_ps * 180 / pi;
    summary["k_reference"] = k_ref;
    summary["k_reference_name"] = reference;
    summary["k_contact"] = k_contact;
    summary["k_stress"] = k_stress;
    summary["k_window_time"] = window_time_;
    summary["gamma_h2_half"] = half_gamma_h2_;
    summary["wall_displacement"] = std::abs(wall_->displacement()[0]);
    summary["wall_displacement_over_h"] = std::abs(wall_->displacement()[0]) / height_;
    summary["wall_shear_over_thrust"] = shear_window_ / std::max(1e-30, thrust_window_);
    summary["odd_even_offset_max"] = max_odd_even_;
    summary["odd_even_offset_final"] = odd_even_offset();
    if (mode_ != Mode::at_rest) {
      const auto [u50, u90] = mobilisation(k_contact);
      summary["mobilisation_u50_over_h"] = u50 / height_;
      summary["mobilisation_u90_over_h"] = u90 / height_;
    }
    // Other references, for comparison.
    summary["references"]["rankine_ka_soil_phi"] = rankine_ka(phi_soil);
    summary["references"]["rankine_kp_soil_phi"] = rankine_kp(phi_soil);
    summary["references"]["rankine_ka_plane_strain_phi"] = rankine_ka(phi_ps);
    summary["references"]["rankine_kp_plane_strain_phi"] = rankine_kp(phi_ps);
    summary["references"]["jaky_k0"] = 1.0 - std::sin(phi_soil);
    // Profiles: bins with both measures; the reference normal pressure K sigma'_v.
    std::vector<double> contact, stress, ref;
    std::ofstream f(out_dir + "/wall_pressure.csv");
    f << "depth,sigma_h_contact,sigma_h_stress,shear_contact,shear_stress,sigma_v_reference,"
         "sigma_h_reference\n";
    for (std::size_t k = 0; k < contact_bins_.size(); ++k) {
      const double z = (static_cast<double>(k) + 0.5) * bin_width_;
      if (z > height_)
        break;
      const double pc = window_time_ > 0 ? contact_bins_[k] / (window_time_ * bin_width_) : NAN;
      const double tc =
          window_time_ > 0 ? contact_shear_bins_[k] / (window_time_ * bin_width_) : NAN;
      const double ps = stress_bins_->mean_normal(k);
      const double sv = bin_vertical_stress(k);
      f << format_real(z) << "," << format_real(pc) << "," << format_real(ps) << ","
        << format_real(tc) << "," << format_real(stress_bins_->mean_shear(k)) << ","
        << format_real(sv) << "," << format_real(k_ref * sv) << "\n";
      contact.push_back(pc);
      stress.push_back(std::isfinite(ps) ? ps : 0.0);
      ref.push_back(k_ref * sv);
    }
    summary["errors"][name] = std::abs(k_contact - k_ref) / k_ref;
    summary["errors"][name + "_stress"] = std::abs(k_stress - k_ref) / k_ref;
    summary["errors"]["profile_l2"] = relative_l2(contact, ref);
    summary["errors"]["profile_l2_stress"] = relative_l2(stress, ref);
    summary["errors"]["stress_vs_contact"] = std::abs(k_stress - k_contact) / k_contact;
    summary["reference"] = reference;
    std::ofstream h(out_dir + "/final_particles.csv");
    h << "x,y,x0,y0,sigma_xx,sigma_yy,sigma_xy,sigma_zz,plastic_strain\n";
    const auto& sp = *system_->soil;
    for (std::size_t i = 0; i < sp.size(); ++i)
      h << format_real(sp.x[i][0]) << "," << format_real(sp.x[i][1]) << ","
        << format_real(sp.x0[i][0]) << "," << format_real(sp.x0[i][1]) << ","
        << format_real(sp.stress[i](0, 0)) << "," << format_real(sp.stress[i](1, 1)) << ","
        << format_real(sp.stress[i](0, 1)) << "," << format_real(sp.stress[i](2, 2)) << ","
        << format_real(sp.plastic_strain[i]) << "\n";
    std::ofstream g(out_dir + "/thrust.csv");
    g << "time,wall_displacement,k_contact,k_stress\n";
    for (std::size_t k = 0; k < u_series_.size(); ++k)
      g << format_real(t_series_[k]) << "," << format_real(u_series_[k]) << ","
        << format_real(k_series_[k]) << "," << format_real(k_stress_series_[k]) << "\n";
  }

  std::string plot_script() const override { return "plot_earth_pressure.py"; }

private:
  std::size_t n_bins() const {
    return static_cast<std::size_t>(std::ceil(height_ / bin_width_ - 1e-9));
  }

  /// The reference sigma'_v at depth z (compression positive).
  double vertical_stress(double z) const {
    if (saturated_)
      return buoyant_vertical_stress(*system_, height_, z);
    return soil_.dry_density() * gravity_ * z;
  }
  /// The mean of sigma'_v over bin k (clipped at H).
  double bin_vertical_stress(std::size_t k) const {
    const double z0 = static_cast<double>(k) * bin_width_;
    const double z1 = std::min(height_, z0 + bin_width_);
    const int n = 50;
    double s = 0;
    for (int i = 0; i < n; ++i)
      s += vertical_stress(z0 + (i + 0.5) * (z1 - z0) / n);
    return s / n;
  }

  /// The plane-strain flow friction angle of the Drucker-Prager model (file comment) [rad].
  double plane_strain_friction_angle() const {
    const auto& dp = system_->soil_model->constitutive();
    const double a = dp.alpha_phi(), b = dp.alpha_psi();
    return std::asin(std::min(1.0, 3 * a * std::sqrt(1 - 3 * b * b) / (1 - 3 * a * b)));
  }

  bool moving() const { return system_->time() > settle_ + 1e-12; }

  /// Whether the current step lies in the averaging window.
  bool in_window() const {
    const double t = system_->time();
    const double end = end_time();
    const double span = mode_ == Mode::at_rest ? settle_ : travel_ * height_ / speed_;
    return t > end - window_ * span - 1e-12;
  }

  void record(double dt) {
    // The soil stress on the face, from the top of the layer down to the floor.
    const auto& sys = *system_;
    const double x_face = face_x_;
    const auto samples = sph::sample_wall_stress(
        *sys.soil, sys.grid(), sys.soil_cells(), sys.kernel(), sph::Vec<2>(x_face, 1.25 * height_),
        sph::Vec<2>(x_face, 0.0), sph::Vec<2>(1.0, 0.0), 0.5 * dx_, &sys.contact->occluder(),
        sph::WallStressOptions{interpolation_, stress_offset_ * dx_, 0.3});
    const auto& c = system_->contacts();
    double thrust = 0, shear = 0;
    const bool window = in_window();
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (c.phases[k] != ContactPhase::soil)
        continue;
      // only the wall's face (the soil cannot reach its other sides)
      if (std::abs(c.points[2 * k] - x_face) > 0.25 * dx_)
        continue;
      const double fx = -c.forces[2 * k], fy = c.forces[2 * k + 1];
      thrust += fx;
      shear += fy;
      if (window) {
        const double z = height_ - c.points[2 * k + 1];
        if (z >= 0) {
          const auto b = static_cast<std::size_t>(std::floor(z / bin_width_));
          if (b < contact_bins_.size()) {
            contact_bins_[b] += fx * dt;
            contact_shear_bins_[b] += fy * dt;
          }
        }
      }
    }
    double thrust_stress = 0, pore_share = 0;
    for (const auto& s : samples) {
      thrust_stress += s.normal_pressure * 0.5 * dx_;
      pore_share += s.skeleton_pore_pressure * 0.5 * dx_;
    }
    // Saturated: the soil's contact forces carry sigma' and the skeleton's share (1 - n) p of
    // the pore pressure (sph/soil/wall_stress.h); the effective thrust is theirs less it.
    thrust -= pore_share;
    last_k_contact_ = thrust / half_gamma_h2_;
    last_k_stress_ = thrust_stress / half_gamma_h2_;
    last_shear_force_ = shear;
    if (window) {
      window_time_ += dt;
      k_contact_dt_ += last_k_contact_ * dt;
      k_stress_dt_ += last_k_stress_ * dt;
      thrust_window_ += thrust * dt;
      shear_window_ += shear * dt;
      const double h = height_;
      stress_bins_->add(
          samples, [h](const sph::Vec<2>& p) { return h - p[1]; }, dt);
      for (const auto& smp : samples) {
        const double z = h - smp.point[1];
        const auto b = static_cast<std::size_t>(std::floor(z / bin_width_));
        if (z >= 0 && b < contact_bins_.size())
          contact_bins_[b] -= smp.skeleton_pore_pressure * 0.5 * dx_ * dt;
      }
    }
  }

  /// The wall displacements at which K has covered 50% and 90% of its change from the start of
  /// the motion to `k_final` (the first sample that does) [m].
  std::pair<double, double> mobilisation(double k_final) const {
    double k_start = NAN;
    double u50 = NAN, u90 = NAN;
    for (std::size_t k = 0; k < u_series_.size(); ++k) {
      if (t_series_[k] <= settle_ + 1e-12)
        continue;
      if (std::isnan(k_start))
        k_start = k_series_[k];
      const double change = k_final - k_start;
      if (change == 0)
        break;
      const double frac = (k_series_[k] - k_start) / change;
      if (std::isnan(u50) && frac >= 0.5)
        u50 = u_series_[k];
      if (std::isnan(u90) && frac >= 0.9)
        u90 = u_series_[k];
    }
    return {u50, u90};
  }

  /// Largest second difference, across neighbouring columns of the initial lattice, of the
  /// column-mean displacement (both components), over the interior columns [m].
  double odd_even_offset() const {
    const auto& s = *system_->soil;
    std::map<long, std::pair<sph::Vec<2>, int>> columns; // column -> (sum of x - x0, count)
    for (std::size_t i = 0; i < s.size(); ++i) {
      const long key = static_cast<long>(std::floor(s.x0[i][0] / dx_));
      auto it = columns.try_emplace(key, sph::Vec<2>::Zero(), 0).first;
      it->second.first += s.x[i] - s.x0[i];
      ++it->second.second;
    }
    double worst = 0;
    for (auto it = columns.begin(); it != columns.end(); ++it) {
      auto prev = columns.find(it->first - 1), next = columns.find(it->first + 1);
      if (prev == columns.end() || next == columns.end())
        continue;
      const sph::Vec<2> d = it->second.first / it->second.second;
      const sph::Vec<2> dp = prev->second.first / prev->second.second;
      const sph::Vec<2> dn = next->second.first / next->second.second;
      worst = std::max(worst, (d - 0.5 * (dp + dn)).norm());
    }
    return worst;
  }

  Mode mode_ = Mode::at_rest;
  ReferenceFriction reference_friction_ = ReferenceFriction::plane_strain_flow;
  sph::WallStressInterpolation interpolation_ = sph::WallStressInterpolation::linear;
  double height_ = 10.0, length_ = 30.0, dx_ = 0.5, speed_ = 0.1, travel_ = 0.05, settle_ = 1.0,
         ramp_ = 0.5, window_ = 0.2, bin_width_ = 0.5, stress_offset_ = 3.0;
  bool saturated_ = false;
  sph::WallSlip floor_slip_ = sph::WallSlip::free_slip;
  sph::SoilParameters soil_;
  sph::WaterParameters water_;
  sph::MixtureParameters mixture_;
  sph::ContactParameters contact_;
  std::unique_ptr<coupling::RigidPolygon> wall_;
  std::unique_ptr<sph::WallStressBins> stress_bins_;
  std::vector<double> contact_bins_, contact_shear_bins_;
  double half_gamma_h2_ = 0;
  double face_x_ = 0; ///< x of the wall face at the start of the current step [m]
  double last_k_contact_ = 0, last_k_stress_ = 0, last_shear_force_ = 0;
  double window_time_ = 0, k_contact_dt_ = 0, k_stress_dt_ = 0, thrust_window_ = 0,
         shear_window_ = 0;
  double max_odd_even_ = 0;
  std::vector<double> u_series_, k_series_, k_stress_series_, t_series_;
};

} // namespace

std::unique_ptr<Scene> make_earth_pressure_scene() {
  return std::make_unique<EarthPressureScene>();
}

} // namespace caisson::app
