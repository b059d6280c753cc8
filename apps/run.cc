#include "apps/run.h"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "apps/plot_launcher.h"
#include "common/error.h"
#include "common/files.h"
#include "common/version.h"
#include "sph/io/checkpoint.h"
#include "sph/io/particle_output.h"

namespace caisson::app {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string format_duration(double s) {
  char buf[32];
  if (s < 0 || !std::isfinite(s))
    return "?";
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600)
    std::snprintf(buf, sizeof(buf), "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof(buf), "%ld:%02ld", t / 60, t % 60);
  return buf;
}

/// Counts of moving particles per phase.
Json particle_counts(sph::ParticleSystem<2>* sys, long& moving) {
  Json j = Json::object();
  moving = 0;
  if (!sys)
    return j;
  if (sys->water) {
    j["water"] = static_cast<long>(sys->water->size());
    moving += static_cast<long>(sys->water->size());
  }
  if (sys->soil) {
    j["soil"] = static_cast<long>(sys->soil->size());
    moving += static_cast<long>(sys->soil->size());
  }
  if (sys->walls)
    j["walls"] = static_cast<long>(sys->walls->size());
  return j;
}

/// Time-step statistics over the run.
struct StepStats {
  long steps = 0;
  double dt_min = 1e300, dt_max = 0, dt_sum = 0;
  std::map<std::string, long> criteria;
  void add(const sph::TimeStepChoice& c) {
    ++steps;
    dt_min = std::min(dt_min, c.dt);
    dt_max = std::max(dt_max, c.dt);
    dt_sum += c.dt;
    ++criteria[c.criterion];
  }
  /// Restart: the statistics under "run.dt_*".
  void save(StateArchive& a) const {
    a.put_count("run.dt_steps", steps);
    a.put("run.dt_min", dt_min);
    a.put("run.dt_max", dt_max);
    a.put("run.dt_sum", dt_sum);
    std::vector<std::pair<std::string, double>> counts;
    for (const auto& [k, v] : criteria)
      counts.emplace_back(k, static_cast<double>(v));
    a.put_named("run.dt_criteria", counts);
  }
  void load(const StateArchive& a) {
    steps = a.count("run.dt_steps");
    dt_min = a.real("run.dt_min");
    dt_max = a.real("run.dt_max");
    dt_sum = a.real("run.dt_sum");
    criteria.clear();
    for (const auto& [name, count] : a.named("run.dt_criteria"))
      criteria[name] = std::lround(count);
  }
  Json json() const {
    Json j = Json::object();
    j["min"] = steps ? dt_min : 0.0;
    j["max"] = dt_max;
    j["mean"] = steps ? dt_sum / static_cast<double>(steps) : 0.0;
    Json c = Json::object();
    for (const auto& [k, v] : criteria)
      c[k] = v;
    j["criteria"] = c;
    return j;
  }
};

/// Runs the scene's plot script on the output folder (an argument vector, no shell).
void make_plots(const Scene& scene, const std::string& out_dir) {
  const std::string script = scene.plot_script();
  if (script.empty())
    return;
  const std::string dir = plot_scripts_dir();
  const fs::path path = fs::path(dir.empty() ? "." : dir) / script;
  if (dir.empty() || !fs::exists(path)) {
    std::cerr << "warning: plot script " << path << " not found; no PNG made\n";
    return;
  }
  std::string error;
  const int rc = run_python_script(path.string(), {out_dir}, error);
  if (rc != 0)
    std::cerr << "warning: plotting failed (python3 " << path << " " << fs::path(out_dir) << ": "
              << (rc < 0 ? error : "exit status " + std::to_string(rc))
              << "); is python3-matplotlib installed? The results are complete without it.\n";
}

int run_benchmark(Scene& scene, const RunOptions& options) {
  auto* sys = scene.particles();
  if (!sys)
    throw InputError("--benchmark needs a scene with particles.");
  for (int i = 0; i < 10; ++i)
    scene.step();
  sys->timers() = sph::StepTimers();
  // the implicit drag's CG iterations of every timed step (read after the step, not timed)
  std::vector<int> cg_iterations;
  double wall = 0.0;
  for (int i = 0; i < options.benchmark_steps; ++i) {
    const auto t0 = Clock::now();
    scene.step();
    wall += since(t0);
    if (sys->mixture)
      cg_iterations.push_back(sys->mixture->report().iterations);
  }
  long moving = 0;
  const Json counts = particle_counts(sys, moving);
  const double pss = static_cast<double>(moving) * options.benchmark_steps / wall;
  const auto& t = sys->timers();
  const double per = 1e3 / options.benchmark_steps;
  const double total = t.neighbours + t.interactions + t.integration + t.structure;
  std::printf("benchmark: scene %s, %ld moving particles (%s), %d threads\n", scene.type().c_str(),
              moving, counts.dump(-1).c_str(), omp_get_max_threads());
  std::printf("  steps: %d, wall %.3f s, %.3f ms per step\n", options.benchmark_steps, wall,
              1e3 * wall / options.benchmark_steps);
  std::printf("  particle-steps per second: %.4g\n", pss);
  std::printf("  per step: neighbour search %.3f ms (%.0f%%), interactions %.3f ms (%.0f%%), "
              "integration %.3f ms (%.0f%%)\n",
              t.neighbours * per, 100 * t.neighbours / total, t.interactions * per,
              100 * t.interactions / total, t.integration * per, 100 * t.integration / total);
  if (t.structure > 0)
    std::printf("  structure (contact-load mapping + solve): %.3f ms (%.1f%% of the step)\n",
                t.structure * per, 100 * t.structure / total);
  Json cg = Json::object();
  if (!cg_iterations.empty()) {
    long sum = 0;
    int largest = 0;
    for (const int it : cg_iterations) {
      sum += it;
      largest = std::max(largest, it);
    }
    const double mean = static_cast<double>(sum) / static_cast<double>(cg_iterations.size());
    std::printf("  implicit drag: %.1f CG iterations per step (largest %d)\n", mean, largest);
    cg["mean"] = mean;
    cg["max"] = largest;
  }
  Json j = Json::object();
  j["scene"] = scene.type();
  j["particles"] = counts;
  j["threads"] = omp_get_max_threads();
  j["steps"] = options.benchmark_steps;
  j["wall_seconds"] = wall;
  j["particle_steps_per_second"] = pss;
  Json split = Json::object();
  split["neighbours_ms"] = t.neighbours * per;
  split["interactions_ms"] = t.interactions * per;
  split["integration_ms"] = t.integration * per;
  split["structure_ms"] = t.structure * per;
  j["per_step"] = split;
  if (!cg_iterations.empty())
    j["drag_cg_iterations"] = cg;
  fs::create_directories(options.output_dir);
  write_file_atomically((fs::path(options.output_dir) / "benchmark.json").string(),
                        j.dump() + "\n");
  return 0;
}

/// checkpoints/step_NNNNNNNN.h5 of a run directory.
std::string checkpoint_path(const std::string& out, long step) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "step_%08ld.h5", step);
  return (fs::path(out) / "checkpoints" / buf).string();
}

