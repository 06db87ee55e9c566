// safetensors files: serialisation, strict validation on load.
#include "hybridnav/nn/safetensors.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/nn/json.hpp"

namespace hybridnav::nn {

using core::InputError;

namespace {

constexpr std::uint64_t kMaxHeaderBytes = 100'000'000;  // the reference reader's limit
constexpr const char* kMetadataKey = "__metadata__";

template <class T>
constexpr Dtype dtypeOf();
template <>
constexpr Dtype dtypeOf<float>() {
  return Dtype::F32;
}
template <>
constexpr Dtype dtypeOf<double>() {
  return Dtype::F64;
}
template <>
constexpr Dtype dtypeOf<std::int64_t>() {
  return Dtype::I64;
}
template <>
constexpr Dtype dtypeOf<std::uint64_t>() {
  return Dtype::U64;
}
template <>
constexpr Dtype dtypeOf<std::uint8_t>() {
  return Dtype::U8;
}

std::optional<Dtype> parseDtype(const std::string& name) {
  for (Dtype d : {Dtype::F64, Dtype::F32, Dtype::I64, Dtype::U64, Dtype::U8})
    if (name == dtypeName(d)) return d;
  return std::nullopt;
}

/// Copies n elements of `size` bytes, swapping byte order on a big-endian host.
void copyLittleEndian(char* dst, const char* src, std::size_t n, std::size_t size) {
  if (n == 0) return;  // an empty tensor's buffers may be null, which memcpy does not allow
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(dst, src, n * size);
  } else {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t b = 0; b < size; ++b) dst[i * size + b] = src[i * size + size - 1 - b];
  }
}

/// Element count of a shape, std::nullopt on overflow past 2^62.
std::optional<std::uint64_t> elementCount(const std::vector<std::int64_t>& shape) {
  std::uint64_t n = 1;
  for (std::int64_t d : shape) {
    if (d < 0) return std::nullopt;
    if (d != 0 && n > (std::uint64_t(1) << 62) / static_cast<std::uint64_t>(d)) return std::nullopt;
    n *= static_cast<std::uint64_t>(d);
  }
  return n;
}

std::string headerJson(const std::vector<const TensorData*>& order,
                       const std::map<std::string, std::string>& metadata) {
  std::string h = "{";
  bool first = true;
  if (!metadata.empty()) {
    h += jsonQuote(kMetadataKey) + ":{";
    bool first_key = true;
    for (const auto& [k, v] : metadata) {
      if (!first_key) h += ',';
      first_key = false;
      h += jsonQuote(k) + ":" + jsonQuote(v);
    }
    h += '}';
    first = false;
  }
  std::uint64_t offset = 0;
  for (const TensorData* t : order) {
    if (!first) h += ',';
    first = false;
    h += jsonQuote(t->name) + ":{\"dtype\":\"" + dtypeName(t->dtype) + "\",\"shape\":[";
    for (std::size_t i = 0; i < t->shape.size(); ++i) {
      if (i) h += ',';
      h += std::to_string(t->shape[i]);
    }
    const std::uint64_t end = offset + t->bytes.size();
    h += "],\"data_offsets\":[" + std::to_string(offset) + "," + std::to_string(end) + "]}";
    offset = end;
  }
  h += '}';
  return h;
}

[[noreturn]] void failIn(const std::string& where, const std::string& what) {
  throw InputError(where + ": " + what);
}

std::uint64_t nonNegativeInteger(const JsonValue& v, const std::string& where,
                                 const std::string& what) {
  const auto i = v.isNumber() ? v.integer() : std::nullopt;
  if (!i || *i < 0)
    throw InputError(where + ": " + what + " must be a non-negative integer, got " + v.dump());
  return static_cast<std::uint64_t>(*i);
}

}  // namespace

const char* dtypeName(Dtype dtype) {
  switch (dtype) {
    case Dtype::F64:
      return "F64";
    case Dtype::F32:
      return "F32";
    case Dtype::I64:
      return "I64";
    case Dtype::U64:
      return "U64";
    case Dtype::U8:
      return "U8";
  }
  return "?";
}

std::size_t dtypeSize(Dtype dtype) {
  switch (dtype) {
    case Dtype::F64:
    case Dtype::I64:
    case Dtype::U64:
      return 8;
    case Dtype::F32:
      return 4;
    case Dtype::U8:
      return 1;
  }
  return 1;
}

std::int64_t TensorData::numel() const {
  std::int64_t n = 1;
  for (std::int64_t d : shape) n *= d;
  return n;
}

std::string shapeText(const std::vector<std::int64_t>& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(shape[i]);
  }
  return s + "]";
}

