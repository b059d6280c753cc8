/// Terzaghi one-dimensional consolidation (validation.md section 2).  A saturated soil column of
/// height H on an impermeable, fixed base, drained at the top (free water surface), laterally
/// confined (frictionless side walls), is loaded at t = 0 by a surcharge q on its top.  With
/// weakly compressible water (bulk modulus K_w = rho_f c_f^2):
///   m_v = 1/(K + 4G/3),  beta = 1/K_w,  c_v = k / (gamma_w (m_v + n beta)),
///   u0 = q m_v / (m_v + n beta),
///   u/u0 = sum_m (2/M) sin(M Z) exp(-M^2 T_v),  U = 1 - sum_m (2/M^2) exp(-M^2 T_v),
/// Z = z/H from the drained top, T_v = c_v t / H^2.  The soil is kept elastic (a cohesion far
/// above the stresses), as Terzaghi's theory assumes.  The excess pore pressure is the soil
/// particles' interpolated pore pressure less the hydrostatic one.
///
/// u0 is that of the load the column carries, q_c: the mean over the soil particles of the
/// total vertical stress change (effective stress change plus excess pore pressure), measured
/// once the surcharge is on (twice the ramp time), not the applied q.  The surcharge acts on the
/// top row, whose support is one-sided: the column's interior then carries more than q
/// (q_c / q = 1.096 with 20 rows at h = 1.41 dx; summary `load_carried_over_applied`), an error
/// of the load's application that is reported, not of the consolidation that is checked.

#include <algorithm>
#include <cmath>
#include <fstream>

#include "apps/reference_data.h"
#include "apps/scene.h"
#include "apps/scene_types/mixture_setup.h"
#include "apps/scene_types/soil_setup.h"
#include "apps/scene_types/water_setup.h"
#include "common/files.h"
#include "sph/core/lattice.h"

namespace caisson::app {

namespace {

class ConsolidationScene : public ParticleScene {
public:
  std::string type() const override { return "consolidation"; }

  void declare(ParameterVisitor& v) override {
    {
      Section s(v, "Consolidation");
      v.real("width", width_, "m", Range::positive(), "Width of the column");
      v.real("height", height_, "m", Range::positive(), "Height H of the column (drainage length)");
      v.real("dx", dx_, "m", Range::positive(), "Particle spacing (both phases)");
      v.real("load", load_, "Pa", Range::positive(), "Surcharge q applied on the top");
      v.real("ramp_time", ramp_, "s", Range::non_negative(),
             "The surcharge rises smoothly, q (1 - cos(pi t / t_r)) / 2, over this time (a few "
             "wave periods, so that the undrained state forms without ringing; 0 = a step)");
      v.reals("compare_at", compare_at_, "-", Range::positive(),
              "Time factors T_v at which u(z) is compared with the series");
      v.real("end_time_factor", end_tv_, "-", Range::positive(),
             "End of the run as a time factor T_v (the end time is T_v H^2 / c_v)");
      v.real("water_above", water_above_, "m", Range::non_negative(),
             "Thickness of a layer of free water above the soil (the drained face)");
      v.choice("side_walls", side_,
               sph::wall_slip_options({sph::WallSlip::free_slip, sph::WallSlip::no_slip}),
               "Condition of both phases on the side walls");
    }
    declare_saturated(v, soil_, water_, mixture_);
    declare_common(v, "Not used by the consolidation scene (it ends at the time factor "
                      "Consolidation/end_time_factor, t = T_v H^2 / c_v): simulated end time");
  }

  void check() const override {
    if (dx_ > 0.1 * height_)
      throw_out_of_range("Consolidation/dx", dx_, Range::open_closed(0, 0.1 * height_), "m",
                         "at least 10 particles over the height");
    check_saturated_soil(soil_, mixture_);
    for (double tv : compare_at_)
      if (tv > end_tv_ * (1 + 1e-9))
        throw_out_of_range("Consolidation/compare_at", tv, Range::open_closed(0, end_tv_), "-",
                           "a time factor the run reaches: at most "
                           "Consolidation/end_time_factor = " +
                               format_real(end_tv_));
  }

  double end_time() const override { return end_tv_ * height_ * height_ / cv(); }