/// Deletes all but the newest `keep` checkpoints of `out`.
void prune_checkpoints(const std::string& out, int keep) {
  const std::vector<std::string> files = checkpoint_files(out);
  for (std::size_t k = 0; k + static_cast<std::size_t>(keep) < files.size(); ++k)
    fs::remove(files[k]);
}

} // namespace

std::vector<std::string> checkpoint_files(const std::string& run_dir) {
  std::vector<std::string> files;
  const fs::path dir = fs::path(run_dir) / "checkpoints";
  if (!fs::is_directory(dir))
    return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("step_", 0) == 0 && e.path().extension() == ".h5")
      files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end()); // the step numbers are zero-padded
  return files;
}

namespace {

/// The next-output-time logic shared by the time series, the particle outputs and the
/// checkpoints: an output is due at the first step that reaches `next` (within `eps`) and at the
/// last step; `next` then moves past the step's time by whole intervals.
struct OutputSchedule {
  double next = 0.0;       ///< the next output time [s]
  double interval = 1e300; ///< the time between outputs [s] (> 0)
  bool every_step = false; ///< due at every step (Output/timeseries_interval = 0)
  bool enabled = true;     ///< false: never due (no checkpoints)

  /// Whether a step that ended at time t (the last step: at_end) is due; if so moves `next`.
  bool due(double t, bool at_end, double eps) {
    if (!enabled || !(t >= next - eps || at_end))
      return false;
    while (next <= t + eps)
      next += interval;
    if (every_step)
      next = t;
    return true;
  }
};

/// The run loop's schedules, last step, statistics and wall clock: its restart state.
struct LoopState {
  OutputSchedule samples, particles, checkpoints;
  sph::TimeStepChoice last; ///< the last step (its dt and criterion go to the time series)
  StepStats stats;
  double wall_before = 0.0; ///< wall time of the runs before a restart [s]
  long steps_start = 0;     ///< steps taken before a restart

