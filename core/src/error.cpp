#include "hybridnav/core/error.hpp"

#include <cstdint>
#include <cstdio>

namespace hybridnav::core {

namespace {

/// Length of the valid UTF-8 sequence that starts text[k] (1-4), or 0 when it is not one
/// (a stray continuation byte, an overlong form, a surrogate, beyond U+10FFFF, or cut short).
std::size_t utf8Length(std::string_view text, std::size_t k) {
  const auto b = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char c = b(k);
  std::size_t n = 0;
  std::uint32_t cp = 0;
  if (c >= 0xc2 && c <= 0xdf) {
    n = 2;
    cp = c & 0x1fu;
  } else if (c >= 0xe0 && c <= 0xef) {
    n = 3;
    cp = c & 0x0fu;
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4;
    cp = c & 0x07u;
  } else {
    return 0;
  }
  if (k + n > text.size()) return 0;
  for (std::size_t i = 1; i < n; ++i) {
    if ((b(k + i) & 0xc0u) != 0x80u) return 0;
    cp = (cp << 6) | (b(k + i) & 0x3fu);
  }
  if ((n == 3 && (cp < 0x800 || (cp >= 0xd800 && cp <= 0xdfff))) || (n == 4 && cp < 0x10000) ||
      cp > 0x10ffff)
    return 0;
  return n;
}

void hexByte(std::string& out, unsigned char u) {
  char buf[5];
  std::snprintf(buf, sizeof buf, "\\x%02x", u);
  out += buf;
}

}  // namespace

std::string escaped(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t k = 0; k < text.size();) {
    const char c = text[k];
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      hexByte(out, u);
    } else if (u >= 0x80) {
      const std::size_t n = utf8Length(text, k);
      if (n == 0) {
        hexByte(out, u);
      } else {
        out.append(text.substr(k, n));
        k += n;
        continue;
      }
    } else {
      out += c;
    }
    ++k;
  }
  return out;
}

std::string quote(std::string_view text) {
  std::string body = escaped(text);
  if (body.size() > kMaxQuotedBytes) {
    std::size_t cut = kMaxQuotedBytes;
    // Never inside a UTF-8 sequence or an escape.
    while (cut > 0 && (static_cast<unsigned char>(body[cut]) & 0xc0u) == 0x80u) --cut;
    const std::size_t slash = body.rfind('\\', cut);
    if (slash != std::string::npos && cut - slash < 4) cut = slash;
    body = body.substr(0, cut) + "...";
  }
  return "'" + body + "'";
}

}  // namespace hybridnav::core
