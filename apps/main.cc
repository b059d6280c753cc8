/// caisson-sim: runs one scene.
///
///   caisson-sim SCENE.prm [--set Section/Sub/Key=value]... [--output DIR]
///               [--print-parameters] [--benchmark [STEPS]] [--threads N]
///               [--restart CHECKPOINT.h5 | RUN_DIR]
///
/// --restart continues a run from a checkpoint (Output/checkpoint_interval) bit-for-bit: the
/// scene file and --set options must give the same model (a change of any parameter but the
/// end depth or time and the output settings is refused, naming the keys; Scene::
/// restart_free_parameters()); a run directory means its newest checkpoint; the output goes to
/// the run directory the checkpoint is in, or, with --output NEWDIR (new or empty), to a copy
/// of it (apps/run_checks.h).
///
/// Every input error is found before anything is written: the options (a value that looks
/// like an option is refused), the scene file (a directory, a key set twice), the parameters
/// and their cross-checks, the output folder (an existing file, an uncreatable path), the
/// checkpoint (damaged, not HDF5, another scene, changed parameters).
///
/// Exit codes: 0 done, 1 internal error, 2 bad input (nothing was run), 3 the run went unstable
/// (the message names the cause; the outputs up to the last good state are kept).

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <omp.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "apps/plot_launcher.h"
#include "apps/prm_binding.h"
#include "apps/run.h"
#include "apps/run_checks.h"
#include "apps/scene.h"
#include "common/error.h"
#include "common/version.h"
#include "sph/io/checkpoint.h"

namespace {

using namespace caisson;
using namespace caisson::app;

const char* usage = "usage: caisson-sim SCENE.prm [--set Section/Sub/Key=value]... [--output DIR]\n"
                    "                   [--print-parameters] [--benchmark [STEPS]] [--threads N]\n"
                    "                   [--restart CHECKPOINT.h5 | RUN_DIR]\n"
                    "       caisson-sim --version | --help\n";

struct Arguments {
  std::string scene_file;
  std::vector<std::pair<std::string, std::string>> sets; // path, value
  std::string output_dir;
  bool print_parameters = false;
  bool benchmark = false;
  int benchmark_steps = 200;
  int threads = 0;
  std::string restart;
};

/// Adds one --set Section/Key=value; a key given twice is refused.
void add_set(Arguments& a, const std::string& s) {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("Option --set expects Section/Sub/Key=value, got '" + s + "'.");
  const std::string path = trim(s.substr(0, eq)), value = s.substr(eq + 1);
  for (const auto& [p, v] : a.sets)
    if (p == path)
      throw InputError("Parameter '" + path + "' is given twice with --set ('" + v + "' and '" +
                       value + "'); give it once.");
  a.sets.emplace_back(path, value);
}

Arguments parse_arguments(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    // The value of an option; one that looks like an option ("--output --threads 1") is a
    // forgotten value, not a name (a folder called "-x" is "./-x").
    const auto need_value = [&](const std::string& what) {
      if (i + 1 >= argc)
        throw InputError("Option " + arg + " needs " + what + ".\n" + usage);
      const std::string value = argv[++i];
      const bool option_like =
          value.size() > 1 && value[0] == '-' &&
          !(std::isdigit(static_cast<unsigned char>(value[1])) || value[1] == '.');
      if (option_like || value.empty())
        throw InputError("Option " + arg + " needs " + what + ", got " +
                         (value.empty() ? std::string("an empty value")
                                        : "'" + value + "', which is an option") +
                         (option_like
                              ? " (a name that starts with '-' is written './" + value + "')"
                              : std::string()) +
                         ".\n" + usage);
      return value;
    };
    if (arg == "--set") {
      add_set(a, need_value("Section/Key=value"));
    } else if (arg.rfind("--set=", 0) == 0) {
      add_set(a, arg.substr(6));
    } else if (arg == "--output" || arg == "-o") {
      a.output_dir = need_value("a directory");
    } else if (arg == "--print-parameters") {
      a.print_parameters = true;
    } else if (arg == "--benchmark") {
      a.benchmark = true;
      if (i + 1 < argc && argv[i + 1][0] != '-')
        a.benchmark_steps = parse_integer("--benchmark", argv[++i], Range::closed(1, 1e9));
    } else if (arg == "--threads") {
      a.threads = parse_integer("--threads", need_value("a number"), Range::closed(1, 1024));
    } else if (arg == "--restart") {
      a.restart = need_value("a checkpoint file or a run directory");
    } else if (arg == "--version") {
      const std::string scripts = plot_scripts_dir();
      std::cout << version_line()
                << "\nplot scripts: " << (scripts.empty() ? std::string("(not found)") : scripts)
                << "\n";
      std::exit(0);
    } else if (arg == "--help" || arg == "-h") {
      std::cout << usage << "scene types:";
      for (const auto& t : scene_types())
        std::cout << " " << t;
      std::cout << "\n";
      std::exit(0);
    } else if (!arg.empty() && arg[0] == '-') {
      throw InputError("Unknown option '" + arg + "'.\n" + usage);
    } else if (a.scene_file.empty()) {
      a.scene_file = arg;
    } else {
      throw InputError("Only one scene file may be given ('" + a.scene_file + "' and '" + arg +
                       "').\n" + usage);
    }
  }
  if (a.scene_file.empty())
    throw InputError(std::string("No scene file given.\n") + usage);
  return a;
}