  /// The schedules of a fresh run with the output settings `op` and the end time `end`.
  LoopState(const OutputParameters& op, double end) {
    last.criterion = "initial";
    samples.next = op.timeseries_interval;
    samples.interval = op.timeseries_interval > 0 ? op.timeseries_interval : 1e300;
    samples.every_step = op.timeseries_interval == 0;
    particles.next = op.particle_interval > 0 ? op.particle_interval : end;
    particles.interval = op.particle_interval > 0 ? op.particle_interval : end;
    checkpoints.enabled = op.checkpoint_interval > 0;
    checkpoints.next = op.checkpoint_interval > 0 ? op.checkpoint_interval : 1e300;
    checkpoints.interval = op.checkpoint_interval;
  }

  /// Restart: the state under "run.*".
  void save(StateArchive& a, double wall_total, const std::string& parameters_text) const {
    a.put("run.next_sample", samples.next);
    a.put("run.next_output", particles.next);
    a.put("run.next_checkpoint", checkpoints.next);
    a.put("run.last_dt", last.dt);
    a.put_text("run.last_criterion", last.criterion);
    a.put("run.wall_seconds", wall_total);
    a.put_text("run.parameters", parameters_text);
    stats.save(a);
  }
  void load(const StateArchive& a) {
    samples.next = a.real("run.next_sample");
    particles.next = a.real("run.next_output");
    checkpoints.next = a.real("run.next_checkpoint");
    last.dt = a.real("run.last_dt");
    last.criterion = a.text("run.last_criterion");
    wall_before = a.real("run.wall_seconds");
    stats.load(a);
    steps_start = stats.steps;
  }
};

/// Restart: the particles, the clock, the scene's and the run loop's state of the checkpoint.
void restore(Scene& scene, const RunOptions& options, LoopState& loop) {
  auto& sys = *scene.particles();
  StateArchive restored;
  sph::io::read_checkpoint(options.restart, sys, restored);
  scene.load_state(restored);
  loop.load(restored);
  // A changed interval takes effect from the next checkpoint on.
  if (scene.output().checkpoint_interval > 0)
    loop.checkpoints.next =
        std::min(loop.checkpoints.next, sys.time() + scene.output().checkpoint_interval);
  // main() has compared the parameters with the checkpoint's (apps/run_checks.h): only those
  // that cannot alter the model may differ.
}

/// The files a time loop writes as it goes: the time series, the particle outputs and the
/// checkpoints.
class RunOutputs {
public:
  RunOutputs(Scene& scene, const RunOptions& options)
      : scene_(scene)
      , options_(options)
      , sys_(*scene.particles()) {
    const std::string& out = options.output_dir;
    const bool restart = !options.restart.empty();
    std::vector<std::string> columns = {"time", "step", "dt", "dt_criterion", "wall_seconds"};
    for (const auto& c : scene.columns())
      columns.push_back(c);
    const std::string ts_path = (fs::path(out) / "timeseries.csv").string();
    ts_ = restart ? CsvWriter::append_after(ts_path, columns, sys_.time())
                  : CsvWriter(ts_path, columns);
    // A fresh run forgets the checkpoints an earlier run left in the same directory (a later
    // --restart RUN_DIR would otherwise continue the wrong run).
    if (!restart)
      for (const std::string& file : checkpoint_files(out))
        fs::remove(file);
    if (scene.output().particles) {
      particles_ = std::make_unique<sph::io::ParticleOutput<2>>(out);
      if (restart)
        particles_->truncate_after(sys_.time());
    }
  }

  /// One row of timeseries.csv: the clock, the last step and the scene's values.
  void sample(const sph::TimeStepChoice& last, double wall_total) {
    std::vector<std::string> row = {format_real(sys_.time()), std::to_string(sys_.step_count()),
                                    format_real(last.dt), last.criterion, format_real(wall_total)};
    for (double v : scene_.values())
      row.push_back(format_real(v));
    ts_.row(row);
  }

  /// The particle output (with the scene's meshes) and the scene's own files of an output time.
  void write_particles() {
    const auto t0 = Clock::now();
    if (particles_) {
      sys_.refresh_output_fields();
      particles_->write(sys_, scene_.output_meshes());
    }
    scene_.write_output_time(options_.output_dir);
    sys_.timers().other += since(t0);
  }

