#pragma once

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "hybridnav/learning/json.hpp"

namespace hybridnav::cli {

/// \brief A small JSON value for the CLI's `--json` output (objects keep insertion order).
class Json {
 public:
  using Object = std::vector<std::pair<std::string, Json>>;
  using Array = std::vector<Json>;

  Json() : value_(nullptr) {}
  Json(std::nullptr_t) : value_(nullptr) {}
  Json(bool b) : value_(b) {}
  Json(int v) : value_(static_cast<double>(v)) {}
  Json(long v) : value_(static_cast<double>(v)) {}
  Json(unsigned long v) : value_(static_cast<double>(v)) {}
  Json(unsigned long long v) : value_(static_cast<double>(v)) {}
  Json(double v) : value_(v) {}
  Json(const char* s) : value_(std::string(s)) {}
  Json(std::string s) : value_(std::move(s)) {}
  Json(Array a) : value_(std::move(a)) {}
  Json(Object o) : value_(std::move(o)) {}

  static Json object() { return Json(Object{}); }
  static Json array() { return Json(Array{}); }

  /// \brief Appends key: value to an object (keeps order; replaces an existing key).
  Json& set(const std::string& key, Json value) {
    auto& obj = std::get<Object>(value_);
    for (auto& kv : obj)
      if (kv.first == key) {
        kv.second = std::move(value);
        return *this;
      }
    obj.emplace_back(key, std::move(value));
    return *this;
  }
  /// \brief Appends to an array.
  Json& push(Json value) {
    std::get<Array>(value_).push_back(std::move(value));
    return *this;
  }

  std::string dump() const {
    std::string out;
    write(out);
    return out;
  }

 private:
  void write(std::string& out) const {
    if (std::holds_alternative<std::nullptr_t>(value_)) {
      out += "null";
    } else if (const bool* b = std::get_if<bool>(&value_)) {
      out += *b ? "true" : "false";
    } else if (const double* d = std::get_if<double>(&value_)) {
      if (!std::isfinite(*d)) {
        out += "null";
      } else if (*d == std::floor(*d) && std::abs(*d) < 1e15) {
        out += std::to_string(static_cast<long long>(*d));
      } else {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.10g", *d);
        out += buf;
      }
    } else if (const std::string* s = std::get_if<std::string>(&value_)) {
      writeString(out, *s);
    } else if (const Array* a = std::get_if<Array>(&value_)) {
      out += '[';
      for (std::size_t k = 0; k < a->size(); ++k) {
        if (k) out += ',';
        (*a)[k].write(out);
      }
      out += ']';
    } else {
      const Object& o = std::get<Object>(value_);
      out += '{';
      for (std::size_t k = 0; k < o.size(); ++k) {
        if (k) out += ',';
        writeString(out, o[k].first);
        out += ':';
        o[k].second.write(out);
      }
      out += '}';
    }
  }
  static void writeString(std::string& out, const std::string& s) { out += learning::jsonQuote(s); }

  std::variant<std::nullptr_t, bool, double, std::string, Array, Object> value_;
};

}  // namespace hybridnav::cli
