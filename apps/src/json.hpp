#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "hybridnav/cli/version.hpp"

namespace hybridnav::cli {

/// \brief The CLI's `--json` output: a thin builder over nlohmann::ordered_json (objects keep
/// insertion order). Integral numbers print as integers, others with ten significant digits,
/// non-finite ones as null, and strings that are not valid UTF-8 have the bad bytes replaced by
/// U+FFFD.
class Json {
 public:
  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : value_(b) {}
  Json(int v) : value_(v) {}
  Json(long v) : value_(v) {}
  Json(unsigned long v) : value_(v) {}
  Json(unsigned long long v) : value_(v) {}
  Json(double v) {
    if (!std::isfinite(v)) return;  // null
    v = tenDigits(v);
    if (v == std::floor(v) && std::abs(v) < 1e15)
      value_ = static_cast<std::int64_t>(v);
    else
      value_ = v;
  }
  Json(const char* s) : value_(std::string(s)) {}
  Json(std::string s) : value_(std::move(s)) {}

  static Json object() {
    Json j;
    j.value_ = nlohmann::ordered_json::object();
    return j;
  }
  static Json array() {
    Json j;
    j.value_ = nlohmann::ordered_json::array();
    return j;
  }

  /// \brief Sets key: value in an object (keeps order; replaces an existing key).
  Json& set(const std::string& key, Json value) {
    value_[key] = std::move(value.value_);
    return *this;
  }
  /// \brief Appends to an array.
  Json& push(Json value) {
    value_.push_back(std::move(value.value_));
    return *this;
  }

  /// \brief A command's whole `--json` output: dump() of the object with
  /// "hybridnav": {"version", "revision"} added last (the revision "" when unknown).
  std::string report() const {
    Json out = *this;
    if (out.value_.is_object())
      out.set("hybridnav", Json::object().set("version", version()).set("revision", gitRevision()));
    return out.dump();
  }

  /// \brief report() for an nlohmann::json object a command built directly.
  static std::string report(const nlohmann::json& j) {
    Json out;
    out.value_ = j;
    return out.report();
  }

  std::string dump() const {
    return value_.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  }

 private:
  /// Ten significant digits, as the output has always printed (nlohmann then prints the
  /// shortest form that reads back as this value).
  static double tenDigits(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return std::strtod(buf, nullptr);
  }

  nlohmann::ordered_json value_;
};

}  // namespace hybridnav::cli
