// NumPy .npy reader, after the format description in numpy/lib/format.py: magic "\x93NUMPY",
// major and minor version bytes, header length (uint16 LE for 1.0, uint32 LE for 2.0 and
// 3.0), a Python dict literal {'descr': ..., 'fortran_order': ..., 'shape': (...)}, then
// the raw array data.
#include "hybridnav/world/npy.hpp"

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/world/limits.hpp"

namespace hybridnav::world {
namespace {

enum class Kind { Bool, Signed, Unsigned, Float };

struct Dtype {
  std::string_view descr;
  Kind kind;
  std::size_t size;
};

constexpr std::array<Dtype, 11> kDtypes{{
    {"|b1", Kind::Bool, 1},
    {"|i1", Kind::Signed, 1},
    {"|u1", Kind::Unsigned, 1},
    {"<i2", Kind::Signed, 2},
    {"<u2", Kind::Unsigned, 2},
    {"<i4", Kind::Signed, 4},
    {"<u4", Kind::Unsigned, 4},
    {"<i8", Kind::Signed, 8},
    {"<u8", Kind::Unsigned, 8},
    {"<f4", Kind::Float, 4},
    {"<f8", Kind::Float, 8},
}};

constexpr std::int64_t kMaxExactInteger = std::int64_t{1} << 53;

std::string supportedDtypes() {
  std::string s;
  for (const Dtype& d : kDtypes) s += (s.empty() ? "" : ", ") + std::string(d.descr);
  return s;
}

/// Parser of the header's Python dict literal; every error names the source.
class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& source) : s_(text), source_(source) {}

  struct Header {
    std::string descr;
    bool fortran_order = false;
    std::vector<std::size_t> shape;
  };

  Header parse() {
    Header h;
    bool has_descr = false, has_order = false, has_shape = false;
    expect('{');
    while (true) {
      skipSpace();
      if (consume('}')) break;
      const std::string key = parseString("key");
      expect(':');
      if (key == "descr") {
        skipSpace();
        if (peek() == '[')
          fail("field 'descr': structured dtypes are not supported (supported: " +
               supportedDtypes() + ")");
        h.descr = parseString("descr");
        has_descr = true;
      } else if (key == "fortran_order") {
        h.fortran_order = parseBool();
        has_order = true;
      } else if (key == "shape") {
        h.shape = parseShape();
        has_shape = true;
      } else {
        fail("unexpected header key " + core::quote(key));
      }
      skipSpace();
      if (consume(',')) continue;
      expect('}');
      break;
    }
    if (!has_descr) fail("header lacks field 'descr'");
    if (!has_order) fail("header lacks field 'fortran_order'");
    if (!has_shape) fail("header lacks field 'shape'");
    return h;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw core::InputError(source_ + ": npy header: " + what);
  }
  char peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
  void skipSpace() {
    while (pos_ < s_.size() &&
           (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r'))
      ++pos_;
  }
  bool consume(char c) {
    skipSpace();
    if (peek() != c) return false;
    ++pos_;
    return true;
  }
  void expect(char c) {
    if (!consume(c))
      fail(std::string("expected '") + c + "' at offset " + std::to_string(pos_) + " of " +
           core::quote(s_));
  }
  std::string parseString(const char* what) {
    skipSpace();
    const char delim = peek();
    if (delim != '\'' && delim != '"') fail(std::string("expected a quoted ") + what);
    const std::size_t end = s_.find(delim, pos_ + 1);
    if (end == std::string_view::npos) fail(std::string("unterminated string for ") + what);
    std::string out(s_.substr(pos_ + 1, end - pos_ - 1));
    pos_ = end + 1;
    return out;
  }
  bool parseBool() {
    skipSpace();
    if (s_.substr(pos_, 4) == "True") {
      pos_ += 4;
      return true;
    }
    if (s_.substr(pos_, 5) == "False") {
      pos_ += 5;
      return false;
    }
    fail("field 'fortran_order' must be True or False");
  }
  std::vector<std::size_t> parseShape() {
    std::vector<std::size_t> shape;
    expect('(');
    while (true) {
      skipSpace();
      if (consume(')')) break;
      std::size_t value = 0;
      const std::size_t start = pos_;
      while (pos_ < s_.size() && s_[pos_] >= '0' && s_[pos_] <= '9') {
        const std::size_t digit = static_cast<std::size_t>(s_[pos_] - '0');
        if (value > (std::numeric_limits<std::size_t>::max() - digit) / 10)
          fail("field 'shape': dimension too large");
        value = value * 10 + digit;
        ++pos_;
      }
      if (pos_ == start) fail("field 'shape' must be a tuple of non-negative integers");
      // A Python 2 writer may append 'L' to long integers.
      if (peek() == 'L') ++pos_;
      shape.push_back(value);
      if (consume(',')) continue;
      expect(')');
      break;
    }
    return shape;
  }

  std::string_view s_;
  const std::string& source_;
  std::size_t pos_ = 0;
};

std::uint64_t readLittleEndian(const unsigned char* p, std::size_t size) {
  std::uint64_t v = 0;
  for (std::size_t k = 0; k < size; ++k) v |= static_cast<std::uint64_t>(p[k]) << (8 * k);
  return v;
}

double decode(const unsigned char* p, const Dtype& dt) {
  const std::uint64_t raw = readLittleEndian(p, dt.size);
  switch (dt.kind) {
    case Kind::Bool:
      return raw != 0 ? 1.0 : 0.0;
    case Kind::Unsigned:
      return static_cast<double>(raw);
    case Kind::Signed: {
      const unsigned shift = static_cast<unsigned>(64 - 8 * dt.size);
      return static_cast<double>(static_cast<std::int64_t>(raw << shift) >> shift);
    }
    case Kind::Float:
      if (dt.size == 4)
        return static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(raw)));
      return std::bit_cast<double>(raw);
  }
  return 0.0;
}

}  // namespace