  void write_checkpoint(const LoopState& loop, double wall_total) {
    const auto t0 = Clock::now();
    StateArchive a;
    loop.save(a, wall_total, options_.parameters_text);
    scene_.save_state(a);
    const std::string& out = options_.output_dir;
    fs::create_directories(fs::path(out) / "checkpoints");
    sph::io::write_checkpoint(checkpoint_path(out, sys_.step_count()), sys_, a, scene_.type());
    prune_checkpoints(out, scene_.output().checkpoint_keep);
    sys_.timers().other += since(t0);
  }

private:
  Scene& scene_;
  const RunOptions& options_;
  sph::ParticleSystem<2>& sys_;
  CsvWriter ts_;
  std::unique_ptr<sph::io::ParticleOutput<2>> particles_;
};

/// The progress report.  On a terminal: one line rewritten in place twice a second
/// (percentage, time, steps per second, time left), cleared before each rewrite so that a
/// shorter line leaves nothing of a longer one.  Otherwise (a batch job, a log file): one line
/// each time the run passes another kProgressFraction of its simulated time, and at the end:
/// percentage, time, step, dt and the criterion that set it, elapsed and left wall time.
class Progress {
public:
  /// The share of the simulated time between two lines of a batch job's progress.
  static constexpr double kProgressFraction = 0.05;

  Progress(Clock::time_point t0, double t_start, long steps_start, double end)
      : t0_(t0)
      , t_start_(t_start)
      , steps_start_(steps_start)
      , end_(end)
      , terminal_(isatty(fileno(stdout)))
      , last_(Clock::now())
      , next_fraction_(next_mark(t_start / end)) {}

  void update(double t, long steps, const sph::TimeStepChoice& last, bool at_end) {
    const double fraction = t / end_;
    if (terminal_) {
      if (!(since(last_) > 0.5 || at_end))
        return;
      last_ = Clock::now();
      const double wall = since(t0_);
      // "\r\033[K": back to the start of the line and clear it
      std::printf("\r\033[K  %5.1f%%  t = %.4g s  %.0f steps/s  left %s", 100 * fraction, t,
                  static_cast<double>(steps - steps_start_) / wall, left(t, wall).c_str());
      std::fflush(stdout);
      return;
    }
    if (!(fraction >= next_fraction_ - 1e-12 || at_end))
      return;
    next_fraction_ = next_mark(fraction);
    const double wall = since(t0_);
    std::printf("progress %5.1f%%  t = %.6g s of %.6g s  step %ld  dt = %.3e s (%s)  elapsed %s  "
                "left %s\n",
                100 * fraction, t, end_, steps, last.dt, last.criterion.c_str(),
                format_duration(wall).c_str(), at_end ? "0:00" : left(t, wall).c_str());
    std::fflush(stdout);
  }
  /// Ends the terminal's line (after the last step or a failure).
  void close() const {
    if (terminal_)
      std::printf("\n");
  }

private:
  /// The first multiple of kProgressFraction above `fraction`.
  static double next_mark(double fraction) {
    return (std::floor(fraction / kProgressFraction + 1e-9) + 1) * kProgressFraction;
  }
  /// The wall time left at the rate since the start (of this run or restart).
  std::string left(double t, double wall) const {
    const double done = (t - t_start_) / (end_ - t_start_);
    return format_duration(done > 0 ? wall * (1 - done) / done : -1);
  }

