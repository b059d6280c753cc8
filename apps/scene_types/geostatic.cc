/// Dry soil layer at rest in a box with frictionless side walls (validation.md section 1):
///   sigma'_v = -rho_d g (H - y),   sigma'_h = K0 sigma'_v   (tension positive)
/// with K0 from Soil/earth_pressure.  Starting from that state (initial_state = k0), or from zero
/// stress (gravity_loading: the elastic, laterally confined answer is K0 = nu/(1 - nu)), the
/// layer settles; the vertical and horizontal stresses are compared with the profile.

#include <cmath>
#include <fstream>

#include "apps/scene.h"
#include "apps/scene_types/soil_setup.h"
#include "apps/scene_types/water_setup.h"
#include "common/files.h"
#include "sph/core/lattice.h"

namespace caisson::app {

namespace {

class GeostaticScene : public ParticleScene {
public:
  std::string type() const override { return "geostatic"; }

  void declare(ParameterVisitor& v) override {
    {
      Section s(v, "Geostatic");
      v.real("width", width_, "m", Range::positive(), "Width of the soil layer");
      v.real("depth", depth_, "m", Range::positive(), "Thickness H of the soil layer");
      v.real("dx", dx_, "m", Range::positive(), "Particle spacing");
      v.choice("initial_state", initial_,
               {{"k0", InitialState::k0}, {"gravity_loading", InitialState::gravity_loading}},
               "Initial stress: k0 (the geostatic profile with Soil/earth_pressure) or "
               "gravity_loading (zero stress; settles to the elastic K0 = nu/(1-nu))");
      v.choice("side_walls", side_,
               sph::wall_slip_options({sph::WallSlip::free_slip, sph::WallSlip::no_slip}),
               "Condition of the soil on the side walls");
    }
    {
      Section s(v, "Soil");
      soil_.declare(v);
    }
    declare_common(v);
  }

  void check() const override {
    if (dx_ > 0.25 * std::min(width_, depth_))
      throw_out_of_range("Geostatic/dx", dx_,
                         Range::open_closed(0, 0.25 * std::min(width_, depth_)), "m",
                         "at least 4 particles across the width and the depth");
  }

  void build() override {
    make_system(dx_, "Geostatic/dx");
    auto& sys = *system_;
    sys.soil_model = std::make_unique<sph::SoilModel<2>>(soil_, sys.gravity(), dx_);
    const sph::Vec<2> lo(0, 0), hi(width_, depth_);
    add_soil(sys, sph::lattice_in_box<2>(lo, hi, dx_), dx_);
    k0_ = initial_ == InitialState::k0
              ? soil_.initial_k0()
              : soil_.constitutive.poisson_ratio / (1 - soil_.constitutive.poisson_ratio);
    if (initial_ == InitialState::k0)
      sys.soil_model->set_geostatic_stress(*sys.soil, depth_, unit_weight(), k0_);
    const double y_bottom = 0;
    add_tank_walls(sys, lo, sph::Vec<2>(width_, 1.5 * depth_), dx_, [&](const sph::Vec<2>& p) {
      return p[1] < y_bottom ? sph::WallSlip::no_slip : side_;
    });
    sys.initialise();
  }

  std::vector<std::string> columns() const override {
    return {"kinetic_energy", "max_speed", "sigma_v_error", "sigma_h_error", "k_mid"};
  }

  std::vector<double> values() override {
    const Motion motion = Motion().add(*system_->soil);
    const auto e = errors();
    return {motion.kinetic_energy, motion.max_speed, e[0], e[1], e[2]};
  }

  void finish(const std::string& out_dir, Json& summary) override {
    const auto e = errors();
    summary["errors"]["sigma_v_rel_l2"] = e[0];
    summary["errors"]["sigma_h_rel_l2"] = e[1];
    summary["k_mid_depth"] = e[2];
    summary["k0_reference"] = k0_;
    summary["reference"] = "sigma'_v = -rho_d g (H - y), sigma'_h = K0 sigma'_v (validation.md 1)";
    const auto& s = *system_->soil;
    std::ofstream f(out_dir + "/stress_profile.csv");
    f << "x,y,sigma_xx,sigma_yy,sigma_xy,sigma_v_reference,sigma_h_reference\n";
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double sv = -unit_weight() * (depth_ - s.x[i][1]);
      f << format_real(s.x[i][0]) << "," << format_real(s.x[i][1]) << ","
        << format_real(s.stress[i](0, 0)) << "," << format_real(s.stress[i](1, 1)) << ","
        << format_real(s.stress[i](0, 1)) << "," << format_real(sv) << "," << format_real(k0_ * sv)
        << "\n";
    }
  }

  std::string plot_script() const override { return "plot_geostatic.py"; }

private:
  double unit_weight() const { return soil_.dry_density() * gravity_; }

  /// {rel. L2 of sigma_v, rel. L2 of sigma_h, sigma_h/sigma_v averaged over mid depth}
  std::array<double, 3> errors() const {
    const auto& s = *system_->soil;
    std::vector<double> sv, sh, sv_ref, sh_ref;
    double k_sum = 0;
    int k_n = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double ref = -unit_weight() * (depth_ - s.x[i][1]);
      sv.push_back(s.stress[i](1, 1));
      sh.push_back(s.stress[i](0, 0));
      sv_ref.push_back(ref);
      sh_ref.push_back(k0_ * ref);
      if (std::abs(s.x[i][1] - 0.5 * depth_) < dx_) {
        k_sum += s.stress[i](0, 0) / s.stress[i](1, 1);
        ++k_n;
      }
    }
    return {relative_l2(sv, sv_ref), relative_l2(sh, sh_ref), k_n ? k_sum / k_n : 0.0};
  }

  double width_ = 10.0, depth_ = 10.0, dx_ = 0.25, k0_ = 0.5;
  /// Initial stress (Geostatic/initial_state).
  enum class InitialState { k0, gravity_loading };
  InitialState initial_ = InitialState::k0;
  sph::WallSlip side_ = sph::WallSlip::free_slip;
  sph::SoilParameters soil_;
};

} // namespace

std::unique_ptr<Scene> make_geostatic_scene() {
  return std::make_unique<GeostaticScene>();
}

} // namespace caisson::app