NpyArray parseNpy(std::string_view bytes, const std::string& source) {
  static constexpr std::string_view kMagic("\x93NUMPY", 6);
  if (bytes.size() < 10 || bytes.substr(0, 6) != kMagic)
    throw core::InputError(source + ": not a .npy file (missing magic \\x93NUMPY)");
  const auto* u = reinterpret_cast<const unsigned char*>(bytes.data());
  const int major = u[6], minor = u[7];
  std::size_t header_len = 0, header_start = 0;
  if (major == 1 && minor == 0) {
    header_len = static_cast<std::size_t>(readLittleEndian(u + 8, 2));
    header_start = 10;
  } else if ((major == 2 || major == 3) && minor == 0) {
    if (bytes.size() < 12) throw core::InputError(source + ": truncated .npy header");
    header_len = static_cast<std::size_t>(readLittleEndian(u + 8, 4));
    header_start = 12;
  } else {
    throw core::InputError(source + ": unsupported .npy format version " + std::to_string(major) +
                           "." + std::to_string(minor) + " (supported: 1.0, 2.0, 3.0)");
  }
  if (header_len > bytes.size() - header_start)
    throw core::InputError(source + ": truncated .npy header (declares " +
                           std::to_string(header_len) + " bytes, file has " +
                           std::to_string(bytes.size() - header_start) + ")");

  const auto header = HeaderParser(bytes.substr(header_start, header_len), source).parse();
  const Dtype* dtype = nullptr;
  for (const Dtype& d : kDtypes)
    if (d.descr == header.descr) dtype = &d;
  if (!dtype)
    throw core::InputError(source + ": unsupported dtype " + core::quote(header.descr) +
                           " (supported: " + supportedDtypes() + ")");
  if (header.fortran_order)
    throw core::InputError(source + ": fortran_order True is not supported (C order only)");

  std::size_t count = 1;
  for (std::size_t d : header.shape) {
    if (d != 0 && count > std::numeric_limits<std::size_t>::max() / d / dtype->size)
      throw core::InputError(source + ": shape is too large");
    count *= d;
  }
  if (count > kMaxNpyElements)
    throw core::InputError(source + ": shape has " + std::to_string(count) +
                           " elements, more than the limit of " + std::to_string(kMaxNpyElements));
  const std::size_t data_start = header_start + header_len;
  const std::size_t available = bytes.size() - data_start;
  const std::size_t needed = count * dtype->size;
  if (available < needed)
    throw core::InputError(source + ": truncated data: shape and dtype " +
                           core::quote(header.descr) + " need " + std::to_string(needed) +
                           " bytes, file has " + std::to_string(available));
  if (available > needed)
    throw core::InputError(source + ": " + std::to_string(available - needed) +
                           " unexpected bytes after the array data");

  NpyArray out;
  out.shape = header.shape;
  out.dtype = header.descr;
  out.data.resize(count);
  const unsigned char* p = u + data_start;
  const bool is_64bit_integer =
      dtype->size == 8 && (dtype->kind == Kind::Signed || dtype->kind == Kind::Unsigned);
  for (std::size_t k = 0; k < count; ++k, p += dtype->size) {
    if (is_64bit_integer) {
      const std::uint64_t raw = readLittleEndian(p, 8);
      const auto v = static_cast<std::int64_t>(raw);
      const bool exact = dtype->kind == Kind::Unsigned
                             ? raw <= static_cast<std::uint64_t>(kMaxExactInteger)
                             : v >= -kMaxExactInteger && v <= kMaxExactInteger;
      if (!exact)
        throw core::InputError(source + ": element " + std::to_string(k) + " of dtype '" +
                               header.descr +
                               "' exceeds 2^53 in magnitude and is not exact as double");
    }
    out.data[k] = decode(p, *dtype);
  }
  return out;
}

NpyArray readNpy(const std::filesystem::path& path) {
  return parseNpy(core::readFile(path), path.string());
}

}  // namespace hybridnav::world
