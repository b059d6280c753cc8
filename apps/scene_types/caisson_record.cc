#include "apps/scene_types/caisson_record.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/parameters.h"

namespace caisson::app::caisson_scene {

void ForceAverages::add(const FaceForces& f, double epwp, double dt) {
  // Rounding as written: the forces' products rounded before the sum, the EPWP's fused (the
  // file is compiled with -ffp-contract=off; apps/CMakeLists.txt).
  time += dt;
  outer_friction += f.outer * dt;
  inner_friction += f.inner * dt;
  blade += f.blade * dt;
  water_vertical += f.water * dt;
  if (std::isfinite(epwp)) {
    epwp_blade = std::fma(epwp, dt, epwp_blade);
    epwp_time += dt;
  }
}

void ForceAverages::add_profile(const std::vector<double>& profile, double dt) {
  normal_epwp.resize(profile.size(), 0.0);
  normal_time.resize(profile.size(), 0.0);
  for (std::size_t k = 0; k < profile.size(); ++k)
    if (std::isfinite(profile[k])) {
      normal_epwp[k] += profile[k] * dt;
      normal_time[k] += dt;
    }
}

void ForceAverages::save(StateArchive& a, const std::string& prefix) const {
  ForceAverages copy = *this; // for_each hands out references
  copy.for_each([&](const char* name, double& v) { a.put(prefix + name, v); });
  copy.for_each_profile(
      [&](const char* name, std::vector<double>& v) { a.put(prefix + name, std::move(v)); });
}

void ForceAverages::load(const StateArchive& a, const std::string& prefix) {
  for_each([&](const char* name, double& v) { v = a.real(prefix + name); });
  for_each_profile([&](const char* name, std::vector<double>& v) { v = a.array(prefix + name); });
}

void Report::save(StateArchive& a, const std::string& prefix) const {
  Report copy = *this;
  copy.for_each_scalar([&](const char* name, double& v) { a.put(prefix + name, v); });
  copy.for_each_profile(
      [&](const char* name, std::vector<double>& v) { a.put(prefix + name, std::move(v)); });
  a.put_named(prefix + "figures", structure_figures);
  save_table(a, prefix + "sections.", kSectionColumns, sections);
  a.put(prefix + "outline_x", outline_x);
  a.put(prefix + "outline_y", outline_y);
}

void Report::load(const StateArchive& a, const std::string& prefix) {
  for_each_scalar([&](const char* name, double& v) { v = a.real(prefix + name); });
  for_each_profile([&](const char* name, std::vector<double>& v) { v = a.array(prefix + name); });
  structure_figures = a.named(prefix + "figures");
  sections = load_table(a, prefix + "sections.", kSectionColumns);
  // checkpoints written before the outline was recorded have none (no caisson in the plot)
  outline_x = a.has(prefix + "outline_x") ? a.array(prefix + "outline_x") : std::vector<double>();
  outline_y = a.has(prefix + "outline_y") ? a.array(prefix + "outline_y") : std::vector<double>();
}

template <std::size_t N>
void save_table(StateArchive& a, const std::string& prefix,
                const std::array<const char*, N>& columns,
                const std::vector<std::array<double, N>>& rows) {
  for (std::size_t c = 0; c < N; ++c) {
    std::vector<double> column;
    column.reserve(rows.size());
    for (const auto& r : rows)
      column.push_back(r[c]);
    a.put(prefix + columns[c], std::move(column));
  }
}

template <std::size_t N>
std::vector<std::array<double, N>> load_table(const StateArchive& a, const std::string& prefix,
                                              const std::array<const char*, N>& columns) {
  const std::size_t n = a.array(prefix + columns[0]).size();
  std::vector<std::array<double, N>> rows(n);
  for (std::size_t c = 0; c < N; ++c) {
    const auto& column = a.array(prefix + columns[c]);
    if (column.size() != n)
      throw InputError("Restart: checkpoint entry '" + prefix + columns[c] + "' has " +
                       std::to_string(column.size()) + " values, '" + prefix + columns[0] + "' " +
                       std::to_string(n) + ".");
    for (std::size_t k = 0; k < n; ++k)
      rows[k][c] = column[k];
  }
  return rows;
}

template void save_table(StateArchive&, const std::string&, const std::array<const char*, 6>&,
                         const std::vector<std::array<double, 6>>&);
template std::vector<std::array<double, 6>> load_table(const StateArchive&, const std::string&,
                                                       const std::array<const char*, 6>&);

std::string depth_tag(double depth) {
  std::ostringstream s;
  s << "d" << std::round(depth * 10) / 10 << "m";
  return s.str();
}

namespace {

/// "a,b,c\n": the header of a CSV file from its column names.
template <std::size_t N>
std::string csv_header(const std::array<const char*, N>& columns) {
  std::string h;
  for (std::size_t c = 0; c < N; ++c)
    h += std::string(c ? "," : "") + columns[c];
  return h + "\n";
}

template <std::size_t N>
void write_rows(std::ofstream& f, const std::vector<std::array<double, N>>& rows) {
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < N; ++c)
      f << (c ? "," : "") << format_real(r[c]);
    f << "\n";
  }
}

} // namespace

void write_resistance_csv(const std::string& path, const std::vector<ResistanceRow>& rows) {
  std::ofstream f(path);
  f << csv_header(kResistanceColumns);
  write_rows(f, rows);
}

