#pragma once
/// @file
/// The parameter contract of every module.
///
/// Each module keeps its parameters in a plain struct with defaults and a member
/// `void declare(ParameterVisitor& v)` that lists every entry once, with its unit, its allowed
/// range and a one-line documentation string.  The same function serves two purposes: a
/// declaring visitor reads the current values as defaults, a reading visitor writes parsed values
/// into the struct.  The application binds this to deal.II's ParameterHandler (`apps/`), the
/// tests bind it to a plain map (`MapParameterReader`), so `sph/` never sees deal.II.
///
/// Every value goes through the same parse and range check, so a bad value gets the same message
/// wherever it comes from:
///   Parameter 'Water/reference_density' = -1000 is out of the allowed range (0, inf) [kg/m^3].

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"

namespace caisson {

/// An interval of allowed real values; open or closed at either end.  Printed as "(0, 1)",
/// "[0, inf)".
struct Range {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = true;
  bool upper_open = true;

  static Range any() { return {}; }
  static Range positive() { return {0.0, inf(), true, true}; }
  static Range non_negative() { return {0.0, inf(), false, true}; }
  /// [a, b]
  static Range closed(double a, double b) { return {a, b, false, false}; }
  /// (a, b)
  static Range open(double a, double b) { return {a, b, true, true}; }
  /// [a, b)
  static Range closed_open(double a, double b) { return {a, b, false, true}; }
  /// (a, b]
  static Range open_closed(double a, double b) { return {a, b, true, false}; }
  /// [a, inf)
  static Range at_least(double a) { return {a, inf(), false, true}; }

  bool contains(double v) const;
  std::string to_string() const;

  static double inf() { return std::numeric_limits<double>::infinity(); }
};

/// Visits the entries of a parameter struct.  See the file comment.
class ParameterVisitor {
public:
  virtual ~ParameterVisitor() = default;

  /// Enters the subsection `name` (nested sections give paths "A/B/key").
  virtual void enter(const std::string& name) = 0;
  /// Leaves the current subsection.
  virtual void leave() = 0;

  /// A real number with a unit ("-" for dimensionless) and an allowed range.
  virtual void real(const std::string& key, double& value, const std::string& unit,
                    const Range& range, const std::string& doc) = 0;
  /// An integer with an allowed range.
  virtual void integer(const std::string& key, int& value, const Range& range,
                       const std::string& doc) = 0;
  /// true / false.
  virtual void flag(const std::string& key, bool& value, const std::string& doc) = 0;
  /// One of a fixed list of words.
  virtual void choice(const std::string& key, std::string& value,
                      const std::vector<std::string>& options, const std::string& doc) = 0;
  /// Free text (a name, a label).
  virtual void text(const std::string& key, std::string& value, const std::string& doc) = 0;
  /// A file that must exist when the value is not empty (relative paths are taken from the
  /// directory of the scene file).
  virtual void file(const std::string& key, std::string& value, const std::string& doc) = 0;
  /// A comma-separated list of reals, each in `range`; `size` > 0 fixes the list length.
  virtual void reals(const std::string& key, std::vector<double>& value, const std::string& unit,
                     const Range& range, const std::string& doc, int size = 0) = 0;

