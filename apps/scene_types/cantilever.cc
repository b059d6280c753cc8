/// The Timoshenko–Goodier cantilever (validation.md section 6), FE only: no particles, no time
/// loop.  Runs fem::run_cantilever() on each mesh of Study/meshes (coarse to fine) and writes
/// the convergence table (convergence.csv, summary.json "convergence").  The error checked is
/// errors.tip_deflection_rel = |u_y(L, 0) - reference| / |reference| on the FINEST mesh of the
/// study (the one with the most degrees of freedom).
///
/// deal.II's MPI (with p4est and Trilinos) is initialised here, only for this scene, unless the
/// program has done it already, and finalised when run_static() returns.

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "apps/scene.h"
#include "apps/scene_types/fe_setup.h"
#include "common/files.h"
#include "fem/cantilever.h"

namespace caisson::app {

namespace {

namespace fs = std::filesystem;

/// One mesh of the study: n_x by n_y cells (before Cantilever/refinements).
struct Mesh {
  int n_x = 0, n_y = 0;
  std::string name() const { return std::to_string(n_x) + "x" + std::to_string(n_y); }
};

/// Parses one "NXxNY" count; false if it is not two positive integers joined by x.
bool parse_mesh(const std::string& text, Mesh& m) {
  const auto x = text.find_first_of("xX");
  if (x == std::string::npos || x == 0 || x + 1 >= text.size())
    return false;
  const std::string a = text.substr(0, x), b = text.substr(x + 1);
  const auto digits = [](const std::string& s) {
    return !s.empty() && s.size() <= 6 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(a) || !digits(b))
    return false;
  m.n_x = std::stoi(a);
  m.n_y = std::stoi(b);
  return true;
}

/// Parses Study/meshes: a comma-separated list of NXxNY; throws InputError naming the entry.
std::vector<Mesh> parse_meshes(const std::string& path, const std::string& text) {
  std::vector<Mesh> meshes;
  if (trim(text).empty())
    return meshes;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item = trim(item);
    Mesh m;
    if (!parse_mesh(item, m))
      throw InputError("Parameter '" + path + "' = '" + text + "': entry '" + item +
                       "' is not a mesh NXxNY (cells along x 'x' cells across the depth, e.g. "
                       "16x4).");
    if (m.n_x < 1 || m.n_x > 10000 || m.n_y < 2 || m.n_y > 10000)
      throw InputError("Parameter '" + path + "' = '" + text + "': entry '" + item +
                       "' needs NX in [1, 10000] and NY in [2, 10000].");
    if (m.n_y % 2 != 0)
      throw InputError("Parameter '" + path + "' = '" + text + "': entry '" + item +
                       "' has an odd NY; NY must be even (the tip deflection is read at the "
                       "node y = 0).");
    meshes.push_back(m);
  }
  return meshes;
}

class CantileverScene : public Scene {
public:
  std::string type() const override { return "cantilever"; }

  void declare(ParameterVisitor& v) override {
    {
      Section s(v, "Cantilever");
      beam_.declare(v);
    }
    {
      Section s(v, "Study");
      v.text("meshes", meshes_,
             "Comma-separated meshes NXxNY (cells along the beam x cells across the depth, NY "
             "even), run one after the other as a convergence table, coarse to fine; each is "
             "refined Cantilever/refinements times more.  Empty: the single mesh "
             "Cantilever/n_x x Cantilever/n_y.  Cantilever/n_x and n_y are ignored otherwise");
      v.flag("warm_up", warm_up_,
             "Solve the first mesh once, untimed and unreported, before the table, so that the "
             "one-time start-up of the libraries (first factorisation) is not in its wall time");
    }
    {
      Section s(v, "Output");
      v.flag("plots", output_.plots, "Make the PNG plots at the end (needs python3-matplotlib)");
    }
  }

  void check() const override {
    beam_.check("Cantilever");
    parse_meshes("Study/meshes", meshes_);
  }

  void build() override {
    output_.particles = false;
    output_.particle_interval = 0.0;
    output_.timeseries_interval = 0.0;
  }

  double end_time() const override { return 0.0; }
  const OutputParameters& output() const override { return output_; }
  bool has_time_loop() const override { return false; }
  void finish(const std::string&, Json&) override {}
  std::string plot_script() const override { return "plot_cantilever.py"; }

