#include "apps/run_checks.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <system_error>

#include "apps/prm_binding.h"
#include "common/error.h"
#include "common/parameters.h"

namespace caisson::app {

namespace fs = std::filesystem;

namespace {

constexpr const char* kAbsent = "(absent)";

/// The status of `p`, without throwing (a path below a file, or unreadable, is "not found").
fs::file_status status_of(const fs::path& p) {
  std::error_code ec;
  return fs::status(p, ec);
}

/// Whether two values of one entry are the same: equal texts, equal numbers or equal flags.
bool same_value(const std::string& a, const std::string& b) {
  if (trim(a) == trim(b))
    return true;
  try {
    return parse_reals("", a, "-", Range::any(), 0) == parse_reals("", b, "-", Range::any(), 0);
  } catch (const InputError&) {
  }
  try {
    return parse_flag("", a) == parse_flag("", b);
  } catch (const InputError&) {
  }
  return false;
}

std::vector<PrmEntry> entries_of(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  return scan_prm_text(in, name);
}

std::string list_changes(const std::vector<ParameterChange>& changes) {
  std::string s;
  for (const auto& c : changes)
    s += (s.empty() ? "" : ", ") + c.path + " = " + c.before + " -> " + c.after;
  return s;
}

} // namespace

void check_output_dir(const std::string& dir) {
  if (dir.empty())
    throw InputError("The output directory is empty; give --output DIR.");
  const fs::path p(dir);
  const fs::file_status st = status_of(p);
  if (fs::exists(st)) {
    if (!fs::is_directory(st))
      throw InputError("Output directory '" + dir +
                       "' is an existing file, not a directory; give another --output.");
    if (access(dir.c_str(), W_OK | X_OK) != 0)
      throw InputError("Output directory '" + dir + "' is not writable (" + std::strerror(errno) +
                       ").");
    return;
  }
  // the nearest existing ancestor must be a directory we may create folders in
  fs::path ancestor = fs::absolute(p).parent_path();
  while (!fs::exists(status_of(ancestor)) && ancestor.has_parent_path() &&
         ancestor != ancestor.parent_path())
    ancestor = ancestor.parent_path();
  if (!fs::is_directory(status_of(ancestor)))
    throw InputError("Output directory '" + dir + "' cannot be created: '" + ancestor.string() +
                     "' is a file, not a directory.");
  if (access(ancestor.c_str(), W_OK | X_OK) != 0)
    throw InputError("Output directory '" + dir + "' cannot be created in '" + ancestor.string() +
                     "' (" + std::strerror(errno) + ").");
}

void create_output_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(status_of(dir)))
    throw InputError("Output directory '" + dir + "' cannot be created (" +
                     (ec ? ec.message() : std::string("not a directory")) + ").");
}

std::vector<ParameterChange> parameter_changes(const std::string& before,
                                               const std::string& after) {
  const auto a = entries_of(before, "the checkpoint's parameters");
  const auto b = entries_of(after, "the parameters");
  std::map<std::string, std::string> old_values;
  for (const auto& e : a)
    old_values[e.path] = e.value;
  std::vector<ParameterChange> changes;
  std::map<std::string, bool> seen;
  for (const auto& e : b) {
    seen[e.path] = true;
    const auto it = old_values.find(e.path);
    if (it == old_values.end())
      changes.push_back({e.path, kAbsent, e.value});
    else if (!same_value(it->second, e.value))
      changes.push_back({e.path, it->second, e.value});
  }
  for (const auto& e : a)
    if (!seen.count(e.path))
      changes.push_back({e.path, e.value, kAbsent});
  return changes;
}

std::vector<ParameterChange> check_restart_parameters(const std::string& checkpoint,
                                                      const std::string& checkpoint_text,
                                                      const std::string& text,
                                                      const std::vector<std::string>& free_keys) {
  if (checkpoint_text.empty())
    throw InputError("Restart: checkpoint '" + checkpoint +
                     "' does not record the parameters of its run (state text "
                     "'run.parameters'), so a continuation with the same model cannot be "
                     "checked.");
  std::vector<ParameterChange> allowed, refused;
  for (auto& c : parameter_changes(checkpoint_text, text)) {
    const bool free = std::find(free_keys.begin(), free_keys.end(), c.path) != free_keys.end();
    (free ? allowed : refused).push_back(std::move(c));
  }
  if (!refused.empty()) {
    std::string keys;
    for (const auto& k : free_keys)
      keys += (keys.empty() ? "" : ", ") + k;
    throw InputError("Restart: the parameters differ from those of checkpoint '" + checkpoint +
                     "' in " + std::to_string(refused.size()) +
                     (refused.size() == 1 ? " entry" : " entries") +
                     " that change the model (geometry, resolution, materials or numerics): " +
                     list_changes(refused) +
                     ".  A restart continues the same model; only these may change: " + keys +
                     ".  Run the changed model from its start (without --restart).");
  }
  return allowed;
}

std::string run_dir_of_checkpoint(const std::string& checkpoint) {
  const fs::path dir = fs::path(checkpoint).parent_path();
  if (dir.filename() == "checkpoints")
    return dir.parent_path().empty() ? std::string(".") : dir.parent_path().string();
  return dir.empty() ? std::string(".") : dir.string();
}

bool same_dir(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(status_of(a)) && fs::exists(status_of(b)))
    return fs::equivalent(a, b, ec);
  return fs::absolute(a).lexically_normal() == fs::absolute(b).lexically_normal();
}

void check_restart_dirs(const std::string& checkpoint, const std::string& run_dir,
                        const std::string& output_dir) {
  const fs::path series = fs::path(run_dir) / "timeseries.csv";
  if (!fs::is_regular_file(status_of(series)))
    throw InputError("Restart: '" + run_dir + "', the run folder of checkpoint '" + checkpoint +
                     "', has no timeseries.csv to continue (a checkpoint is read from the "
                     "checkpoints/ folder of its run).");
  if (same_dir(run_dir, output_dir))
    return;
  const fs::file_status st = status_of(output_dir);
  if (fs::exists(st) && (!fs::is_directory(st) || !fs::is_empty(output_dir)))
    throw InputError("Restart into another folder: --output '" + output_dir +
                     "' exists and is not empty; give a new or empty folder (the run of '" +
                     run_dir +
                     "' is copied there and continued), or leave --output out to "
                     "continue in '" +
                     run_dir + "'.");
}

void copy_run_for_restart(const std::string& run_dir, const std::string& checkpoint,
                          const std::string& output_dir) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(run_dir)) {
    const std::string name = entry.path().filename().string();
    if (name == "checkpoints")
      continue;
    fs::copy(entry.path(), fs::path(output_dir) / name,
             fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
    if (ec)
      throw InputError("Restart into another folder: cannot copy '" + entry.path().string() +
                       "' to '" + output_dir + "' (" + ec.message() + ").");
  }
  const fs::path dir = fs::path(output_dir) / "checkpoints";
  fs::create_directories(dir, ec);
  if (!ec)
    fs::copy_file(checkpoint, dir / fs::path(checkpoint).filename(),
                  fs::copy_options::overwrite_existing, ec);
  if (ec)
    throw InputError("Restart into another folder: cannot copy checkpoint '" + checkpoint +
                     "' to '" + dir.string() + "' (" + ec.message() + ").");
}

} // namespace caisson::app
