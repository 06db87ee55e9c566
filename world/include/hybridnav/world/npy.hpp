#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::world {

/// \brief A NumPy array read from a `.npy` file, values widened to double, C (row-major) order.
struct NpyArray {
  std::vector<std::size_t> shape;  ///< empty for a 0-d (scalar) array
  std::vector<double> data;        ///< row-major; size = product of shape
  std::string dtype;               ///< the file's dtype descriptor, e.g. "<i8"

  std::size_t ndim() const { return shape.size(); }
  std::size_t size() const { return data.size(); }
  /// \brief Element (r, c) of a 2-D array, no bounds check.
  double at(std::size_t r, std::size_t c) const { return data[r * shape[1] + c]; }
};

/// \brief Reads a `.npy` file (NumPy format versions 1.0, 2.0 and 3.0, see numpy.lib.format).
///
/// Supported dtypes: |b1, |i1, |u1, <i2, <u2, <i4, <u4, <i8, <u8, <f4, <f8. C order only.
/// Integers beyond 2^53 in magnitude (not exact as double) are rejected. Throws InputError
/// naming the file and the offending field (magic, version, dtype, fortran_order, shape, size).
NpyArray readNpy(const std::filesystem::path& path);

/// \brief Parses the bytes of a `.npy` file; `source` names it in error messages.
NpyArray parseNpy(std::string_view bytes, const std::string& source);

}  // namespace hybridnav::world