  void run_static(const std::string& out_dir, Json& summary) override {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<Mesh> meshes = parse_meshes("Study/meshes", meshes_);
    const bool study = !meshes.empty();
    if (!study)
      meshes.push_back({beam_.n_x, beam_.n_y});

    // MPI for deal.II (p4est mesh, Trilinos solver): this scene's alone, unless already up.
    auto mpi = start_mpi(static_cast<unsigned int>(std::max(1, omp_get_max_threads())));

    struct Row {
      Mesh mesh;
      long cells_x, cells_y;
      fem::CantileverResult r;
    };
    if (warm_up_) {
      fem::CantileverParameters p = beam_;
      p.n_x = meshes.front().n_x;
      p.n_y = meshes.front().n_y;
      p.output_directory.clear();
      fem::run_cantilever(p);
    }
    std::vector<Row> rows;
    for (const Mesh& m : meshes) {
      fem::CantileverParameters p = beam_;
      p.n_x = m.n_x;
      p.n_y = m.n_y;
      if (!beam_.output_directory.empty()) {
        fs::path dir(beam_.output_directory);
        if (dir.is_relative())
          dir = fs::path(out_dir) / dir;
        if (study)
          dir /= m.name();
        p.output_directory = dir.string();
      }
      const long f = 1L << beam_.refinements;
      rows.push_back({m, m.n_x * f, m.n_y * f, fem::run_cantilever(p)});
      const Row& r = rows.back();
      std::printf("  cantilever %ldx%ld cells, Q%d, %llu dofs: tip %.10g m, error %.3e, %.3g s\n",
                  r.cells_x, r.cells_y, beam_.fe_degree, r.r.n_dofs, r.r.tip_deflection,
                  r.r.relative_error, r.r.wall_seconds);
      std::fflush(stdout);
    }

    // The finest mesh: the most degrees of freedom (the last of a coarse-to-fine list).
    std::size_t finest = 0;
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (rows[i].r.n_dofs >= rows[finest].r.n_dofs)
        finest = i;

    // Observed order of the error in the cell size h ~ 1 / sqrt(cells), from the previous row.
    const auto order = [&](std::size_t i) {
      if (i == 0)
        return std::nan("");
      const double e0 = rows[i - 1].r.relative_error, e1 = rows[i].r.relative_error;
      const double c0 = static_cast<double>(rows[i - 1].cells_x * rows[i - 1].cells_y);
      const double c1 = static_cast<double>(rows[i].cells_x * rows[i].cells_y);
      if (!(e0 > 0 && e1 > 0) || c0 == c1)
        return std::nan("");
      return std::log(e0 / e1) / (0.5 * std::log(c1 / c0));
    };

    Json conv = Json::array();
    {
      std::ofstream csv(out_dir + "/convergence.csv");
      csv << "mesh,cells_x,cells_y,cells,dofs,tip_deflection,reference,error,order,wall_seconds\n";
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const Row& r = rows[i];
        const long cells = r.cells_x * r.cells_y;
        const double ord = order(i);
        csv << r.cells_x << "x" << r.cells_y << "," << r.cells_x << "," << r.cells_y << "," << cells
            << "," << r.r.n_dofs << "," << format_real(r.r.tip_deflection) << ","
            << format_real(r.r.reference) << "," << format_real(r.r.relative_error) << ","
            << (std::isfinite(ord) ? format_real(ord) : "") << "," << format_real(r.r.wall_seconds)
            << "\n";
        Json j = Json::object();
        j["mesh"] = std::to_string(r.cells_x) + "x" + std::to_string(r.cells_y);
        j["cells"] = cells;
        j["dofs"] = r.r.n_dofs;
        j["tip_deflection"] = r.r.tip_deflection;
        j["error"] = r.r.relative_error;
        if (std::isfinite(ord))
          j["order"] = ord;
        j["wall_seconds"] = r.r.wall_seconds;
        conv.push_back(j);
      }
    }

    const Row& best = rows[finest];
    summary["errors"] = Json::object();
    summary["errors"]["tip_deflection_rel"] = best.r.relative_error;
    summary["error_mesh"] = std::to_string(best.cells_x) + "x" + std::to_string(best.cells_y) +
                            " (finest of the study, the most dofs)";
    summary["tip_deflection"] = best.r.tip_deflection;
    summary["reference_tip_deflection"] = best.r.reference;
    summary["reference"] =
        "Timoshenko-Goodier cantilever tip deflection P L^3/(3 E I) + (4 + 5 nu) P D^2 L/(24 E "
        "I) (validation.md section 6; plane strain with E/(1 - nu^2), nu/(1 - nu)); support at "
        "x = 0: " +
        choice_name(fem::CantileverParameters::clamp_options(), beam_.clamp);
    summary["fe_degree"] = beam_.fe_degree;
    summary["convergence"] = conv;
    // The keys every run's summary has (check_run.py): an FE-only run moves no particles.
    summary["particles"] = Json::object();
    summary["particle_steps_per_second"] = 0.0;

    mpi.reset(); // MPI_Finalize: nothing below uses MPI

    // Every run writes timeseries.csv; a static run has the one row of its final state.
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CsvWriter ts(out_dir + "/timeseries.csv",
                 {"time", "step", "dt", "dt_criterion", "wall_seconds"});
    ts.row({format_real(0.0), "0", format_real(0.0), "static", format_real(wall)});
  }

private:
  fem::CantileverParameters beam_;
  std::string meshes_ = "8x2, 16x4, 32x8, 64x16";
  bool warm_up_ = true;
  OutputParameters output_;
};

} // namespace

std::unique_ptr<Scene> make_cantilever_scene() {
  return std::make_unique<CantileverScene>();
}

} // namespace caisson::app
