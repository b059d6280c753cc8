#pragma once
/// @file
/// Binds the module parameter structs (common/parameters.h) to deal.II's ParameterHandler.
/// This is the only place where the scene file is parsed: PrmDeclarer declares the entries,
/// the ParameterHandler parses the file, parsed_values() hands its texts to the struct reader
/// (MapParameterReader); the simulation itself only sees the plain structs, and the
/// ParameterHandler is gone before the first step.

#include <istream>
#include <map>
#include <string>
#include <vector>

#include "common/parameters.h"

namespace dealii {
class ParameterHandler;
}

namespace caisson::app {

/// Declares every visited entry in a ParameterHandler, with the struct's current value as
/// default and "doc [unit], range R" as documentation.  Records every full path.
class PrmDeclarer : public ParameterVisitor {
public:
  explicit PrmDeclarer(dealii::ParameterHandler& prm)
      : prm_(prm) {}
  void enter(const std::string& name) override;
  void leave() override;
  void real(const std::string& key, double& value, const std::string& unit, const Range& range,
            const std::string& doc) override;
  void integer(const std::string& key, int& value, const Range& range,
               const std::string& doc) override;
  void flag(const std::string& key, bool& value, const std::string& doc) override;
  void choice(const std::string& key, std::string& value, const std::vector<std::string>& options,
              const std::string& doc) override;
  void text(const std::string& key, std::string& value, const std::string& doc) override;
  void file(const std::string& key, std::string& value, const std::string& doc) override;
  void reals(const std::string& key, std::vector<double>& value, const std::string& unit,
             const Range& range, const std::string& doc, int size = 0) override;
  using ParameterVisitor::choice;

  /// Full paths "A/B/key" of every declared entry.
  const std::vector<std::string>& paths() const { return paths_; }
  /// Full paths of every declared subsection.
  const std::vector<std::string>& sections() const { return sections_; }

private:
  void declare(const std::string& key, const std::string& value, const std::string& doc);
  dealii::ParameterHandler& prm_;
  std::vector<std::string> path_;
  std::vector<std::string> paths_;
  std::vector<std::string> sections_;
};

/// "A/B/key" -> {"A", "B", "key"}.
std::vector<std::string> split_path(const std::string& path);

/// The parsed values of the entries `paths` ("A/B/key") of `prm`, for the one reader of the
/// parameter structs (MapParameterReader, which does the typed parse and the range checks, so
/// the messages name the parameter and its allowed range).
std::map<std::string, std::string> parsed_values(dealii::ParameterHandler& prm,
                                                 const std::vector<std::string>& paths);

/// One `set key = value` line of a .prm file, with its full path and line number.
struct PrmEntry {
  std::string path;
  std::string value;
  int line = 0;
};

/// Scans a .prm file (subsection / end / set lines, # comments, \ continuations) into its
/// entries; throws InputError for a directory, a malformed line, an unbalanced subsection or a
/// key set twice ("Parameter 'Caisson/dx' is set twice in caisson.prm (lines 17 and 30)").
std::vector<PrmEntry> scan_prm_file(const std::string& filename);

/// The same for a text read from `in` (a parameters.prm, a checkpoint's parameters); `name`
/// names it in the messages.
std::vector<PrmEntry> scan_prm_text(std::istream& in, const std::string& name);

/// Checks that every entry of `entries` is declared; throws InputError naming the first unknown
/// key with its line:  "Unknown parameter 'Water/densty' (line 12 of dam_break.prm) ...".
void check_known_entries(const std::vector<PrmEntry>& entries,
                         const std::vector<std::string>& declared, const std::string& filename,
                         const std::string& scene_type);

} // namespace caisson::app
