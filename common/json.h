#pragma once
/// @file
/// A small JSON value for writing `summary.json` (objects keep insertion order).

#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace caisson {

/// A JSON value: null, bool, number, string, array or object (ordered keys).
class Json {
public:
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b)
      : v_(b) {}
  Json(int i)
      : v_(static_cast<double>(i)) {}
  Json(long i)
      : v_(static_cast<double>(i)) {}
  Json(long long i)
      : v_(static_cast<double>(i)) {}
  Json(unsigned long i)
      : v_(static_cast<double>(i)) {}
  Json(unsigned long long i)
      : v_(static_cast<double>(i)) {}
  Json(double d)
      : v_(d) {}
  Json(const char* s)
      : v_(std::string(s)) {}
  Json(std::string s)
      : v_(std::move(s)) {}
  Json(Array a)
      : v_(std::move(a)) {}
  Json(const std::vector<double>& a);

  static Json object() {
    Json j;
    j.v_ = Object{};
    return j;
  }
  static Json array() {
    Json j;
    j.v_ = Array{};
    return j;
  }

  /// Object access: inserts the key (keeping order) if missing; turns null into an object.
  Json& operator[](const std::string& key);
  /// Appends to an array; turns null into an array.
  void push_back(Json value);

  bool is_object() const { return std::holds_alternative<Object>(v_); }
  bool contains(const std::string& key) const;

  /// Writes the value; `indent` < 0 gives one line.
  void write(std::ostream& out, int indent = 2, int level = 0) const;
  std::string dump(int indent = 2) const;

private:
  std::variant<std::nullptr_t, bool, double, std::string, Array, Object> v_ = nullptr;
};

} // namespace caisson
