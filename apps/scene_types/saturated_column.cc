/// Saturated soil layer at rest under a water table at its surface (validation.md section 1):
/// pore water pressure hydrostatic, p = p_h(y) (the weakly compressible column of the scene's
/// water, rho_f g (H - y) for incompressible water), and effective stress geostatic,
/// sigma'_v = -(1 - n0)(rho~_s g d - p_h(d)), sigma'_h = K0 sigma'_v.

#include <cmath>
#include <fstream>

#include "apps/scene.h"
#include "apps/scene_types/mixture_setup.h"
#include "apps/scene_types/soil_setup.h"
#include "apps/scene_types/water_setup.h"
#include "common/files.h"
#include "sph/core/lattice.h"

namespace caisson::app {

namespace {

class SaturatedColumnScene : public ParticleScene {
public:
  std::string type() const override { return "saturated_column"; }

  void declare(ParameterVisitor& v) override {
    {
      Section s(v, "SaturatedColumn");
      v.real("width", width_, "m", Range::positive(), "Width of the soil layer");
      v.real("depth", depth_, "m", Range::positive(), "Thickness H of the soil layer");
      v.real("dx", dx_, "m", Range::positive(), "Particle spacing (both phases)");
    }
    declare_saturated(v, soil_, water_, mixture_);
    declare_common(v);
  }

  void check() const override {
    if (dx_ > 0.25 * std::min(width_, depth_))
      throw_out_of_range("SaturatedColumn/dx", dx_,
                         Range::open_closed(0, 0.25 * std::min(width_, depth_)), "m",
                         "at least 4 particles across the width and the depth");
    check_saturated_soil(soil_, mixture_);
  }

  void build() override {
    make_system(dx_, "SaturatedColumn/dx");
    auto& sys = *system_;
    sys.soil_model = std::make_unique<sph::SoilModel<2>>(soil_, sys.gravity(), dx_);
    sys.water_model = std::make_unique<sph::WaterModel<2>>(water_, sys.gravity(), depth_);
    sys.mixture = std::make_unique<sph::MixtureModel<2>>(mixture_, soil_.grain_density,
                                                         water_.reference_density, gravity_);
    const sph::Vec<2> lo(0, 0), hi(width_, depth_);
    add_saturated_soil(sys, sph::lattice_in_box<2>(lo, hi, dx_), dx_);
    add_tank_walls(sys, lo, sph::Vec<2>(width_, 1.5 * depth_), dx_, [](const sph::Vec<2>& p) {
      return p[1] < 0 ? sph::WallSlip::no_slip : sph::WallSlip::free_slip;
    });
    initialise_saturated(sys, dx_, depth_, soil_.initial_k0());
  }

  std::vector<std::string> columns() const override {
    return {"kinetic_energy", "pwp_error", "sigma_v_error", "drag_iterations"};
  }

  std::vector<double> values() override {
    const double ke = Motion().add(*system_->soil).add(*system_->water).kinetic_energy;
    const auto e = errors();
    return {ke, e[0], e[2], static_cast<double>(system_->mixture->report().iterations)};
  }

  void finish(const std::string& out_dir, Json& summary) override {
    const auto e = errors();
    summary["errors"]["pwp_rel_l2"] = e[0];
    summary["errors"]["soil_pwp_rel_l2"] = e[1];
    summary["errors"]["sigma_v_rel_l2"] = e[2];
    summary["errors"]["sigma_h_rel_l2"] = e[3];
    summary["k0_reference"] = soil_.initial_k0();
    summary["reference"] = "p = p_h(y) (rho_f g (H - y) for incompressible water); sigma'_v = "
                           "-(1 - n0)(rho~_s g d - p_h(d)), sigma'_h = K0 sigma'_v";
    const auto& s = *system_->soil;
    std::ofstream f(out_dir + "/profile.csv");
    f << "y,sigma_v,sigma_h,pore_pressure,sigma_v_reference,sigma_h_reference,p_reference\n";
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double d = depth_ - s.x[i][1];
      const double sv = -buoyant_vertical_stress(*system_, depth_, d);
      f << format_real(s.x[i][1]) << "," << format_real(s.stress[i](1, 1)) << ","
        << format_real(s.stress[i](0, 0)) << "," << format_real(s.pore_pressure[i]) << ","
        << format_real(sv) << "," << format_real(soil_.initial_k0() * sv) << ","
        << format_real(system_->water_model->hydrostatic_pressure(s.x[i])) << "\n";
    }
  }

  std::string plot_script() const override { return "plot_saturated_column.py"; }

private:
  /// {water PWP, soil PWP, sigma'_v, sigma'_h} relative L2 errors.
  std::array<double, 4> errors() const {
    system_->refresh_output_fields();
    const auto& w = *system_->water;
    const auto& s = *system_->soil;
    std::vector<double> pw, pw_ref, ps, ps_ref, sv, sv_ref, sh, sh_ref;
    for (std::size_t a = 0; a < w.size(); ++a) {
      pw.push_back(w.p[a]);
      pw_ref.push_back(system_->water_model->hydrostatic_pressure(w.x[a]));
    }
    const double k0 = soil_.initial_k0();
    for (std::size_t i = 0; i < s.size(); ++i) {
      ps.push_back(s.pore_pressure[i]);
      ps_ref.push_back(system_->water_model->hydrostatic_pressure(s.x[i]));
      const double ref = -buoyant_vertical_stress(*system_, depth_, depth_ - s.x[i][1]);
      sv.push_back(s.stress[i](1, 1));
      sv_ref.push_back(ref);
      sh.push_back(s.stress[i](0, 0));
      sh_ref.push_back(k0 * ref);
    }
    return {relative_l2(pw, pw_ref), relative_l2(ps, ps_ref), relative_l2(sv, sv_ref),
            relative_l2(sh, sh_ref)};
  }

  double width_ = 10.0, depth_ = 10.0, dx_ = 0.25;
  sph::SoilParameters soil_;
  sph::WaterParameters water_;
  sph::MixtureParameters mixture_;
};

} // namespace

std::unique_ptr<Scene> make_saturated_column_scene() {
  return std::make_unique<SaturatedColumnScene>();
}

} // namespace caisson::app