  /// An enumeration chosen by name.
  template <class Enum>
  void choice(const std::string& key, Enum& value,
              const std::vector<std::pair<std::string, Enum>>& options, const std::string& doc);
};

/// The parameter-file name of an enumeration value: its name in `options`, the list its
/// ParameterVisitor::choice() declares (empty if it is not in the list).
template <class Enum>
std::string choice_name(const std::vector<std::pair<std::string, Enum>>& options, Enum value) {
  for (const auto& [name, e] : options)
    if (e == value)
      return name;
  return {};
}

/// RAII helper: `Section s(v, "Water");` enters a subsection and leaves it at scope end.
class Section {
public:
  Section(ParameterVisitor& v, const std::string& name)
      : v_(v) {
    v_.enter(name);
  }
  ~Section() { v_.leave(); }
  Section(const Section&) = delete;
  Section& operator=(const Section&) = delete;

private:
  ParameterVisitor& v_;
};

// ---- The shared parse and check functions (one message format everywhere) ------------------

/// Parses `text` as a real in `range`; throws InputError naming `path`, the range and the unit.
double parse_real(const std::string& path, const std::string& text, const std::string& unit,
                  const Range& range);
/// Parses an integer in `range`.
int parse_integer(const std::string& path, const std::string& text, const Range& range);
/// Parses true/false (also yes/no, on/off, 1/0).
bool parse_flag(const std::string& path, const std::string& text);
/// Checks that `text` is one of `options`.
std::string parse_choice(const std::string& path, const std::string& text,
                         const std::vector<std::string>& options);
/// Parses a comma-separated list of reals (an empty text is the empty list; an empty entry, as
/// in "7,,27" or "7,27,", is refused by its position).
std::vector<double> parse_reals(const std::string& path, const std::string& text,
                                const std::string& unit, const Range& range, int size);
/// Throws the standard out-of-range message for a value that fails a check which depends on
/// other parameters (e.g. "must be below Domain/width").
[[noreturn]] void throw_out_of_range(const std::string& path, double value, const Range& range,
                                     const std::string& unit, const std::string& why = "");

/// Formats a real the way the parameter files print it (shortest round-trip form).
std::string format_real(double v);
/// Formats a list of reals as "a, b, c".
std::string format_reals(const std::vector<double>& v);
/// The documentation string the declaring visitors show: "<doc> [unit], range <range>".
std::string describe(const std::string& doc, const std::string& unit, const Range& range);

/// Joins a section path and a key: ("Water/Viscosity", "alpha") -> "Water/Viscosity/alpha".
std::string join_path(const std::vector<std::string>& sections, const std::string& key);
/// Joins one section and a key: ("Structure/Motion", "mode") -> "Structure/Motion/mode"; an
/// empty section gives the key alone.
std::string with_section(const std::string& section, const std::string& key);
/// `s` without its leading and trailing white space.
std::string trim(const std::string& s);

/// The one reader of parameter values: a map "Section/Sub/key" -> text, filled by the
/// application from the parsed scene file (apps/prm_binding.h) or by a test.  Every value goes
/// through the shared parse and range check; texts and file names are trimmed.  Entries that
/// are not in the map keep their current value.  `unused()` lists keys never visited.
class MapParameterReader : public ParameterVisitor {
public:
  explicit MapParameterReader(std::map<std::string, std::string> values,
                              std::string base_dir = ".");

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

  /// Keys of the map that no visited entry matched.
  std::vector<std::string> unused() const;

private:
  const std::string* find(const std::string& key);

  std::map<std::string, std::string> values_;
  std::map<std::string, bool> used_;
  std::vector<std::string> path_;
  std::string base_dir_;
};

/// Checks the current value of every entry against its declared range, with the message a
/// reader gives: running a struct's declare() with it re-checks a struct filled in code against
/// exactly the ranges the readers enforce (see check_ranges()).  Choices must be one of their
/// options; flags, texts and files are not checked.
class RangeChecker : public ParameterVisitor {
public:
  /// `section`: the path of the struct's entries in a scene file ("Soil"); empty for none.
  explicit RangeChecker(const std::string& section = "");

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

private:
  std::vector<std::string> path_;
};

/// Checks every entry of a parameter struct (anything with `declare(ParameterVisitor&)`)
/// against its declared range; InputError naming `section`/key and the range.
template <class Parameters>
void check_ranges(const Parameters& parameters, const std::string& section) {
  Parameters copy = parameters; // declare() takes its entries by reference
  RangeChecker checker(section);
  copy.declare(checker);
}

/// Resolves `name` against `base_dir` unless it is absolute; throws InputError naming `path` if
/// the file does not exist.
std::string resolve_existing_file(const std::string& path, const std::string& name,
                                  const std::string& base_dir);

// ---- template implementation ---------------------------------------------------------------

template <class Enum>
void ParameterVisitor::choice(const std::string& key, Enum& value,
                              const std::vector<std::pair<std::string, Enum>>& options,
                              const std::string& doc) {
  std::vector<std::string> names;
  std::string current;
  for (const auto& [name, e] : options) {
    names.push_back(name);
    if (e == value)
      current = name;
  }
  if (current.empty())
    current = names.front();
  choice(key, current, names, doc);
  for (const auto& [name, e] : options)
    if (name == current)
      value = e;
}

} // namespace caisson
