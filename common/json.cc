#include "common/json.h"

#include <cmath>
#include <sstream>

#include "common/parameters.h"

namespace caisson {

Json::Json(const std::vector<double>& a) {
  Array arr;
  for (double d : a)
    arr.emplace_back(d);
  v_ = std::move(arr);
}

Json& Json::operator[](const std::string& key) {
  if (std::holds_alternative<std::nullptr_t>(v_))
    v_ = Object{};
  auto& obj = std::get<Object>(v_);
  for (auto& kv : obj)
    if (kv.first == key)
      return kv.second;
  obj.emplace_back(key, Json());
  return obj.back().second;
}

void Json::push_back(Json value) {
  if (std::holds_alternative<std::nullptr_t>(v_))
    v_ = Array{};
  std::get<Array>(v_).push_back(std::move(value));
}

bool Json::contains(const std::string& key) const {
  if (!is_object())
    return false;
  for (const auto& kv : std::get<Object>(v_))
    if (kv.first == key)
      return true;
  return false;
}

namespace {
void write_string(std::ostream& out, const std::string& s) {
  out << '"';
  for (char c : s) {
    switch (c) {
    case '"':
      out << "\\\"";
      break;
    case '\\':
      out << "\\\\";
      break;
    case '\n':
      out << "\\n";
      break;
    case '\t':
      out << "\\t";
      break;
    case '\r':
      out << "\\r";
      break;
    default:
      if (static_cast<unsigned char>(c) < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof(buf), "\\u%04x", c);
        out << buf;
      } else
        out << c;
    }
  }
  out << '"';
}
} // namespace

void Json::write(std::ostream& out, int indent, int level) const {
  const auto newline = [&](int l) {
    if (indent >= 0)
      out << '\n' << std::string(static_cast<std::size_t>(indent * l), ' ');
  };
  if (std::holds_alternative<std::nullptr_t>(v_))
    out << "null";
  else if (const bool* b = std::get_if<bool>(&v_))
    out << (*b ? "true" : "false");
  else if (const double* d = std::get_if<double>(&v_)) {
    if (std::isfinite(*d))
      out << format_real(*d);
    else
      out << "null"; // JSON has no inf/nan
  } else if (const std::string* s = std::get_if<std::string>(&v_))
    write_string(out, *s);
  else if (const Array* a = std::get_if<Array>(&v_)) {
    out << '[';
    for (std::size_t i = 0; i < a->size(); ++i) {
      out << (i ? ", " : "");
      (*a)[i].write(out, -1, 0);
    }
    out << ']';
  } else {
    const auto& obj = std::get<Object>(v_);
    out << '{';
    for (std::size_t i = 0; i < obj.size(); ++i) {
      out << (i ? "," : "");
      newline(level + 1);
      write_string(out, obj[i].first);
      out << ": ";
      obj[i].second.write(out, indent, level + 1);
    }
    if (!obj.empty())
      newline(level);
    out << '}';
  }
}

std::string Json::dump(int indent) const {
  std::ostringstream ss;
  write(ss, indent);
  return ss.str();
}

} // namespace caisson
