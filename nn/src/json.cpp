// Strict JSON reader (nlohmann-json underneath) and compact writer.
#include "hybridnav/nn/json.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <vector>

#include "hybridnav/core/error.hpp"

namespace hybridnav::nn {
namespace {

constexpr int kMaxDepth = 64;

/// Builds a JsonValue from nlohmann-json's SAX events, which arrive from a strict RFC 8259
/// parser that does not recurse. Adds what nlohmann leaves to the caller: duplicate keys are
/// an error, nesting is bounded, and numbers keep their text (integers in their exact form).
class Builder {
 public:
  bool null() { return put(JsonValue()); }
  bool boolean(bool b) { return put(JsonValue::boolean(b)); }
  bool number_integer(std::int64_t v) { return put(JsonValue::number(std::to_string(v))); }
  bool number_unsigned(std::uint64_t v) { return put(JsonValue::number(std::to_string(v))); }
  bool number_float(double, const std::string& text) { return put(JsonValue::number(text)); }
  bool string(std::string& v) { return put(JsonValue::string(std::move(v))); }
  bool binary(nlohmann::json::binary_t&) { return fail("binary values are not JSON"); }
  bool start_object(std::size_t) { return open(true); }
  bool start_array(std::size_t) { return open(false); }
  bool key(std::string& k) {
    Frame& f = stack_.back();
    if (!f.keys.insert(k).second) return fail("duplicate key " + jsonQuote(k));
    f.key = std::move(k);
    return true;
  }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::json::exception& e) {
    // nlohmann counts the bytes read, the offending one included.
    std::string what = e.what();  // "[json.exception...] parse error at line 1, column 9: ..."
    if (const auto col = what.find("column "); col != std::string::npos)
      if (const auto colon = what.find(": ", col); colon != std::string::npos)
        what = what.substr(colon + 2);
    return fail(what + " at byte " + std::to_string(position > 0 ? position - 1 : 0));
  }

  const std::string& error() const { return error_; }
  JsonValue take() { return std::move(root_); }

 private:
  struct Frame {
    bool object = false;
    JsonValue::Array items;
    JsonValue::Object members;
    std::string key;
    std::set<std::string> keys;
  };

  bool fail(std::string what) {
    if (error_.empty()) error_ = std::move(what);
    return false;
  }
  bool put(JsonValue v) {
    if (stack_.empty()) {
      root_ = std::move(v);
    } else if (stack_.back().object) {
      stack_.back().members.emplace_back(std::move(stack_.back().key), std::move(v));
    } else {
      stack_.back().items.push_back(std::move(v));
    }
    return true;
  }
  bool open(bool object) {
    if (stack_.size() >= kMaxDepth)
      return fail("nesting deeper than " + std::to_string(kMaxDepth) + " levels");
    stack_.push_back({});
    stack_.back().object = object;
    return true;
  }
  bool close() {
    Frame f = std::move(stack_.back());
    stack_.pop_back();
    return put(f.object ? JsonValue::object(std::move(f.members))
                        : JsonValue::array(std::move(f.items)));
  }

  std::vector<Frame> stack_;
  JsonValue root_;
  std::string error_;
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
  Builder builder;
  const bool ok = nlohmann::json::sax_parse(text.begin(), text.end(), &builder,
                                            nlohmann::json::input_format_t::json, true);
  if (!ok) {
    const std::string& e = builder.error();
    throw core::InputError(context + ": " + (e.empty() ? std::string("malformed JSON") : e));
  }
  return builder.take();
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

}  // namespace hybridnav::nn
