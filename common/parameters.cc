#include "common/parameters.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace caisson {

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b])))
    ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1])))
    --e;
  return s.substr(b, e - b);
}

namespace {

std::string unit_suffix(const std::string& unit) {
  return (unit.empty() || unit == "-") ? std::string() : " [" + unit + "]";
}

std::string bound_to_string(double v) {
  if (std::isinf(v))
    return v > 0 ? "inf" : "-inf";
  return format_real(v);
}

} // namespace

bool Range::contains(double v) const {
  if (std::isnan(v))
    return false;
  const bool lo_ok = lower_open ? v > lower : v >= lower;
  const bool hi_ok = upper_open ? v < upper : v <= upper;
  return lo_ok && hi_ok;
}

std::string Range::to_string() const {
  return std::string(lower_open ? "(" : "[") + bound_to_string(lower) + ", " +
         bound_to_string(upper) + (upper_open ? ")" : "]");
}

std::string format_real(double v) {
  char buf[64];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof(buf), "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v)
      break;
  }
  return buf;
}

std::string format_reals(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i)
    s += (i ? ", " : "") + format_real(v[i]);
  return s;
}

std::string describe(const std::string& doc, const std::string& unit, const Range& range) {
  return doc + unit_suffix(unit) + ", range " + range.to_string();
}

std::string join_path(const std::vector<std::string>& sections, const std::string& key) {
  std::string p;
  for (const auto& s : sections)
    p += s + "/";
  return p + key;
}

std::string with_section(const std::string& section, const std::string& key) {
  return section.empty() ? key : section + "/" + key;
}

void throw_out_of_range(const std::string& path, double value, const Range& range,
                        const std::string& unit, const std::string& why) {
  throw InputError("Parameter '" + path + "' = " + format_real(value) +
                   " is out of the allowed range " + range.to_string() + unit_suffix(unit) +
                   (why.empty() ? "" : " (" + why + ")") + ".");
}

double parse_real(const std::string& path, const std::string& text, const std::string& unit,
                  const Range& range) {
  const std::string t = trim(text);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size())
    throw InputError("Parameter '" + path + "' = '" + t + "' is not a real number; allowed range " +
                     range.to_string() + unit_suffix(unit) + ".");
  if (!range.contains(v))
    throw_out_of_range(path, v, range, unit);
  return v;
}

int parse_integer(const std::string& path, const std::string& text, const Range& range) {
  const std::string t = trim(text);
  long v = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || ptr != t.data() + t.size())
    throw InputError("Parameter '" + path + "' = '" + t + "' is not an integer; allowed range " +
                     range.to_string() + ".");
  if (!range.contains(static_cast<double>(v)))
    throw_out_of_range(path, static_cast<double>(v), range, "-");
  return static_cast<int>(v);
}

bool parse_flag(const std::string& path, const std::string& text) {
  std::string t = trim(text);
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  if (t == "true" || t == "yes" || t == "on" || t == "1")
    return true;
  if (t == "false" || t == "no" || t == "off" || t == "0")
    return false;
  throw InputError("Parameter '" + path + "' = '" + trim(text) + "' is not one of: true, false.");
}

std::string parse_choice(const std::string& path, const std::string& text,
                         const std::vector<std::string>& options) {
  const std::string t = trim(text);
  if (std::find(options.begin(), options.end(), t) != options.end())
    return t;
  std::string list;
  for (std::size_t i = 0; i < options.size(); ++i)
    list += (i ? ", " : "") + options[i];
  throw InputError("Parameter '" + path + "' = '" + t + "' is not one of: " + list + ".");
}

std::vector<double> parse_reals(const std::string& path, const std::string& text,
                                const std::string& unit, const Range& range, int size) {
  std::vector<double> out;
  if (!trim(text).empty()) {                   // an empty text is the empty list
    const std::string list = trim(text) + ","; // getline drops a trailing empty entry
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ',')) {
      if (trim(item).empty())
        throw InputError("Parameter '" + path + "' = '" + trim(text) + "': entry " +
                         std::to_string(out.size() + 1) +
                         " is empty; expected comma-separated values" + unit_suffix(unit) + " in " +
                         range.to_string() + ".");
      out.push_back(parse_real(path, item, unit, range));
    }
  }
  if (size > 0 && static_cast<int>(out.size()) != size)
    throw InputError("Parameter '" + path + "' = '" + trim(text) + "' must be a list of " +
                     std::to_string(size) + " comma-separated values" + unit_suffix(unit) + ".");
  return out;
}

