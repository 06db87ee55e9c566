#pragma once

// The OctoMap binary tree format (`.bt`), checked before OctoMap's own reader sees a byte.
//
// A file is a text header, then the node stream:
//
//     # Octomap OcTree binary file
//     # ... more comment lines ...
//     id OcTree
//     size N          (nodes in the tree, root and inner nodes included)
//     res R           (voxel edge, metres)
//     data
//     <node stream>
//
// The node stream is the tree in depth-first pre-order: per inner node one 16-bit child
// bitfield (two bytes, children 0-3 then 4-7), two bits per child, low bit first:
// (0, 0) no child, (1, 0) free leaf, (0, 1) occupied leaf, (1, 1) inner node whose own
// bitfield follows (after the subtrees of the inner children before it). OctoMap reads it
// recursively and trusts it: a stream of 0xFF bytes recurses until the stack overflows, and
// a node declared past the tree's 16 levels breaks its key arithmetic.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace hybridnav::mapping::bt {

inline constexpr int kTreeDepth = 16;             ///< OctoMap's fixed depth; leaves at most here
inline constexpr double kMinResolution = 1e-4;    ///< smallest voxel edge accepted (m)
inline constexpr double kMaxResolution = 1000.0;  ///< largest voxel edge accepted (m)

/// \brief What a checked file declares and holds.
struct Checked {
  double resolution = 0.0;
  std::uint64_t nodes = 0;  ///< nodes in the stream (= the header's size)
  std::string_view data;    ///< exactly the node stream
};

/// \brief Checks the header and walks the node stream iteratively (depth at most kTreeDepth,
/// at most `size` nodes, every byte consumed, inner nodes with at least one child). Throws
/// core::InputError naming `source` and what is wrong.
Checked check(std::string_view bytes, const std::string& source);

}  // namespace hybridnav::mapping::bt
