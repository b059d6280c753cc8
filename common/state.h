#pragma once
/// @file
/// StateArchive: the named values that a scene, a structure or the run loop needs, beyond the
/// particle arrays, to continue a run bit-for-bit from a checkpoint (sph/io/checkpoint.h writes
/// and reads it).  Names are flat, dot-separated ("scene.next_excavation", "structure.u").
/// Doubles are stored exactly; counters are stored as doubles (exact below 2^53).

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"

namespace caisson {

class StateArchive {
public:
  /// Stores an array, a number, a counter or a text under `name` (replacing an earlier one).
  void put(const std::string& name, std::vector<double> values) {
    reals_[name] = std::move(values);
  }
  void put(const std::string& name, double value) { reals_[name] = {value}; }
  void put_count(const std::string& name, long value) {
    reals_[name] = {static_cast<double>(value)};
  }
  void put_text(const std::string& name, const std::string& text) { texts_[name] = text; }
  /// Stores (name, value) pairs under `name` (texts `name`.names, values `name`.values).
  void put_named(const std::string& name,
                 const std::vector<std::pair<std::string, double>>& pairs) {
    std::string names;
    std::vector<double> values;
    for (const auto& [key, value] : pairs) {
      names += key + "\n";
      values.push_back(value);
    }
    put_text(name + ".names", names);
    put(name + ".values", std::move(values));
  }

  /// Whether an entry `name` exists.
  bool has(const std::string& name) const {
    return reals_.count(name) != 0 || texts_.count(name) != 0;
  }
  /// The array stored under `name` (InputError naming the entry if the checkpoint lacks it).
  const std::vector<double>& array(const std::string& name) const {
    const auto it = reals_.find(name);
    if (it == reals_.end())
      throw InputError("Restart: the checkpoint has no entry '" + name +
                       "' (written by another version or another scene type?).");
    return it->second;
  }
  double real(const std::string& name) const {
    const auto& a = array(name);
    if (a.size() != 1)
      throw InputError("Restart: checkpoint entry '" + name + "' has " + std::to_string(a.size()) +
                       " values, expected one.");
    return a[0];
  }
  long count(const std::string& name) const { return std::lround(real(name)); }
  std::size_t size_count(const std::string& name) const {
    return static_cast<std::size_t>(count(name));
  }
  const std::string& text(const std::string& name) const {
    const auto it = texts_.find(name);
    if (it == texts_.end())
      throw InputError("Restart: the checkpoint has no text entry '" + name + "'.");
    return it->second;
  }

  /// The pairs stored by put_named().
  std::vector<std::pair<std::string, double>> named(const std::string& name) const {
    std::istringstream names(text(name + ".names"));
    const auto& values = array(name + ".values");
    std::vector<std::pair<std::string, double>> pairs;
    std::string key;
    for (std::size_t k = 0; std::getline(names, key) && k < values.size(); ++k)
      pairs.emplace_back(key, values[k]);
    return pairs;
  }

  const std::map<std::string, std::vector<double>>& reals() const { return reals_; }
  const std::map<std::string, std::string>& texts() const { return texts_; }

private:
  std::map<std::string, std::vector<double>> reals_;
  std::map<std::string, std::string> texts_;
};

} // namespace caisson