/// A time for a message: six significant digits.
std::string format_time(double t) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", t);
  return buf;
}

/// The scene type: from --set Scene/type, else from the file.
std::string find_scene_type(const Arguments& a, const std::vector<PrmEntry>& entries) {
  for (const auto& [path, value] : a.sets)
    if (path == "Scene/type")
      return value;
  for (const auto& e : entries)
    if (e.path == "Scene/type")
      return e.value;
  std::string list;
  for (const auto& t : scene_types())
    list += (list.empty() ? "" : ", ") + t;
  throw InputError("Parameter 'Scene/type' is missing in '" + a.scene_file + "'; one of: " + list +
                   ".");
}

/// --restart PATH: a checkpoint file, or a run directory (its newest checkpoint).
std::string resolve_checkpoint(const std::string& path) {
  if (!std::filesystem::is_directory(path))
    return path; // read_checkpoint_header() says if it is missing
  const std::vector<std::string> files = checkpoint_files(path);
  if (files.empty())
    throw InputError("Restart: run directory '" + path +
                     "' has no checkpoints/step_N.h5 (was Output/checkpoint_interval > 0?).");
  return files.back();
}

/// Declares Scene/type and the scene's own parameters.
void visit_all(ParameterVisitor& v, Scene& scene, std::string& type) {
  {
    Section s(v, "Scene");
    v.choice("type", type, scene_types(), "The scene to run");
  }
  scene.declare(v);
}

/// The restart's checks before anything is written: the checkpoint (integrity, scene type),
/// the parameters against the checkpoint's, the folders.  Fills options.restart and
/// options.output_dir; returns the checkpoint's time.
double prepare_restart(const Arguments& args, const Scene& scene, const std::string& type,
                       RunOptions& options, std::string& copy_from) {
  options.restart = resolve_checkpoint(args.restart);
  const auto header = sph::io::read_checkpoint_header(options.restart);
  if (header.scene_type != type)
    throw InputError("Restart: checkpoint '" + options.restart + "' is of scene type '" +
                     header.scene_type + "', the scene file's is '" + type + "'.");
  if (!scene.restartable())
    throw InputError("Scene type '" + type +
                     "' does not support --restart (scenes that do: "
                     "caisson).");
  if (args.benchmark)
    throw InputError("--restart and --benchmark exclude each other.");
  const auto changes = check_restart_parameters(
      options.restart, sph::io::read_checkpoint_text(options.restart, "run.parameters"),
      options.parameters_text, scene.restart_free_parameters());
  const std::string run_dir = run_dir_of_checkpoint(options.restart);
  if (args.output_dir.empty())
    options.output_dir = run_dir;
  check_restart_dirs(options.restart, run_dir, options.output_dir);
  if (!same_dir(run_dir, options.output_dir))
    copy_from = run_dir;
  std::cout << "restart from " << options.restart << " (t = " << format_real(header.time)
            << " s, step " << header.step << "), output in " << options.output_dir
            << (copy_from.empty() ? "" : " (a copy of " + run_dir + ")") << "\n";
  for (const auto& c : changes)
    std::cout << "  changed: " << c.path << " = " << c.before << " -> " << c.after << "\n";
  return header.time;
}

