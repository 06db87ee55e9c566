#include "hybridnav/world/numbers.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace hybridnav::world {
namespace {

bool digit(char c) {
  return c >= '0' && c <= '9';
}

/// True when text follows the grammar (checked by hand: from_chars alone takes inf, nan and,
/// with other formats, hexadecimal).
bool wellFormed(std::string_view s) {
  std::size_t k = 0;
  if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
  std::size_t digits = 0;
  while (k < s.size() && digit(s[k])) ++k, ++digits;
  if (k < s.size() && s[k] == '.') {
    ++k;
    while (k < s.size() && digit(s[k])) ++k, ++digits;
  }
  if (digits == 0) return false;
  if (k < s.size() && (s[k] == 'e' || s[k] == 'E')) {
    ++k;
    if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
    std::size_t exponent = 0;
    while (k < s.size() && digit(s[k])) ++k, ++exponent;
    if (exponent == 0) return false;
  }
  return k == s.size();
}

}  // namespace

std::optional<double> parseDecimal(std::string_view text) {
  if (!wellFormed(text)) return std::nullopt;
  const std::string_view s = text.front() == '+' ? text.substr(1) : text;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace hybridnav::world
