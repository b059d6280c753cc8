#pragma once
/// @file
/// What the caisson scene (caisson.cc) records while it sinks: the dt-weighted sums of the
/// forces on the caisson, the reports written at the report depths, and the rows of
/// resistance.csv; with their output files, their summary.json entries and their restart state
/// (every value under its own name in the StateArchive).

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "common/json.h"
#include "common/state.h"

namespace caisson::app::caisson_scene {

/// The vertical contact forces of one step on the caisson [N per m out of plane]: the soil's on
/// the outer face, the inner face and the blade, and the water's on the whole surface.
struct FaceForces {
  double outer = 0, inner = 0, blade = 0, water = 0;
};

/// dt-weighted running sums of the forces on the caisson (one timeseries row, or the averaging
/// window before a report depth).
struct ForceAverages {
  double time = 0;           ///< summed dt [s]
  double outer_friction = 0; ///< sum of FaceForces::outer dt
  double inner_friction = 0; ///< sum of FaceForces::inner dt
  double blade = 0;          ///< sum of FaceForces::blade dt
  double water_vertical = 0; ///< sum of FaceForces::water dt
  /// sum of the hydrostatic buoyancy F_w dt (rho_w g times the wall area below the free water
  /// level; the reference the water's contact force is split against)
  double buoyancy = 0;
  double epwp_blade = 0; ///< sum of the EPWP under the blade dt, over the steps with water
                         ///< in the box below the blade
  double epwp_time = 0;  ///< summed dt of those steps [s]
  /// the EPWP profile along the bevel normal (BevelNormal) summed with dt, per sample point, and
  /// the summed dt of each point's samples (a point with no water around is left out)
  std::vector<double> normal_epwp, normal_time;

  void clear() { *this = ForceAverages(); }
  /// Adds one step of length dt (an EPWP that is not finite, no water in the box, is left out).
  void add(const FaceForces& f, double epwp, double dt);
  /// Adds the hydrostatic buoyancy F_w [N/m] of one step of length dt.
  void add_buoyancy(double f_w, double dt) { buoyancy += f_w * dt; }
  /// Adds one step of the bevel-normal profile (NaN entries are left out).
  void add_profile(const std::vector<double>& profile, double dt);
  /// Calls f(name, value) for every sum (the restart keys).
  template <class F>
  void for_each(F&& f) {
    f("time", time);
    f("outer_friction", outer_friction);
    f("inner_friction", inner_friction);
    f("blade", blade);
    f("water_vertical", water_vertical);
    f("buoyancy", buoyancy);
    f("epwp_blade", epwp_blade);
    f("epwp_time", epwp_time);
  }
  template <class F>
  void for_each_profile(F&& f) {
    f("normal_epwp", normal_epwp);
    f("normal_time", normal_time);
  }
  void save(StateArchive& a, const std::string& prefix) const;
  void load(const StateArchive& a, const std::string& prefix);
};

/// One row of resistance.csv: the blade depth and the force averages of one timeseries row.
using ResistanceRow = std::array<double, 6>;
/// The columns of resistance.csv, the names of a ResistanceRow's entries.
inline const std::array<const char*, 6> kResistanceColumns = {
    "depth",     "outer_friction", "inner_friction", "blade_resistance", "total_resistance",
    "epwp_blade"};

/// One row of an FE caisson's wall section resultants (Structure::section_table()).
using SectionRow = std::array<double, 6>;
/// The columns of wall_sections_<depth>.csv, the names of a SectionRow's entries.
inline const std::array<const char*, 6> kSectionColumns = {
    "height", "x_min", "x_max", "normal_force", "shear_force", "bending_moment"};

/// The state at one report depth.
struct Report {
  double depth = 0;                ///< the report depth asked for [m]
  double actual_depth = 0;         ///< the blade depth when it was written [m]
  double epwp_blade = 0;           ///< mean EPWP under the blade over the averaging window [Pa]
  double epwp_max = 0;             ///< largest EPWP in the box under the blade at the report [Pa]
  double peak_pressure = 0;        ///< largest sidewall effective pressure [Pa]
  double peak_depth = 0;           ///< its depth [m]
  double peak_stress = 0;          ///< largest sidewall pressure of the stress measure [Pa]
  double peak_stress_depth = 0;    ///< its depth [m]
  double water_level = 0;          ///< the free water level the EPWP is referred to [m]
  double normal_peak = 0;          ///< largest EPWP of the bevel-normal profile [Pa]
  double normal_peak_distance = 0; ///< its distance from the bevel's midpoint [m]
  double total = 0, outer = 0, inner = 0, blade = 0; ///< resistances over the window [N/m]
  /// Self-weight sinking (docs/caisson.md): the weight G = M g + F_jack, the hydrostatic
  /// buoyancy F_w, the water's contact force beyond F_w (counted in the blade resistance
  /// R_b) and K_st = (G - F_w) / (R_f + R_b), over the window [N/m, -]
  double weight = 0, buoyancy = 0, water_excess = 0, sinking_coefficient = 0;
  std::vector<double> bin_depth, pressure, k0_reference; ///< sidewall pressure profile
  /// the same bins from the soil's stress 3 dx outside the face (NaN: no sample) [Pa]
  std::vector<double> stress_pressure;
  std::vector<double> x, y, pwp, epwp, p_hydrostatic; ///< every water particle
  /// the time-averaged EPWP along the bevel normal: distance from the bevel's midpoint, world
  /// position, EPWP [m, m, m, Pa]
  std::vector<double> normal_distance, normal_x, normal_y, normal_epwp;
  std::vector<std::pair<std::string, double>> structure_figures; ///< Structure::figures()
  std::vector<SectionRow> sections; ///< FE: wall section resultants (rigid: none)
  /// The caisson's outline at the report (Structure::surface(): the vertices of the open chain
  /// from the top of the inner face round the blade to the top of the outer face; world frame).
  std::vector<double> outline_x, outline_y;