  void build() override {
    make_system(dx_, "Consolidation/dx");
    auto& sys = *system_;
    sys.soil_model = std::make_unique<sph::SoilModel<2>>(soil_, sys.gravity(), dx_);
    sys.water_model =
        std::make_unique<sph::WaterModel<2>>(water_, sys.gravity(), height_ + water_above_);
    sys.mixture = std::make_unique<sph::MixtureModel<2>>(mixture_, soil_.grain_density,
                                                         water_.reference_density, gravity_);
    const sph::Vec<2> lo(0, 0), hi(width_, height_);
    add_saturated_soil(sys, sph::lattice_in_box<2>(lo, hi, dx_), dx_);
    if (water_above_ > 0) {
      const auto free_water = sph::lattice_in_box<2>(
          sph::Vec<2>(0, height_), sph::Vec<2>(width_, height_ + water_above_), dx_);
      std::int64_t id = static_cast<std::int64_t>(sys.water->size());
      for (const auto& p : free_water)
        sys.water->push_back(p, water_.reference_density * dx_ * dx_, water_.reference_density,
                             id++);
    }
    add_tank_walls(sys, lo, sph::Vec<2>(width_, 2.0 * height_), dx_, [this](const sph::Vec<2>& p) {
      return p[1] < 0 ? sph::WallSlip::no_slip : side_;
    });
    // The surcharge: the top row of soil carries q per its width dx (set in step()).
    auto& s = *sys.soil;
    s.a_ext.assign(s.size(), sph::Vec<2>::Zero());
    initialise_saturated(sys, dx_, height_, soil_.initial_k0());
    drag_limit_ = sys.mixture->relaxation_time();
    // The initial vertical effective stress by particle id (the arrays are reordered).
    std::int64_t max_id = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      max_id = std::max(max_id, s.id[i]);
    sigma_yy0_.assign(static_cast<std::size_t>(max_id + 1), 0.0);
    for (std::size_t i = 0; i < s.size(); ++i)
      sigma_yy0_[static_cast<std::size_t>(s.id[i])] = s.stress[i](1, 1);
  }

  sph::TimeStepChoice step() override {
    auto& s = *system_->soil;
    const double t = system_->time();
    const double f =
        (ramp_ > 0 && t < ramp_) ? 0.5 * (1 - std::cos(3.14159265358979 * t / ramp_)) : 1.0;
    for (std::size_t i = 0; i < s.size(); ++i)
      s.a_ext[i] = s.x0[i][1] > height_ - dx_ ? sph::Vec<2>(0.0, -f * load_ * dx_ / s.m[i])
                                              : sph::Vec<2>::Zero();
    return ParticleScene::step();
  }

  std::vector<std::string> columns() const override {
    return {"T_v", "U", "U_reference", "u_mean_over_u0", "drag_iterations", "kinetic_energy"};
  }

  std::vector<double> values() override {
    const auto& s = *system_->soil;
    const double tv = system_->time() * cv() / (height_ * height_);
    double u_sum = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      u_sum += s.epwp[i];
    // The carried load, once the surcharge is on (twice the ramp time); u0 from it thereafter.
    if (system_->time() >= 2 * ramp_) {
      load_carried_end_ = load_carried();
      if (load_carried_ <= 0)
        load_carried_ = load_carried_end_;
    }
    const double u_mean = s.size() ? u_sum / static_cast<double>(s.size()) / u0() : 0.0;
    // Isochrones at the requested time factors (first sample at or after each).
    while (next_compare_ < compare_at_.size() && tv >= compare_at_[next_compare_] * (1 - 1e-9)) {
      record_profile(compare_at_[next_compare_], tv);
      ++next_compare_;
    }
    // U is compared once the surcharge is fully on (twice the ramp time).
    if (tv > 0 && system_->time() >= 2 * ramp_) {
      u_t_.push_back(tv);
      u_measured_.push_back(1.0 - u_mean);
    }
    const double ke = Motion().add(s).add(*system_->water).kinetic_energy;
    return {tv,
            1.0 - u_mean,
            reference::terzaghi_degree(tv),
            u_mean,
            static_cast<double>(system_->mixture->report().iterations),
            ke};
  }

  void finish(const std::string& out_dir, Json& summary) override {
    summary["c_v"] = cv();
    summary["u0"] = u0();
    summary["load_carried_over_applied"] = load_carried_ / load_;
    summary["load_carried_end_over_applied"] = load_carried_end_ / load_;
    summary["m_v"] = mv();
    summary["explicit_drag_limit"] = drag_limit_;
    summary["dt_over_drag_limit"] = system_->previous_dt() / drag_limit_;
    summary["reference"] = "Terzaghi series, weakly compressible forms of c_v and u0 "
                           "(validation.md section 2)";
    Json iso = Json::object();
    std::ofstream f(out_dir + "/isochrones.csv");
    f << "T_v_target,T_v,z_over_H,u_over_u0,u_over_u0_reference,u_share,u_share_reference\n";
    double worst = 0;
    for (const auto& p : profiles_) {
      double num = 0, split = 0;
      for (std::size_t k = 0; k < p.z.size(); ++k) {
        const double ref = reference::terzaghi_u(p.z[k], p.tv);
        num += (p.u[k] - ref) * (p.u[k] - ref);
        // the undrained split over the middle half of the column (z/H in [0.25, 0.75])
        if (p.z[k] >= 0.25 && p.z[k] <= 0.75)
          split = std::max(split, std::abs(p.share[k] / p.share_ref[k] - 1.0));
        f << format_real(p.target) << "," << format_real(p.tv) << "," << format_real(p.z[k]) << ","
          << format_real(p.u[k]) << "," << format_real(ref) << "," << format_real(p.share[k]) << ","
          << format_real(p.share_ref[k]) << "\n";
      }
      const double l2 = p.z.empty() ? NAN : std::sqrt(num / static_cast<double>(p.z.size()));
      summary["errors"]["u_l2_Tv_" + format_real(p.target)] = l2;
      summary["errors"]["split_rel_max_Tv_" + format_real(p.target)] = split;
      worst = std::max(worst, l2);
    }
    summary["errors"]["u_l2_max"] = worst;
    // Degree of consolidation against the series over the run (after the ramp).
    double num = 0;
    for (std::size_t k = 0; k < u_t_.size(); ++k) {
      const double ref = reference::terzaghi_degree(u_t_[k]);
      num += (u_measured_[k] - ref) * (u_measured_[k] - ref);
    }
    summary["errors"]["U_l2"] =
        u_t_.empty() ? NAN : std::sqrt(num / static_cast<double>(u_t_.size()));
  }

