#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::nn {

/// \brief Element types of the tensors hybridnav stores (safetensors dtype names).
enum class Dtype { F64, F32, I64, U64, U8 };

/// \brief "F32", "I64", ...
const char* dtypeName(Dtype dtype);
/// \brief Bytes per element.
std::size_t dtypeSize(Dtype dtype);

/// \brief One tensor: name, dtype, row-major shape and its raw little-endian bytes.
struct TensorData {
  std::string name;
  Dtype dtype = Dtype::F32;
  std::vector<std::int64_t> shape;  ///< empty: a 0-rank scalar
  std::string bytes;                ///< numel() * dtypeSize(dtype) bytes, little-endian

  std::int64_t numel() const;
};

/// \brief A set of named tensors plus string metadata in the safetensors format
/// (https://github.com/huggingface/safetensors, README "Format"), readable from Python with
/// `safetensors.safe_open` or a few lines of `struct` and `json`.
///
/// Layout: 8 bytes little-endian u64 N, then an N-byte JSON header
/// {"__metadata__": {string: string}, name: {"dtype", "shape", "data_offsets": [begin, end]}},
/// padded with spaces so that the data starts at a multiple of 8, then the tensors' bytes,
/// contiguous, offsets relative to the end of the header. The header is written compactly in
/// the reference writer's field order; tensors are laid out by decreasing element size (then
/// insertion order) so that every tensor is aligned to its element size.
///
/// Reading validates everything and throws InputError naming the file: the length prefix, the
/// header JSON, known dtypes, non-negative shapes whose element count matches the byte range,
/// offsets inside the data and covering it contiguously without gaps or overlaps, string-only
/// metadata. Tensor values are not checked (NaN and infinities are allowed).
class SafeTensors {
 public:
  SafeTensors() = default;

  /// \brief Appends a tensor; throws InputError on a duplicate or empty name, the reserved name
  /// "__metadata__", a negative dimension, or a value count that does not match the shape.
  template <class T>
  void add(std::string name, std::vector<std::int64_t> shape, std::span<const T> values);
  template <class T>
  void add(std::string name, std::vector<std::int64_t> shape, const std::vector<T>& values) {
    add<T>(std::move(name), std::move(shape), std::span<const T>(values));
  }

  void setMetadata(const std::string& key, std::string value) { metadata_[key] = std::move(value); }
  const std::map<std::string, std::string>& metadata() const { return metadata_; }
  /// \brief Metadata value, std::nullopt when absent.
  std::optional<std::string> metadataValue(const std::string& key) const;
  /// \brief Metadata value; InputError naming the file and key when absent.
  const std::string& requireMetadata(const std::string& key) const;

  /// \brief Tensors in insertion (or file header) order.
  const std::vector<TensorData>& tensors() const { return tensors_; }
  const TensorData* find(std::string_view name) const;
  /// \brief The tensor `name`; InputError naming the file and tensor when absent.
  const TensorData& require(std::string_view name) const;
  /// \brief The values of tensor `name`, which must have T's dtype and the given shape;
  /// InputError naming the file, tensor, and what differs otherwise.
  template <class T>
  std::vector<T> read(std::string_view name, const std::vector<std::int64_t>& shape) const;
  /// \brief The values of tensor `name` with T's dtype and any shape.
  template <class T>
  std::vector<T> readAny(std::string_view name) const;

  /// \brief The file bytes.
  std::string serialize() const;
  /// \brief Parses and validates file bytes; `source` names the file in errors.
  static SafeTensors deserialize(std::string_view bytes, const std::string& source);

  /// \brief Writes the file atomically (temporary file + rename).
  void save(const std::filesystem::path& path) const;
  /// \brief Largest file load() reads: 16 GiB (a checkpoint holds its replay buffer).
  static constexpr std::uint64_t kMaxFileBytes = std::uint64_t{16} << 30;
  /// \brief Reads and validates a file; InputError naming it on any problem (a file over
  /// kMaxFileBytes, or not a regular file, is refused before it is read).
  static SafeTensors load(const std::filesystem::path& path);

  /// \brief The file this came from ("" when built in memory).
  const std::string& source() const { return source_; }

 private:
  std::string where() const { return source_.empty() ? std::string("safetensors") : source_; }

  std::vector<TensorData> tensors_;
  std::map<std::string, std::string> metadata_;
  std::string source_;
};

/// \brief Shape as "[2, 3]" for messages.
std::string shapeText(const std::vector<std::int64_t>& shape);

extern template void SafeTensors::add<float>(std::string, std::vector<std::int64_t>,
                                             std::span<const float>);
extern template void SafeTensors::add<double>(std::string, std::vector<std::int64_t>,
                                              std::span<const double>);
extern template void SafeTensors::add<std::int64_t>(std::string, std::vector<std::int64_t>,
                                                    std::span<const std::int64_t>);
extern template void SafeTensors::add<std::uint64_t>(std::string, std::vector<std::int64_t>,
                                                     std::span<const std::uint64_t>);
extern template void SafeTensors::add<std::uint8_t>(std::string, std::vector<std::int64_t>,
                                                    std::span<const std::uint8_t>);
extern template std::vector<float> SafeTensors::read<float>(std::string_view,
                                                            const std::vector<std::int64_t>&) const;
extern template std::vector<double> SafeTensors::read<double>(
    std::string_view, const std::vector<std::int64_t>&) const;
extern template std::vector<std::int64_t> SafeTensors::read<std::int64_t>(
    std::string_view, const std::vector<std::int64_t>&) const;
extern template std::vector<std::uint64_t> SafeTensors::read<std::uint64_t>(
    std::string_view, const std::vector<std::int64_t>&) const;
extern template std::vector<std::uint8_t> SafeTensors::read<std::uint8_t>(
    std::string_view, const std::vector<std::int64_t>&) const;
extern template std::vector<float> SafeTensors::readAny<float>(std::string_view) const;
extern template std::vector<double> SafeTensors::readAny<double>(std::string_view) const;
extern template std::vector<std::int64_t> SafeTensors::readAny<std::int64_t>(
    std::string_view) const;
extern template std::vector<std::uint64_t> SafeTensors::readAny<std::uint64_t>(
    std::string_view) const;
extern template std::vector<std::uint8_t> SafeTensors::readAny<std::uint8_t>(
    std::string_view) const;

}  // namespace hybridnav::nn
