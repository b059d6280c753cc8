#pragma once
/// @file
/// The checks main() makes before a run writes anything: the output folder, and for a restart
/// the checkpoint's parameters against the new ones and the folder it continues into.  Every
/// refusal is an InputError (exit code 2) naming the path or the parameters.

#include <string>
#include <vector>

namespace caisson::app {

/// Checks, without creating anything, that `dir` can be a run's output folder: it is an
/// existing directory, or it does not exist and its nearest existing ancestor is a directory
/// this process may write into.  InputError naming `dir` otherwise ("... is an existing file").
void check_output_dir(const std::string& dir);

/// Creates the output folder `dir` (and its parents); InputError naming it and the system's
/// reason when that fails (e.g. "/proc/x": No such file or directory).
void create_output_dir(const std::string& dir);

/// One entry whose value differs between two parameter texts.
struct ParameterChange {
  std::string path;   ///< "Caisson/dx"
  std::string before; ///< the value in the first text ("(absent)" if it has none)
  std::string after;  ///< the value in the second text ("(absent)" if it has none)
};

/// The entries of two parameter texts (parameters.prm format) whose values differ, in the order
/// of `after`, then those only in `before`.  Values that read as the same numbers ("2.4" and
/// "2.40", lists alike) or the same flag ("true" and "yes") are equal.
std::vector<ParameterChange> parameter_changes(const std::string& before, const std::string& after);

/// Restart: compares the checkpoint's parameters (`checkpoint_text`, the run.parameters it
/// holds) with the new run's (`text`).  A change of any entry not in `free_keys` is refused,
/// naming every such entry with both values; returns the allowed changes (to report them).
std::vector<ParameterChange> check_restart_parameters(const std::string& checkpoint,
                                                      const std::string& checkpoint_text,
                                                      const std::string& text,
                                                      const std::vector<std::string>& free_keys);

/// The run folder a checkpoint belongs to: the folder above its checkpoints/ folder.
std::string run_dir_of_checkpoint(const std::string& checkpoint);

/// Whether two paths name the same folder (an absent one is the same only by its path).
bool same_dir(const std::string& a, const std::string& b);

/// Restart: checks the folder the run continues in.  `run_dir` must hold the run's time series
/// (timeseries.csv), which the continuation extends.  With another `output_dir` (--restart
/// CHECKPOINT --output NEWDIR) that folder must be new or empty: the run is continued there
/// from a copy (copy_run_for_restart()), and the old folder is left as it is.
void check_restart_dirs(const std::string& checkpoint, const std::string& run_dir,
                        const std::string& output_dir);

/// --restart CHECKPOINT --output NEWDIR: copies into `output_dir` (created already) what the
/// continuation needs and extends: every file and folder of `run_dir` but its checkpoints/
/// (time series, particle outputs, result files; the rows and outputs after the checkpoint's
/// time are dropped by the run loop) and the checkpoint itself (into checkpoints/, so that a
/// later --restart NEWDIR finds it).
void copy_run_for_restart(const std::string& run_dir, const std::string& checkpoint,
                          const std::string& output_dir);

} // namespace caisson::app