template <class T>
void SafeTensors::add(std::string name, std::vector<std::int64_t> shape,
                      std::span<const T> values) {
  if (name.empty() || name == kMetadataKey)
    throw InputError(where() + ": invalid tensor name '" + name + "'");
  if (find(name)) throw InputError(where() + ": duplicate tensor '" + name + "'");
  const auto n = elementCount(shape);
  if (!n || *n != values.size())
    throw InputError(where() + ": tensor '" + name + "' of shape " + shapeText(shape) + " given " +
                     std::to_string(values.size()) + " values");
  TensorData t{std::move(name), dtypeOf<T>(), std::move(shape), {}};
  t.bytes.resize(values.size() * sizeof(T));
  copyLittleEndian(t.bytes.data(), reinterpret_cast<const char*>(values.data()), values.size(),
                   sizeof(T));
  tensors_.push_back(std::move(t));
}

std::optional<std::string> SafeTensors::metadataValue(const std::string& key) const {
  const auto it = metadata_.find(key);
  if (it == metadata_.end()) return std::nullopt;
  return it->second;
}

const std::string& SafeTensors::requireMetadata(const std::string& key) const {
  const auto it = metadata_.find(key);
  if (it == metadata_.end()) throw InputError(where() + ": metadata has no '" + key + "' entry");
  return it->second;
}

const TensorData* SafeTensors::find(std::string_view name) const {
  for (const TensorData& t : tensors_)
    if (t.name == name) return &t;
  return nullptr;
}

const TensorData& SafeTensors::require(std::string_view name) const {
  const TensorData* t = find(name);
  if (!t) throw InputError(where() + ": missing tensor '" + std::string(name) + "'");
  return *t;
}

template <class T>
std::vector<T> SafeTensors::readAny(std::string_view name) const {
  const TensorData& t = require(name);
  if (t.dtype != dtypeOf<T>())
    throw InputError(where() + ": tensor '" + t.name + "' has dtype " + dtypeName(t.dtype) +
                     ", expected " + dtypeName(dtypeOf<T>()));
  std::vector<T> out(static_cast<std::size_t>(t.numel()));
  copyLittleEndian(reinterpret_cast<char*>(out.data()), t.bytes.data(), out.size(), sizeof(T));
  return out;
}

template <class T>
std::vector<T> SafeTensors::read(std::string_view name,
                                 const std::vector<std::int64_t>& shape) const {
  const TensorData& t = require(name);
  if (t.shape != shape)
    throw InputError(where() + ": tensor '" + t.name + "' has shape " + shapeText(t.shape) +
                     ", expected " + shapeText(shape));
  return readAny<T>(name);
}

std::string SafeTensors::serialize() const {
  std::vector<const TensorData*> order;
  for (const TensorData& t : tensors_) order.push_back(&t);
  std::stable_sort(order.begin(), order.end(), [](const TensorData* a, const TensorData* b) {
    return dtypeSize(a->dtype) > dtypeSize(b->dtype);
  });
  std::string header = headerJson(order, metadata_);
  header.resize((header.size() + 7) / 8 * 8, ' ');
  std::uint64_t data_bytes = 0;
  for (const TensorData* t : order) data_bytes += t->bytes.size();

  std::string out;
  out.reserve(8 + header.size() + data_bytes);
  const std::uint64_t n = header.size();
  for (int b = 0; b < 8; ++b) out += static_cast<char>((n >> (8 * b)) & 0xFF);
  out += header;
  for (const TensorData* t : order) out += t->bytes;
  return out;
}