std::string resolve_existing_file(const std::string& path, const std::string& name,
                                  const std::string& base_dir) {
  namespace fs = std::filesystem;
  fs::path p(name);
  if (p.is_relative() && !fs::exists(p))
    p = fs::path(base_dir) / p;
  if (!fs::exists(p) || fs::is_directory(p))
    throw InputError("Parameter '" + path + "' = '" + name + "': file not found (looked in '" +
                     fs::current_path().string() + "' and '" + base_dir + "').");
  return p.string();
}

// ---- MapParameterReader ---------------------------------------------------------------------

MapParameterReader::MapParameterReader(std::map<std::string, std::string> values,
                                       std::string base_dir)
    : values_(std::move(values))
    , base_dir_(std::move(base_dir)) {
  for (const auto& kv : values_)
    used_[kv.first] = false;
}

void MapParameterReader::enter(const std::string& name) {
  path_.push_back(name);
}
void MapParameterReader::leave() {
  path_.pop_back();
}

const std::string* MapParameterReader::find(const std::string& key) {
  const auto it = values_.find(join_path(path_, key));
  if (it == values_.end())
    return nullptr;
  used_[it->first] = true;
  return &it->second;
}

void MapParameterReader::real(const std::string& key, double& value, const std::string& unit,
                              const Range& range, const std::string&) {
  if (const auto* t = find(key))
    value = parse_real(join_path(path_, key), *t, unit, range);
}

void MapParameterReader::integer(const std::string& key, int& value, const Range& range,
                                 const std::string&) {
  if (const auto* t = find(key))
    value = parse_integer(join_path(path_, key), *t, range);
}

void MapParameterReader::flag(const std::string& key, bool& value, const std::string&) {
  if (const auto* t = find(key))
    value = parse_flag(join_path(path_, key), *t);
}

void MapParameterReader::choice(const std::string& key, std::string& value,
                                const std::vector<std::string>& options, const std::string&) {
  if (const auto* t = find(key))
    value = parse_choice(join_path(path_, key), *t, options);
}

void MapParameterReader::text(const std::string& key, std::string& value, const std::string&) {
  if (const auto* t = find(key))
    value = trim(*t);
}

void MapParameterReader::file(const std::string& key, std::string& value, const std::string&) {
  if (const auto* t = find(key))
    value = trim(*t).empty() ? std::string()
                             : resolve_existing_file(join_path(path_, key), trim(*t), base_dir_);
}

void MapParameterReader::reals(const std::string& key, std::vector<double>& value,
                               const std::string& unit, const Range& range, const std::string&,
                               int size) {
  if (const auto* t = find(key))
    value = parse_reals(join_path(path_, key), *t, unit, range, size);
}

std::vector<std::string> MapParameterReader::unused() const {
  std::vector<std::string> out;
  for (const auto& [k, used] : used_)
    if (!used)
      out.push_back(k);
  return out;
}

// ---- RangeChecker ---------------------------------------------------------------------------

RangeChecker::RangeChecker(const std::string& section) {
  if (!section.empty())
    path_.push_back(section);
}

void RangeChecker::enter(const std::string& name) {
  path_.push_back(name);
}
void RangeChecker::leave() {
  path_.pop_back();
}

void RangeChecker::real(const std::string& key, double& value, const std::string& unit,
                        const Range& range, const std::string&) {
  if (!range.contains(value))
    throw_out_of_range(join_path(path_, key), value, range, unit);
}

void RangeChecker::integer(const std::string& key, int& value, const Range& range,
                           const std::string&) {
  if (!range.contains(static_cast<double>(value)))
    throw_out_of_range(join_path(path_, key), static_cast<double>(value), range, "-");
}

void RangeChecker::flag(const std::string&, bool&, const std::string&) {}

void RangeChecker::choice(const std::string& key, std::string& value,
                          const std::vector<std::string>& options, const std::string&) {
  parse_choice(join_path(path_, key), value, options);
}

void RangeChecker::text(const std::string&, std::string&, const std::string&) {}

void RangeChecker::file(const std::string&, std::string&, const std::string&) {}

void RangeChecker::reals(const std::string& key, std::vector<double>& value,
                         const std::string& unit, const Range& range, const std::string&,
                         int size) {
  parse_reals(join_path(path_, key), format_reals(value), unit, range, size);
}

} // namespace caisson