void write_report_files(const std::string& out_dir, const Report& rep) {
  const std::string tag = depth_tag(rep.depth);
  std::ofstream f(out_dir + "/sidewall_pressure_" + tag + ".csv");
  // effective_pressure: the contact reactions on the outer face; stress_pressure: the soil's
  // effective stress 3 dx outside it (sph::sample_wall_stress; NaN: no sample in the window)
  f << "depth,effective_pressure,stress_pressure,k0_reference\n";
  for (std::size_t k = 0; k < rep.bin_depth.size(); ++k)
    f << format_real(rep.bin_depth[k]) << "," << format_real(rep.pressure[k]) << ","
      << format_real(k < rep.stress_pressure.size() ? rep.stress_pressure[k] : NAN) << ","
      << format_real(rep.k0_reference[k]) << "\n";
  if (!rep.sections.empty()) {
    std::ofstream h(out_dir + "/wall_sections_" + tag + ".csv");
    h << csv_header(kSectionColumns);
    write_rows(h, rep.sections);
  }
  if (!rep.outline_x.empty()) {
    std::ofstream o(out_dir + "/caisson_outline_" + tag + ".csv");
    o << "x,y\n";
    for (std::size_t k = 0; k < rep.outline_x.size() && k < rep.outline_y.size(); ++k)
      o << format_real(rep.outline_x[k]) << "," << format_real(rep.outline_y[k]) << "\n";
  }
  std::ofstream g(out_dir + "/pore_pressure_" + tag + ".csv");
  // epwp = pwp - p_hydrostatic, the hydrostatic pressure below the water level of the report
  g << "x,y,pwp,epwp,p_hydrostatic\n";
  for (std::size_t k = 0; k < rep.x.size(); ++k)
    g << format_real(rep.x[k]) << "," << format_real(rep.y[k]) << "," << format_real(rep.pwp[k])
      << "," << format_real(rep.epwp[k]) << "," << format_real(rep.p_hydrostatic[k]) << "\n";
  std::ofstream n(out_dir + "/epwp_normal_" + tag + ".csv");
  n << "distance,x,y,epwp\n";
  for (std::size_t k = 0; k < rep.normal_distance.size(); ++k)
    n << format_real(rep.normal_distance[k]) << "," << format_real(rep.normal_x[k]) << ","
      << format_real(rep.normal_y[k]) << "," << format_real(rep.normal_epwp[k]) << "\n";
}

void add_report_summary(Json& r, const Report& rep, const std::vector<ResistanceRow>& rows,
                        double band_width) {
  r["blade_depth"] = rep.actual_depth;
  r["epwp_blade"] = rep.epwp_blade;
  r["epwp_blade_max"] = rep.epwp_max;
  r["epwp_normal_peak"] = rep.normal_peak;
  r["epwp_normal_peak_distance"] = rep.normal_peak_distance;
  r["water_level"] = rep.water_level;
  r["peak_sidewall_pressure"] = rep.peak_pressure;
  r["peak_sidewall_depth"] = rep.peak_depth;
  r["peak_sidewall_stress"] = rep.peak_stress;
  r["peak_sidewall_stress_depth"] = rep.peak_stress_depth;
  // the stress measure's bin mean and its thrust against the at-rest one on the same bins
  // (sum of stress_pressure over sum of K0 sigma'_v, the bins it sampled): 1 for a wall at rest
  double stress_sum = 0, k0_sum = 0;
  std::size_t stress_bins = 0;
  for (std::size_t b = 0; b < rep.stress_pressure.size() && b < rep.k0_reference.size(); ++b)
    if (std::isfinite(rep.stress_pressure[b])) {
      stress_sum += rep.stress_pressure[b];
      k0_sum += rep.k0_reference[b];
      ++stress_bins;
    }
  r["sidewall_stress_mean"] = stress_bins ? stress_sum / static_cast<double>(stress_bins) : NAN;
  r["sidewall_stress_k0_ratio"] = k0_sum > 0 ? stress_sum / k0_sum : NAN;
  r["total_resistance"] = rep.total;
  r["outer_friction"] = rep.outer;
  r["inner_friction"] = rep.inner;
  r["blade_resistance"] = rep.blade;
  r["weight"] = rep.weight;
  r["buoyancy"] = rep.buoyancy;
  r["water_excess_force"] = rep.water_excess;
  r["sinking_coefficient"] = rep.sinking_coefficient;
  for (const auto& [name, value] : rep.structure_figures)
    r[name] = value;
  // The band before the report depth: mean and standard deviation of the rows (each row an
  // average over one timeseries interval; neighbouring rows are correlated, so the standard
  // deviation is the spread of the quantity, not the error of the mean).
  Json& band = r["band"];
  band["from_depth"] = rep.depth - band_width;
  band["to_depth"] = rep.depth;
  constexpr std::size_t total_column = 4;
  for (std::size_t c = 1; c < kResistanceColumns.size(); ++c) {
    double sum = 0, sum2 = 0;
    std::size_t count = 0;
    for (const auto& row : rows)
      if (row[0] > rep.depth - band_width && row[0] <= rep.depth + 1e-9 && std::isfinite(row[c])) {
        sum += row[c];
        sum2 = std::fma(row[c], row[c], sum2);
        ++count;
      }
    const double mean = count ? sum / static_cast<double>(count) : NAN;
    // (sum2 - count mean^2) / (count - 1), the last product fused
    const double var =
        count > 1 ? std::max(0.0, std::fma(-(static_cast<double>(count) * mean), mean, sum2) /
                                      static_cast<double>(count - 1))
                  : NAN;
    band[std::string(kResistanceColumns[c]) + "_mean"] = mean;
    band[std::string(kResistanceColumns[c]) + "_std"] = std::sqrt(var);
    if (c == total_column)
      band["rows"] = static_cast<double>(count);
  }
}

} // namespace caisson::app::caisson_scene