  Clock::time_point t0_;
  double t_start_;
  long steps_start_;
  double end_;
  bool terminal_;
  Clock::time_point last_;
  double next_fraction_;
};

/// Steps the scene to its end time with its outputs; returns the message of an instability
/// (empty: the run completed).
std::string run_time_loop(Scene& scene, RunOutputs& outputs, LoopState& loop, bool restart,
                          Clock::time_point t0) {
  auto& sys = *scene.particles();
  const double end = scene.end_time();
  const double t_eps = 1e-12 * end;
  const auto wall_total = [&]() { return loop.wall_before + since(t0); };
  Progress progress(t0, sys.time(), loop.steps_start, end);
  try {
    if (!restart) {
      outputs.sample(loop.last, wall_total());
      outputs.write_particles();
    }
    while (sys.time() < end - t_eps && !scene.finished()) {
      loop.last = scene.step();
      loop.stats.add(loop.last);
      const double t = sys.time();
      const bool at_end = t >= end - t_eps || scene.finished();
      if (loop.samples.due(t, at_end, t_eps))
        outputs.sample(loop.last, wall_total());
      if (loop.particles.due(t, at_end, t_eps))
        outputs.write_particles();
      if (loop.checkpoints.due(t, at_end, t_eps))
        outputs.write_checkpoint(loop, wall_total());
      progress.update(t, sys.step_count(), loop.last, at_end);
    }
    progress.close();
  } catch (const InstabilityError& e) {
    progress.close();
    return e.what();
  }
  return "";
}

/// The summary of a time-loop run (status, clock, counts, time step, timers), then the scene's
/// figures (Scene::finish).
void write_summary(Scene& scene, const RunOptions& options, const LoopState& loop,
                   const std::string& failure, double wall, Json& summary) {
  auto* sys = scene.particles();
  long moving = 0;
  summary["status"] = failure.empty() ? "completed" : "unstable";
  if (!failure.empty())
    summary["message"] = failure;
  summary["end_time"] = scene.end_time();
  summary["simulated_time"] = sys->time();
  summary["wall_seconds"] = loop.wall_before + wall;
  if (!options.restart.empty()) {
    summary["restarted_from"] = options.restart;
    summary["wall_seconds_since_restart"] = wall;
  }
  summary["steps"] = sys->step_count();
  summary["particles"] = particle_counts(sys, moving);
  summary["particle_steps_per_second"] =
      wall > 0 ? static_cast<double>(moving) *
                     static_cast<double>(loop.stats.steps - loop.steps_start) / wall
               : 0.0;
  summary["time_step"] = loop.stats.json();
  const auto& t = sys->timers();
  Json tj = Json::object();
  tj["neighbours"] = t.neighbours;
  tj["interactions"] = t.interactions;
  tj["integration"] = t.integration;
  tj["structure"] = t.structure;
  tj["output_and_other"] = t.other;
  summary["timers_seconds"] = tj;
  summary["errors"] = Json::object();
  if (failure.empty()) {
    scene.finish(options.output_dir, summary);
  } else {
    // The results up to the last good state (e.g. the caisson's reports at the depths already
    // passed); a scene whose figures need the whole run may fail here, which is not an error.
    try {
      scene.finish(options.output_dir, summary);
    } catch (const std::exception& e) {
      summary["finish_message"] = std::string("no final figures: ") + e.what();
    }
  }
  write_file_atomically((fs::path(options.output_dir) / "summary.json").string(),
                        summary.dump() + "\n");
}

/// A scene without a time loop (FE only): its work, the summary and the plots.
int run_static_scene(Scene& scene, const RunOptions& options, Json& summary, Clock::time_point t0) {
  const std::string& out = options.output_dir;
  scene.run_static(out, summary);
  summary["status"] = "completed";
  summary["wall_seconds"] = since(t0);
  summary["steps"] = 0;
  write_file_atomically((fs::path(out) / "summary.json").string(), summary.dump() + "\n");
  if (scene.output().plots)
    make_plots(scene, out);
  return 0;
}

} // namespace

int run_scene(Scene& scene, const RunOptions& options) {
  fs::create_directories(options.output_dir);
  if (options.benchmark)
    return run_benchmark(scene, options);

  const std::string& out = options.output_dir;
  write_file_atomically((fs::path(out) / "parameters.prm").string(), options.parameters_text);
  const auto t0 = Clock::now();
  Json summary = Json::object();
  summary["scene"] = scene.type();
  summary["scene_file"] = options.scene_file;
  summary["version"] = project_version();
  summary["git_commit"] = git_commit();
  summary["threads"] = omp_get_max_threads();
  if (!scene.has_time_loop())
    return run_static_scene(scene, options, summary, t0);

  const bool restart = !options.restart.empty();
  if ((restart || scene.output().checkpoint_interval > 0) && !scene.restartable())
    throw std::logic_error("run_scene: scene type '" + scene.type() +
                           "' has no checkpoints (main() checks this before the build)");
  LoopState loop(scene.output(), scene.end_time());
  if (restart)
    restore(scene, options, loop);
  RunOutputs outputs(scene, options);
  const std::string failure = run_time_loop(scene, outputs, loop, restart, t0);
  write_summary(scene, options, loop, failure, since(t0), summary);
  if (!failure.empty()) {
    std::cerr << "error: " << failure << "\n"
              << "The outputs up to the last good state are in " << out << ".\n";
    return 3;
  }
  if (scene.output().plots)
    make_plots(scene, out);
  return 0;
}

} // namespace caisson::app