SafeTensors SafeTensors::deserialize(std::string_view bytes, const std::string& source) {
  const std::string where = source.empty() ? std::string("safetensors") : source;
  const auto fail = [&where](const std::string& what) { failIn(where, what); };
  if (bytes.size() < 8)
    fail("not a safetensors file: " + std::to_string(bytes.size()) +
         " bytes, shorter than the 8-byte header length");
  std::uint64_t n = 0;
  for (int b = 0; b < 8; ++b) n |= std::uint64_t(static_cast<unsigned char>(bytes[b])) << (8 * b);
  if (n > kMaxHeaderBytes || n > bytes.size() - 8)
    fail("header length " + std::to_string(n) + " exceeds the file size " +
         std::to_string(bytes.size()) + " (or the 100 MB limit)");
  const std::string_view header = bytes.substr(8, n);
  if (header.empty() || header.front() != '{')
    fail("not a safetensors file: the header does not start with '{'");
  const JsonValue root = JsonValue::parse(header, where + ": header JSON");
  if (!root.isObject()) fail("header JSON is not an object");

  SafeTensors st;
  st.source_ = source;
  struct Range {
    std::uint64_t begin, end;
    std::size_t index;
  };
  std::vector<Range> ranges;
  const std::string_view data = bytes.substr(8 + n);
  for (const auto& [name, v] : root.asObject()) {
    if (name == kMetadataKey) {
      if (!v.isObject()) fail("__metadata__ must be an object of strings");
      for (const auto& [k, mv] : v.asObject()) {
        if (!mv.isString())
          fail("__metadata__ entry '" + k + "' must be a string, got " + mv.dump());
        st.metadata_[k] = mv.asString();
      }
      continue;
    }
    const std::string what = "tensor '" + name + "'";
    if (name.empty()) fail("a tensor has an empty name");
    if (!v.isObject()) fail(what + " must be an object with dtype, shape and data_offsets");
    for (const auto& member : v.asObject())
      if (member.first != "dtype" && member.first != "shape" && member.first != "data_offsets")
        fail(what + " has unknown field '" + member.first + "'");
    const JsonValue* dtype = v.find("dtype");
    const JsonValue* shape = v.find("shape");
    const JsonValue* offsets = v.find("data_offsets");
    if (!dtype || !shape || !offsets) fail(what + " needs dtype, shape and data_offsets");
    if (!dtype->isString()) fail(what + ": dtype must be a string, got " + dtype->dump());
    const auto dt = parseDtype(dtype->asString());
    if (!dt)
      fail(what + ": unsupported dtype '" + dtype->asString() + "' (supported: F64, F32, I64, " +
           "U64, U8)");
    if (!shape->isArray()) fail(what + ": shape must be an array, got " + shape->dump());
    TensorData t{name, *dt, {}, {}};
    for (const JsonValue& d : shape->asArray()) {
      const std::uint64_t dim = nonNegativeInteger(d, where, what + " shape entry");
      if (dim > std::uint64_t(std::numeric_limits<std::int64_t>::max()))
        fail(what + ": dimension too large");
      t.shape.push_back(static_cast<std::int64_t>(dim));
    }
    if (!offsets->isArray() || offsets->asArray().size() != 2)
      fail(what + ": data_offsets must be [begin, end], got " + offsets->dump());
    const std::uint64_t begin = nonNegativeInteger(offsets->asArray()[0], where, what + " begin");
    const std::uint64_t end = nonNegativeInteger(offsets->asArray()[1], where, what + " end");
    if (begin > end || end > data.size())
      fail(what + ": data_offsets [" + std::to_string(begin) + ", " + std::to_string(end) +
           "] outside the " + std::to_string(data.size()) + " data bytes");
    const auto count = elementCount(t.shape);
    if (!count || *count > (end - begin) || *count * dtypeSize(*dt) != end - begin)
      fail(what + ": shape " + shapeText(t.shape) + " of " + dtype->asString() + " needs " +
           (count ? std::to_string(*count * dtypeSize(*dt)) : std::string("too many")) +
           " bytes, data_offsets give " + std::to_string(end - begin));
    t.bytes.assign(data.substr(begin, end - begin));
    ranges.push_back({begin, end, st.tensors_.size()});
    st.tensors_.push_back(std::move(t));
  }
  std::sort(ranges.begin(), ranges.end(), [](const Range& a, const Range& b) {
    return a.begin != b.begin ? a.begin < b.begin : a.end < b.end;
  });
  std::uint64_t expected = 0;
  for (const Range& r : ranges) {
    if (r.begin != expected)
      fail("tensor '" + st.tensors_[r.index].name + "' starts at data byte " +
           std::to_string(r.begin) + ", expected " + std::to_string(expected) +
           " (tensors must cover the data contiguously)");
    expected = r.end;
  }
  if (expected != data.size())
    fail("the tensors cover " + std::to_string(expected) + " of " + std::to_string(data.size()) +
         " data bytes (truncated or trailing data)");
  return st;
}

void SafeTensors::save(const std::filesystem::path& path) const {
  core::writeFileAtomic(path, serialize());
}

SafeTensors SafeTensors::load(const std::filesystem::path& path) {
  return deserialize(core::readFile(path, kMaxFileBytes), path.string());
}

#define HYBRIDNAV_SAFETENSORS_TYPE(T)                                                              \
  template void SafeTensors::add<T>(std::string, std::vector<std::int64_t>, std::span<const T>);   \
  template std::vector<T> SafeTensors::read<T>(std::string_view, const std::vector<std::int64_t>&) \
      const;                                                                                       \
  template std::vector<T> SafeTensors::readAny<T>(std::string_view) const;
HYBRIDNAV_SAFETENSORS_TYPE(float)
HYBRIDNAV_SAFETENSORS_TYPE(double)
HYBRIDNAV_SAFETENSORS_TYPE(std::int64_t)
HYBRIDNAV_SAFETENSORS_TYPE(std::uint64_t)
HYBRIDNAV_SAFETENSORS_TYPE(std::uint8_t)
#undef HYBRIDNAV_SAFETENSORS_TYPE

}  // namespace hybridnav::nn