int run(int argc, char** argv) {
  const Arguments args = parse_arguments(argc, argv);
  if (args.threads > 0)
    omp_set_num_threads(args.threads);
  namespace fs = std::filesystem;
  if (fs::is_directory(args.scene_file))
    throw InputError("Scene file '" + args.scene_file +
                     "' is a directory; give a .prm file (the scenes are in apps/scenes/).");
  if (!fs::exists(args.scene_file))
    throw InputError("Scene file '" + args.scene_file + "' not found.");
  const bool is_prm = fs::path(args.scene_file).extension() == ".prm";
  const std::vector<PrmEntry> entries =
      is_prm ? scan_prm_file(args.scene_file) : std::vector<PrmEntry>{};
  std::string type = find_scene_type(args, entries);
  parse_choice("Scene/type", type, scene_types());
  std::unique_ptr<Scene> scene = make_scene(type);
  const std::string base_dir = fs::path(args.scene_file).parent_path().string();

  std::string parameters_text;
  {
    dealii::ParameterHandler prm;
    PrmDeclarer declarer(prm);
    visit_all(declarer, *scene, type);
    if (is_prm)
      check_known_entries(entries, declarer.paths(), args.scene_file, type);
    for (const auto& [path, value] : args.sets)
      if (std::find(declarer.paths().begin(), declarer.paths().end(), path) ==
          declarer.paths().end())
        throw InputError("Unknown parameter '" + path + "' given with --set for scene type '" +
                         type + "'; run with --print-parameters to list this scene's parameters.");
    try {
      prm.parse_input(args.scene_file, "", false, true);
      for (const auto& [path, value] : args.sets) {
        const auto parts = split_path(path);
        for (std::size_t i = 0; i + 1 < parts.size(); ++i)
          prm.enter_subsection(parts[i]);
        prm.set(parts.back(), value);
        for (std::size_t i = 0; i + 1 < parts.size(); ++i)
          prm.leave_subsection();
      }
    } catch (const dealii::ExceptionBase& e) {
      std::ostringstream info;
      e.print_info(info);
      throw InputError("Cannot read scene file '" + args.scene_file + "': " + info.str());
    }
    MapParameterReader reader(parsed_values(prm, declarer.paths()),
                              base_dir.empty() ? "." : base_dir);
    visit_all(reader, *scene, type);
    scene->check_common();
    scene->check();
    if (scene->output().checkpoint_interval > 0 && !scene->restartable())
      throw InputError("Parameter 'Output/checkpoint_interval' = " +
                       format_real(scene->output().checkpoint_interval) + ": scene type '" + type +
                       "' does not write checkpoints (allowed: 0; scenes that do: caisson).");
    std::ostringstream text;
    prm.print_parameters(text, dealii::ParameterHandler::PRM);
    parameters_text = text.str();
    if (args.print_parameters) {
      std::cout << parameters_text;
      return 0;
    }
  } // the ParameterHandler is gone before anything is built

  RunOptions options;
  options.scene_file = args.scene_file;
  options.output_dir = args.output_dir.empty()
                           ? (fs::path("out") / fs::path(args.scene_file).stem()).string()
                           : args.output_dir;
  options.parameters_text = parameters_text;
  options.benchmark = args.benchmark;
  options.benchmark_steps = args.benchmark_steps;
  std::string copy_from; // --restart CHECKPOINT --output NEWDIR: the run folder to copy
  double restart_time = 0.0;
  if (!args.restart.empty())
    restart_time = prepare_restart(args, *scene, type, options, copy_from);
  check_output_dir(options.output_dir);

  scene->build();
  if (!options.restart.empty() && scene->end_time() < restart_time * (1 - 1e-12))
    throw InputError("Restart: the run ends at t = " + format_time(scene->end_time()) +
                     " s, before the checkpoint's t = " + format_time(restart_time) +
                     " s (a smaller end depth or time?); nothing would be continued.");
  create_output_dir(options.output_dir);
  if (!copy_from.empty())
    copy_run_for_restart(copy_from, options.restart, options.output_dir);
  return run_scene(*scene, options);
}

} // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const caisson::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const caisson::InstabilityError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 1;
  }
}