  /// Calls f(name, value) for every scalar, f(name, array) for every profile (restart keys).
  template <class F>
  void for_each_scalar(F&& f) {
    f("depth", depth);
    f("actual_depth", actual_depth);
    f("epwp_blade", epwp_blade);
    f("epwp_max", epwp_max);
    f("peak_pressure", peak_pressure);
    f("peak_depth", peak_depth);
    f("peak_stress", peak_stress);
    f("peak_stress_depth", peak_stress_depth);
    f("water_level", water_level);
    f("normal_peak", normal_peak);
    f("normal_peak_distance", normal_peak_distance);
    f("total", total);
    f("outer", outer);
    f("inner", inner);
    f("blade", blade);
    f("weight", weight);
    f("buoyancy", buoyancy);
    f("water_excess", water_excess);
    f("sinking_coefficient", sinking_coefficient);
  }
  template <class F>
  void for_each_profile(F&& f) {
    f("bin_depth", bin_depth);
    f("pressure", pressure);
    f("k0_reference", k0_reference);
    f("stress_pressure", stress_pressure);
    f("x", x);
    f("y", y);
    f("pwp", pwp);
    f("epwp", epwp);
    f("p_hydrostatic", p_hydrostatic);
    f("normal_distance", normal_distance);
    f("normal_x", normal_x);
    f("normal_y", normal_y);
    f("normal_epwp", normal_epwp);
  }
  void save(StateArchive& a, const std::string& prefix) const;
  void load(const StateArchive& a, const std::string& prefix);
};

/// "d7m", "d36m", "d4.5m": the tag of a report depth in file names and summary keys.
std::string depth_tag(double depth);

/// Writes resistance.csv.
void write_resistance_csv(const std::string& path, const std::vector<ResistanceRow>& rows);
/// Writes a report's sidewall_pressure_<tag>.csv, wall_sections_<tag>.csv (FE),
/// caisson_outline_<tag>.csv and pore_pressure_<tag>.csv into `out_dir`.
void write_report_files(const std::string& out_dir, const Report& report);
/// The summary.json entries of a report, with the mean and standard deviation of the
/// resistance rows in the band of `band` metres of blade advance before its depth.
void add_report_summary(Json& entry, const Report& report, const std::vector<ResistanceRow>& rows,
                        double band);

/// Restart: a table of rows as one array per named column, and back.
template <std::size_t N>
void save_table(StateArchive& a, const std::string& prefix,
                const std::array<const char*, N>& columns,
                const std::vector<std::array<double, N>>& rows);
template <std::size_t N>
std::vector<std::array<double, N>> load_table(const StateArchive& a, const std::string& prefix,
                                              const std::array<const char*, N>& columns);

} // namespace caisson::app::caisson_scene
