// Strict JSON reader and compact writer.
#include "hybridnav/learning/json.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "hybridnav/world/error.hpp"

namespace hybridnav::learning {
namespace {

constexpr int kMaxDepth = 64;

class Parser {
 public:
  Parser(std::string_view text, const std::string& context) : s_(text), context_(context) {}

  JsonValue document() {
    skipSpace();
    JsonValue v = value(0);
    skipSpace();
    if (pos_ != s_.size()) fail("unexpected text after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw world::InputError(context_ + ": " + what + " at byte " + std::to_string(pos_));
  }

  void skipSpace() {
    while (pos_ < s_.size() &&
           (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r'))
      ++pos_;
  }

  bool consume(char c) {
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  void expectWord(std::string_view word) {
    if (s_.substr(pos_, word.size()) != word) fail("invalid literal");
    pos_ += word.size();
  }

  JsonValue value(int depth) {
    if (depth > kMaxDepth) fail("nesting deeper than " + std::to_string(kMaxDepth) + " levels");
    if (pos_ >= s_.size()) fail("unexpected end of JSON");
    const char c = s_[pos_];
    switch (c) {
      case '{':
        return object(depth);
      case '[':
        return array(depth);
      case '"':
        return JsonValue::string(string());
      case 't':
        expectWord("true");
        return JsonValue::boolean(true);
      case 'f':
        expectWord("false");
        return JsonValue::boolean(false);
      case 'n':
        expectWord("null");
        return JsonValue();
      default:
        if (c == '-' || (c >= '0' && c <= '9')) return number();
        fail("unexpected character " + world::quote(std::string(1, c)));
    }
  }

  JsonValue object(int depth) {
    ++pos_;  // '{'
    JsonValue::Object members;
    skipSpace();
    if (consume('}')) return JsonValue::object(std::move(members));
    for (;;) {
      skipSpace();
      if (pos_ >= s_.size() || s_[pos_] != '"') fail("expected a string key");
      const std::size_t key_pos = pos_;
      std::string key = string();
      for (const auto& m : members)
        if (m.first == key) {
          pos_ = key_pos;
          fail("duplicate key \"" + key + "\"");
        }
      skipSpace();
      if (!consume(':')) fail("expected ':' after a key");
      skipSpace();
      JsonValue v = value(depth + 1);
      members.emplace_back(std::move(key), std::move(v));
      skipSpace();
      if (consume('}')) return JsonValue::object(std::move(members));
      if (!consume(',')) fail("expected ',' or '}' in an object");
    }
  }

  JsonValue array(int depth) {
    ++pos_;  // '['
    JsonValue::Array items;
    skipSpace();
    if (consume(']')) return JsonValue::array(std::move(items));
    for (;;) {
      skipSpace();
      items.push_back(value(depth + 1));
      skipSpace();
      if (consume(']')) return JsonValue::array(std::move(items));
      if (!consume(',')) fail("expected ',' or ']' in an array");
    }
  }

  unsigned hex4() {
    if (pos_ + 4 > s_.size()) fail("truncated \\u escape");
    unsigned v = 0;
    for (int k = 0; k < 4; ++k) {
      const char h = s_[pos_++];
      v <<= 4;
      if (h >= '0' && h <= '9') {
        v |= unsigned(h - '0');
      } else if (h >= 'a' && h <= 'f') {
        v |= unsigned(h - 'a' + 10);
      } else if (h >= 'A' && h <= 'F') {
        v |= unsigned(h - 'A' + 10);
      } else {
        --pos_;
        fail("invalid hex digit in a \\u escape");
      }
    }
    return v;
  }

  static void appendUtf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  std::string string() {
    ++pos_;  // opening quote
    std::string out;
    for (;;) {
      if (pos_ >= s_.size()) fail("unterminated string");
      const char c = s_[pos_];
      if (c == '"') {
        ++pos_;
        return out;
      }
      if (static_cast<unsigned char>(c) < 0x20) fail("control character inside a string");
      if (c != '\\') {
        out += c;
        ++pos_;
        continue;
      }
      ++pos_;
      if (pos_ >= s_.size()) fail("unterminated escape");
      const char e = s_[pos_++];
      switch (e) {
        case '"':
        case '\\':
        case '/':
          out += e;
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          unsigned cp = hex4();
          if (cp >= 0xDC00 && cp <= 0xDFFF) fail("unpaired low surrogate in a \\u escape");
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            if (s_.substr(pos_, 2) != "\\u") fail("unpaired high surrogate in a \\u escape");
            pos_ += 2;
            const unsigned low = hex4();
            if (low < 0xDC00 || low > 0xDFFF) fail("invalid low surrogate in a \\u escape");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          appendUtf8(out, cp);
          break;
        }
        default:
          --pos_;
          fail(std::string("invalid escape '\\") + e + "'");
      }
    }
  }

  bool digitAt(std::size_t i) const { return i < s_.size() && s_[i] >= '0' && s_[i] <= '9'; }

  JsonValue number() {
    const std::size_t start = pos_;
    consume('-');
    if (!digitAt(pos_)) fail("expected a digit");
    if (s_[pos_] == '0') {
      ++pos_;
      if (digitAt(pos_)) fail("leading zero in a number");
    } else {
      while (digitAt(pos_)) ++pos_;
    }
    if (consume('.')) {
      if (!digitAt(pos_)) fail("expected a digit after '.'");
      while (digitAt(pos_)) ++pos_;
    }
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      ++pos_;
      if (!consume('+')) consume('-');
      if (!digitAt(pos_)) fail("expected a digit in the exponent");
      while (digitAt(pos_)) ++pos_;
    }
    return JsonValue::number(std::string(s_.substr(start, pos_ - start)));
  }

  std::string_view s_;
  const std::string& context_;
  std::size_t pos_ = 0;
};

[[noreturn]] void wrongType(const char* wanted) {
  throw std::logic_error(std::string("JSON value is not ") + wanted);
}

bool sameNumber(const JsonValue& a, const JsonValue& b) {
  const auto ia = a.integer(), ib = b.integer();
  if (ia && ib) return *ia == *ib;
  return a.asDouble() == b.asDouble();
}

void difference(const JsonValue& a, const JsonValue& b, const std::string& path,
                std::optional<JsonDifference>& out) {
  const auto differ = [&](const std::string& where) {
    out = JsonDifference{where, a.dump(), b.dump()};
  };
  if (a.type() != b.type()) return differ(path);
  switch (a.type()) {
    case JsonValue::Type::Null:
      return;
    case JsonValue::Type::Bool:
      if (a.asBool() != b.asBool()) differ(path);
      return;
    case JsonValue::Type::Number:
      if (!sameNumber(a, b)) differ(path);
      return;
    case JsonValue::Type::String:
      if (a.asString() != b.asString()) differ(path);
      return;
    case JsonValue::Type::Array: {
      const auto& x = a.asArray();
      const auto& y = b.asArray();
      for (std::size_t i = 0; i < x.size() && i < y.size() && !out; ++i)
        difference(x[i], y[i], path + "[" + std::to_string(i) + "]", out);
      if (!out && x.size() != y.size()) differ(path);
      return;
    }
    case JsonValue::Type::Object: {
      const auto child = [&](const std::string& key) {
        return path.empty() ? key : path + "." + key;
      };
      for (const auto& [key, v] : a.asObject()) {
        const JsonValue* w = b.find(key);
        if (!w) {
          out = JsonDifference{child(key), v.dump(), "(missing)"};
          return;
        }
        difference(v, *w, child(key), out);
        if (out) return;
      }
      for (const auto& [key, w] : b.asObject())
        if (!a.find(key)) {
          out = JsonDifference{child(key), "(missing)", w.dump()};
          return;
        }
      return;
    }
  }
}

}  // namespace

JsonValue JsonValue::boolean(bool b) {
  JsonValue v;
  v.type_ = Type::Bool;
  v.bool_ = b;
  return v;
}

JsonValue JsonValue::number(std::string text) {
  JsonValue v;
  v.type_ = Type::Number;
  v.text_ = std::move(text);
  return v;
}

JsonValue JsonValue::string(std::string s) {
  JsonValue v;
  v.type_ = Type::String;
  v.text_ = std::move(s);
  return v;
}

JsonValue JsonValue::array(Array items) {
  JsonValue v;
  v.type_ = Type::Array;
  v.array_ = std::move(items);
  return v;
}

JsonValue JsonValue::object(Object members) {
  JsonValue v;
  v.type_ = Type::Object;
  v.object_ = std::move(members);
  return v;
}

JsonValue JsonValue::parse(std::string_view text, const std::string& context) {
  return Parser(text, context).document();
}

bool JsonValue::asBool() const {
  if (type_ != Type::Bool) wrongType("a boolean");
  return bool_;
}

const std::string& JsonValue::asString() const {
  if (type_ != Type::String) wrongType("a string");
  return text_;
}

const std::string& JsonValue::numberText() const {
  if (type_ != Type::Number) wrongType("a number");
  return text_;
}

double JsonValue::asDouble() const {
  return std::strtod(numberText().c_str(), nullptr);
}

std::optional<std::int64_t> JsonValue::integer() const {
  const std::string& t = numberText();
  if (t.find_first_of(".eE") != std::string::npos) return std::nullopt;
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size()) return std::nullopt;
  return v;
}

const JsonValue::Array& JsonValue::asArray() const {
  if (type_ != Type::Array) wrongType("an array");
  return array_;
}

const JsonValue::Object& JsonValue::asObject() const {
  if (type_ != Type::Object) wrongType("an object");
  return object_;
}

const JsonValue* JsonValue::find(std::string_view key) const {
  if (type_ != Type::Object) return nullptr;
  for (const auto& m : object_)
    if (m.first == key) return &m.second;
  return nullptr;
}

std::string JsonValue::dump() const {
  switch (type_) {
    case Type::Null:
      return "null";
    case Type::Bool:
      return bool_ ? "true" : "false";
    case Type::Number:
      return text_;
    case Type::String:
      return jsonQuote(text_);
    case Type::Array: {
      std::string out = "[";
      for (std::size_t i = 0; i < array_.size(); ++i) {
        if (i) out += ',';
        out += array_[i].dump();
      }
      return out + "]";
    }
    case Type::Object: {
      std::string out = "{";
      for (std::size_t i = 0; i < object_.size(); ++i) {
        if (i) out += ',';
        out += jsonQuote(object_[i].first);
        out += ':';
        out += object_[i].second.dump();
      }
      return out + "}";
    }
  }
  return "null";
}

namespace {

/// Length of the well-formed UTF-8 sequence at s[i] (Unicode table 3-7: no overlong forms, no
/// surrogates, nothing beyond U+10FFFF), or 0 when the bytes there are not one.
std::size_t utf8Length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b0 = byte(i);
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xbf;  // range of the second byte
  if (b0 >= 0xc2 && b0 <= 0xdf) {
    n = 2;
  } else if (b0 >= 0xe0 && b0 <= 0xef) {
    n = 3;
    if (b0 == 0xe0) lo = 0xa0;
    if (b0 == 0xed) hi = 0x9f;
  } else if (b0 >= 0xf0 && b0 <= 0xf4) {
    n = 4;
    if (b0 == 0xf0) lo = 0x90;
    if (b0 == 0xf4) hi = 0x8f;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xbf) return 0;
  return n;
}

}  // namespace

std::string jsonQuote(std::string_view s) {
  std::string out = "\"";
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (static_cast<unsigned char>(c) >= 0x80) {
      const std::size_t n = utf8Length(s, i);
      if (n == 0) {
        out += "\xef\xbf\xbd";  // U+FFFD REPLACEMENT CHARACTER for each ill-formed byte
      } else {
        out.append(s, i, n);
        i += n - 1;
      }
      continue;
    }
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

namespace {

template <class T>
std::string shortestNumber(T v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("null");
}

}  // namespace

std::string jsonNumber(double v) {
  return shortestNumber(v);
}

std::string jsonNumber(float v) {
  return shortestNumber(v);
}

std::optional<JsonDifference> firstDifference(const JsonValue& here, const JsonValue& there) {
  std::optional<JsonDifference> out;
  difference(here, there, "", out);
  return out;
}

}  // namespace hybridnav::learning
