#pragma once
/// @file
/// The run loop shared by every scene: outputs, progress line, summary, plots, benchmark.

#include <string>
#include <vector>

#include "apps/scene.h"

namespace caisson::app {

/// How to run a scene.
struct RunOptions {
  std::string scene_file;      ///< the .prm it came from
  std::string output_dir;      ///< where everything goes
  std::string parameters_text; ///< effective parameters, written to parameters.prm
  bool benchmark = false;      ///< time steps only, no output
  int benchmark_steps = 200;   ///< timed steps of a benchmark (after 10 warm-up steps)
  std::string restart;         ///< checkpoint to continue from (empty: a fresh run)
};

/// The checkpoints (checkpoints/step_N.h5) of a run directory, oldest first; empty if none.
std::vector<std::string> checkpoint_files(const std::string& run_dir);

/// Runs the scene (built already) to its end time, or, with options.restart, continues it from
/// that checkpoint (the rows and particle outputs after the checkpoint's time are dropped). Returns
/// the process exit code: 0 done, 3 stopped as unstable (the message is in summary.json and on
/// stderr).
int run_scene(Scene& scene, const RunOptions& options);

} // namespace caisson::app