  std::string plot_script() const override { return "plot_consolidation.py"; }

private:
  struct Profile {
    double target, tv;
    std::vector<double> z, u; ///< z/H from the top, u/u0, one value per row
    /// the pore water's share of the row's total vertical stress change, u / (dsigma'_v + u),
    /// and the undrained one of the tangent moduli, 1 / (1 + n M / K_f(z)) with the Tait
    /// K_f = gamma (p_h(z) + B) at the row's hydrostatic pressure
    std::vector<double> share, share_ref;
  };

  double mv() const {
    const auto& c = soil_.constitutive;
    const double K = c.youngs_modulus / (3 * (1 - 2 * c.poisson_ratio));
    const double G = c.youngs_modulus / (2 * (1 + c.poisson_ratio));
    return 1.0 / (K + 4.0 * G / 3.0);
  }
  double n_beta() const {
    return soil_.porosity / (water_.reference_density * water_.sound_speed * water_.sound_speed);
  }
  double cv() const {
    return mixture_.hydraulic_conductivity /
           (water_.reference_density * gravity_ * (mv() + n_beta()));
  }
  /// u0 of the carried load q_c once it is measured, of the applied q before.
  double u0() const {
    return (load_carried_ > 0 ? load_carried_ : load_) * mv() / (mv() + n_beta());
  }

  /// Mean total vertical stress change of the soil column: compression of the effective stress
  /// since t = 0 plus the excess pore pressure [Pa].
  double load_carried() const {
    const auto& s = *system_->soil;
    double sum = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      sum += sigma_yy0_[static_cast<std::size_t>(s.id[i])] - s.stress[i](1, 1) + s.epwp[i];
    return s.size() ? sum / static_cast<double>(s.size()) : 0.0;
  }

  /// Row-averaged u/u0 of the soil at the current state.
  void record_profile(double target, double tv) {
    const auto& s = *system_->soil;
    const int rows = static_cast<int>(std::lround(height_ / dx_));
    const auto nr = static_cast<std::size_t>(rows);
    std::vector<double> sum(nr, 0.0), total(nr, 0.0), p_h(nr, 0.0);
    std::vector<int> count(nr, 0);
    const auto& model = *system_->water_model;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto r = static_cast<std::size_t>(
          std::clamp(static_cast<int>(std::floor(s.x0[i][1] / dx_)), 0, rows - 1));
      sum[r] += s.epwp[i];
      total[r] += sigma_yy0_[static_cast<std::size_t>(s.id[i])] - s.stress[i](1, 1) + s.epwp[i];
      p_h[r] += model.hydrostatic_pressure(s.x[i]);
      ++count[r];
    }
    const double gamma = model.eos().gamma(), b = model.eos().b();
    const double n_m = soil_.porosity / mv();
    Profile p{target, tv, {}, {}, {}, {}};
    for (int ri = rows - 1; ri >= 0; --ri) {
      const auto r = static_cast<std::size_t>(ri);
      if (count[r] == 0)
        continue;
      p.z.push_back((height_ - (ri + 0.5) * dx_) / height_);
      p.u.push_back(sum[r] / count[r] / u0());
      p.share.push_back(total[r] != 0 ? sum[r] / total[r] : NAN);
      const double k_f = gamma * (p_h[r] / count[r] + b);
      p.share_ref.push_back(1.0 / (1.0 + n_m / k_f));
    }
    profiles_.push_back(p);
  }

  double width_ = 0.2, height_ = 1.0, dx_ = 0.05, load_ = 1e5, end_tv_ = 1.0, ramp_ = 0.1;
  std::vector<double> compare_at_ = {0.05, 0.1, 0.2, 0.5, 1.0};
  sph::WallSlip side_ = sph::WallSlip::free_slip;
  double water_above_ = 0.0;
  sph::SoilParameters soil_;
  sph::WaterParameters water_;
  sph::MixtureParameters mixture_;
  std::size_t next_compare_ = 0;
  std::vector<Profile> profiles_;
  std::vector<double> u_t_, u_measured_;
  std::vector<double> sigma_yy0_; ///< initial vertical effective stress by particle id [Pa]
  double load_carried_ = 0;       ///< q_c, measured at twice the ramp time [Pa]
  double load_carried_end_ = 0;   ///< the carried load at the last sample [Pa]
  double drag_limit_ = 0;
};

} // namespace

std::unique_ptr<Scene> make_consolidation_scene() {
  return std::make_unique<ConsolidationScene>();
}

} // namespace caisson::app
