#include "apps/prm_binding.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace caisson::app {

namespace {
std::string format_integer(int v) {
  return std::to_string(v);
}
} // namespace

// ---- PrmDeclarer ---------------------------------------------------------------------------

void PrmDeclarer::enter(const std::string& name) {
  prm_.enter_subsection(name);
  path_.push_back(name);
  std::string p;
  for (std::size_t i = 0; i < path_.size(); ++i)
    p += (i ? "/" : "") + path_[i];
  sections_.push_back(p);
}

void PrmDeclarer::leave() {
  prm_.leave_subsection();
  path_.pop_back();
}

void PrmDeclarer::declare(const std::string& key, const std::string& value,
                          const std::string& doc) {
  const std::string path = join_path(path_, key);
  if (std::find(paths_.begin(), paths_.end(), path) != paths_.end())
    throw std::logic_error("Parameter '" + path + "' is declared twice");
  prm_.declare_entry(key, value, dealii::Patterns::Anything(), doc);
  paths_.push_back(path);
}

void PrmDeclarer::real(const std::string& key, double& value, const std::string& unit,
                       const Range& range, const std::string& doc) {
  declare(key, format_real(value), describe(doc, unit, range));
}

void PrmDeclarer::integer(const std::string& key, int& value, const Range& range,
                          const std::string& doc) {
  declare(key, format_integer(value), describe(doc, "-", range));
}

void PrmDeclarer::flag(const std::string& key, bool& value, const std::string& doc) {
  declare(key, value ? "true" : "false", doc + ", true or false");
}

void PrmDeclarer::choice(const std::string& key, std::string& value,
                         const std::vector<std::string>& options, const std::string& doc) {
  std::string list;
  for (std::size_t i = 0; i < options.size(); ++i)
    list += (i ? "|" : "") + options[i];
  declare(key, value, doc + ", one of " + list);
}

void PrmDeclarer::text(const std::string& key, std::string& value, const std::string& doc) {
  declare(key, value, doc);
}

void PrmDeclarer::file(const std::string& key, std::string& value, const std::string& doc) {
  declare(key, value, doc + " (file name; relative to the scene file)");
}

void PrmDeclarer::reals(const std::string& key, std::vector<double>& value, const std::string& unit,
                        const Range& range, const std::string& doc, int size) {
  declare(key, format_reals(value),
          describe(doc + (size > 0 ? " (" + std::to_string(size) + " comma-separated values)"
                                   : " (comma-separated list)"),
                   unit, range));
}

// ---- the parsed values ---------------------------------------------------------------------

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  std::string p;
  while (std::getline(ss, p, '/'))
    parts.push_back(p);
  return parts;
}

std::map<std::string, std::string> parsed_values(dealii::ParameterHandler& prm,
                                                 const std::vector<std::string>& paths) {
  std::map<std::string, std::string> values;
  for (const std::string& path : paths) {
    const auto parts = split_path(path);
    for (std::size_t i = 0; i + 1 < parts.size(); ++i)
      prm.enter_subsection(parts[i]);
    values[path] = prm.get(parts.back());
    for (std::size_t i = 0; i + 1 < parts.size(); ++i)
      prm.leave_subsection();
  }
  return values;
}

// ---- .prm scanning -------------------------------------------------------------------------

std::vector<PrmEntry> scan_prm_file(const std::string& filename) {
  namespace fs = std::filesystem;
  if (fs::is_directory(filename))
    throw InputError("Scene file '" + filename + "' is a directory; give a .prm file (e.g. " +
                     (fs::path(filename) / "caisson.prm").string() + ").");
  std::ifstream in(filename);
  if (!in)
    throw InputError("Scene file '" + filename + "' not found or not readable.");
  return scan_prm_text(in, fs::path(filename).filename().string());
}

std::vector<PrmEntry> scan_prm_text(std::istream& in, const std::string& base) {
  std::vector<PrmEntry> entries;
  std::map<std::string, int> first_line; // path -> line of its first `set`
  std::vector<std::string> sections;
  std::string raw, line;
  int line_no = 0, start_line = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    if (line.empty())
      start_line = line_no;
    // strip comments (deal.II: '#' starts a comment unless escaped as '\#')
    std::string stripped;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] == '#' && (i == 0 || raw[i - 1] != '\\'))
        break;
      stripped += raw[i];
    }
    std::string t = trim(stripped);
    if (!t.empty() && t.back() == '\\') {
      line += t.substr(0, t.size() - 1) + " ";
      continue;
    }
    line += t;
    t = trim(line);
    line.clear();
    if (t.empty())
      continue;
    const auto word_end = t.find_first_of(" \t");
    const std::string word = t.substr(0, word_end);
    const std::string rest = word_end == std::string::npos ? "" : trim(t.substr(word_end));
    if (word == "subsection") {
      sections.push_back(rest);
    } else if (word == "end") {
      if (sections.empty())
        throw InputError("Scene file '" + base + "', line " + std::to_string(start_line) +
                         ": 'end' without a matching 'subsection'.");
      sections.pop_back();
    } else if (word == "set") {
      const auto eq = rest.find('=');
      if (eq == std::string::npos)
        throw InputError("Scene file '" + base + "', line " + std::to_string(start_line) +
                         ": expected 'set key = value'.");
      const std::string path = join_path(sections, trim(rest.substr(0, eq)));
      const auto [it, fresh] = first_line.emplace(path, start_line);
      if (!fresh)
        throw InputError("Parameter '" + path + "' is set twice in " + base + " (lines " +
                         std::to_string(it->second) + " and " + std::to_string(start_line) +
                         "); keep one of them.");
      entries.push_back({path, trim(rest.substr(eq + 1)), start_line});
    } else if (word == "include") {
      throw InputError("Scene file '" + base + "', line " + std::to_string(start_line) +
                       ": 'include' is not supported; use one file per scene.");
    } else {
      throw InputError("Scene file '" + base + "', line " + std::to_string(start_line) +
                       ": cannot parse '" + t + "' (expected subsection, set or end).");
    }
  }
  if (!sections.empty())
    throw InputError("Scene file '" + base + "': subsection '" + sections.back() +
                     "' is not closed by 'end'.");
  return entries;
}

void check_known_entries(const std::vector<PrmEntry>& entries,
                         const std::vector<std::string>& declared, const std::string& filename,
                         const std::string& scene_type) {
  const std::string base = std::filesystem::path(filename).filename().string();
  for (const auto& e : entries)
    if (std::find(declared.begin(), declared.end(), e.path) == declared.end())
      throw InputError("Unknown parameter '" + e.path + "' (line " + std::to_string(e.line) +
                       " of " + base + ") for scene type '" + scene_type +
                       "'; run with --print-parameters to list this scene's parameters.");
}

} // namespace caisson::app
