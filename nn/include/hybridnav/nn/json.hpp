#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hybridnav::nn {

/// \brief A JSON value (RFC 8259) read by a small strict parser: the safetensors header, the
/// observation/action spec and the training config stored in policy files.
///
/// Strict: one value per document (whitespace around it allowed), no trailing commas, no
/// comments, no leading zeros, no control characters inside strings, valid escapes only
/// (\uXXXX with surrogate pairs becomes UTF-8), no duplicate keys, at most 64 levels of nesting.
/// Numbers keep their text; integer() gives the exact value of integer-form numbers.
class JsonValue {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };
  using Array = std::vector<JsonValue>;
  using Object = std::vector<std::pair<std::string, JsonValue>>;  ///< document order

  JsonValue() = default;
  static JsonValue boolean(bool b);
  /// \brief A number from its JSON text (not validated here: parse() does that).
  static JsonValue number(std::string text);
  static JsonValue string(std::string s);
  static JsonValue array(Array items);
  static JsonValue object(Object members);

  /// \brief Parses `text`; throws InputError "<context>: <what> at byte <n>" when malformed.
  static JsonValue parse(std::string_view text, const std::string& context);

  Type type() const { return type_; }
  bool isObject() const { return type_ == Type::Object; }
  bool isArray() const { return type_ == Type::Array; }
  bool isString() const { return type_ == Type::String; }
  bool isNumber() const { return type_ == Type::Number; }

  // Accessors; each throws std::logic_error when the type differs (check type() first).
  bool asBool() const;
  const std::string& asString() const;
  const std::string& numberText() const;
  double asDouble() const;
  /// \brief The value of an integer-form number (no fraction, no exponent) that fits in int64.
  std::optional<std::int64_t> integer() const;
  const Array& asArray() const;
  const Object& asObject() const;
  /// \brief Member `key` of an object, nullptr when absent (or when this is not an object).
  const JsonValue* find(std::string_view key) const;

  /// \brief Compact JSON text (no whitespace), members in document order.
  std::string dump() const;

 private:
  Type type_ = Type::Null;
  bool bool_ = false;
  std::string text_;  // string value or number text
  Array array_;
  Object object_;
};

/// \brief `s` as a JSON string literal with the required escapes; every byte that is not part
/// of a well-formed UTF-8 sequence becomes U+FFFD, so the result is always valid JSON.
std::string jsonQuote(std::string_view s);
/// \brief The shortest text that reads back as exactly `v` ("0.98" for 0.98f); "null" when
/// not finite.
std::string jsonNumber(double v);
std::string jsonNumber(float v);

/// \brief The first place where two JSON values differ.
struct JsonDifference {
  std::string path;   ///< e.g. "lidar.bins" or "layers[2].type"; empty for the whole value
  std::string here;   ///< compact JSON of the first value there, "(missing)" when absent
  std::string there;  ///< the same for the second value
};

/// \brief The first difference between two JSON values, std::nullopt when equal. Objects
/// compare member by member in the first value's order, then members only the second has;
/// arrays element by element; numbers by value (1, 1.0 and 1e0 are equal).
std::optional<JsonDifference> firstDifference(const JsonValue& here, const JsonValue& there);

}  // namespace hybridnav::nn
