#pragma once

#include <fmt/printf.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

namespace hybridnav::cli {

/// \brief A plain-text table with aligned columns for the CLI's human output.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  void print(std::ostream& out = std::cout) const {
    std::vector<std::size_t> w(header_.size(), 0);
    auto widen = [&](const std::vector<std::string>& r) {
      for (std::size_t k = 0; k < r.size() && k < w.size(); ++k) w[k] = std::max(w[k], r[k].size());
    };
    widen(header_);
    for (const auto& r : rows_) widen(r);
    auto line = [&](const std::vector<std::string>& r) {
      for (std::size_t k = 0; k < w.size(); ++k) {
        const std::string cell = k < r.size() ? r[k] : "";
        out << (k ? "  " : "") << cell << std::string(w[k] - cell.size(), ' ');
      }
      out << '\n';
    };
    line(header_);
    std::size_t total = 0;
    for (auto x : w) total += x + 2;
    out << std::string(total > 2 ? total - 2 : 0, '-') << '\n';
    for (const auto& r : rows_) line(r);
  }

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

/// \brief printf-style formatting into a std::string of any length (fmt's sprintf: the
/// format is checked against the arguments' types, nothing is truncated).
template <typename... T>
std::string fmt(const char* format, const T&... args) {
  return ::fmt::sprintf(format, args...);
}

}  // namespace hybridnav::cli
