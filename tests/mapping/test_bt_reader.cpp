// The guarded `.bt` reader (OccupancyMap::load / fromBinary): real trees round-trip, and every
// malformed file is an InputError naming it before OctoMap's recursive reader sees a byte.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/mapping/occupancy_map.hpp"

using namespace hybridnav;
using mapping::OccupancyMap;
using world::CellState;
using world::OccupancyGrid;

namespace {

constexpr const char* kSource = "maps/test.bt";

OccupancyGrid randomGrid(int w, int h, double res, world::Vec2 origin, std::uint64_t seed) {
  OccupancyGrid g(w, h, res, origin);
  core::Rng rng(seed);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double u = rng.uniform();
      g.set(i, j, u < 0.15 ? CellState::Occupied : u < 0.25 ? CellState::Unknown : CellState::Free);
    }
  return g;
}

/// The bytes OccupancyMap::save writes for a grid.
std::string savedBytes(const OccupancyGrid& g, const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("hybridnav_bt_" + name);
  OccupancyMap::fromGrid(g).save(path);
  const std::string bytes = core::readFile(path);
  std::filesystem::remove(path);
  return bytes;
}

std::string header(const std::string& size, const std::string& res,
                   const std::string& id = "OcTree") {
  return "# Octomap OcTree binary file\n# a comment\nid " + id + "\nsize " + size + "\nres " + res +
         "\ndata\n";
}

/// A chain of `levels` bitfields (root included), each with one inner child, ending in one
/// occupied leaf at depth `levels`: levels + 1 nodes. The root's child is child 4 (the z bit
/// of the top level: z key 32768, the slab at z = res / 2 that OccupancyMap projects), every
/// later one child 0, so the leaf is the voxel of keys (0, 0, 32768).
std::string chain(int levels) {
  std::string data;
  for (int k = 0; k < levels; ++k) {
    const char bits = k + 1 < levels ? '\x03' : '\x02';  // inner (1, 1) or occupied (0, 1)
    data += k == 0 ? std::string{'\x00', bits} : std::string{bits, '\x00'};
  }
  return data;
}

/// The message of the InputError `bytes` raise; fails the test when they load.
std::string rejection(const std::string& bytes) {
  try {
    OccupancyMap::fromBinary(bytes, kSource);
  } catch (const core::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted a malformed .bt file";
  return "";
}

void expectRejected(const std::string& bytes, const std::string& words) {
  const std::string msg = rejection(bytes);
  EXPECT_EQ(msg.rfind(kSource, 0), 0u) << msg;  // names the file first
  EXPECT_NE(msg.find(words), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

}  // namespace

TEST(BtReader, RealTreesRoundTrip) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const OccupancyGrid g = randomGrid(45, 31, 0.05, {-1.0, 2.0}, seed);
    const std::string bytes = savedBytes(g, "round_trip.bt");
    const OccupancyMap back = OccupancyMap::fromBinary(bytes, kSource);
    EXPECT_EQ(back.leafCount(), OccupancyMap::fromGrid(g).leafCount());
    EXPECT_DOUBLE_EQ(back.resolution(), 0.05);
    for (int j = 0; j < g.height(); ++j)
      for (int i = 0; i < g.width(); ++i) ASSERT_EQ(back.state(g.cellCenter(i, j)), g.at(i, j));
    // The window is the bounding box of the known cells: every known cell is inside it.
    const auto counts = back.counts();
    EXPECT_EQ(counts.free + counts.occupied, g.counts().free + g.counts().occupied);
  }
}

TEST(BtReader, AHandMadeChainOfSixteenLevelsIsOneVoxel) {
  // The voxel of keys (0, 0, 32768) is centred at x = y = (0 - 32768 + 0.5) * res.
  const OccupancyMap m = OccupancyMap::fromBinary(header("17", "0.5") + chain(16), kSource);
  EXPECT_EQ(m.leafCount(), 1u);
  EXPECT_DOUBLE_EQ(m.resolution(), 0.5);
  const double c = (0 - 32768 + 0.5) * 0.5;
  const auto counts = m.counts();
  EXPECT_EQ(counts.occupied, 1u);
  EXPECT_EQ(counts.free + counts.unknown, 0u);
  EXPECT_EQ(m.state({c, c}), CellState::Occupied);
  EXPECT_EQ(m.state({c + 0.5, c}), CellState::Unknown);
}

TEST(BtReader, EveryTruncationIsRejected) {
  const std::string bytes = savedBytes(randomGrid(9, 7, 0.1, {0.0, 0.0}, 4), "truncated.bt");
  ASSERT_NO_THROW(OccupancyMap::fromBinary(bytes, kSource));
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::string msg = rejection(bytes.substr(0, n));
    ASSERT_EQ(msg.rfind(kSource, 0), 0u) << "cut at " << n << ": " << msg;
  }
}

TEST(BtReader, RejectsAStreamOfOnes) {
  // OctoMap itself recurses on every 0xFF bitfield until the stack overflows.
  for (std::size_t n : {64u, 100000u})
    expectRejected(header("200", "0.05") + std::string(n, '\xff'), "deeper than");
}

TEST(BtReader, RejectsTreesDeeperThanSixteenLevels) {
  ASSERT_NO_THROW(OccupancyMap::fromBinary(header("17", "0.05") + chain(16), kSource));
  expectRejected(header("18", "0.05") + chain(17), "deeper than OctoMap's 16 levels");
}

TEST(BtReader, RejectsSizesThatDoNotMatchTheStream) {
  const std::string data = chain(16);
  expectRejected(header("18", "0.05") + data, "holds 17 nodes");
  expectRejected(header("16", "0.05") + data, "more nodes than the header's size 16");
  expectRejected(header("4294967295", "0.05") + data, "cannot fit in 32 bytes");
  expectRejected(header("4294967296", "0.05") + data, "'size' must be a node count");
  expectRejected(header("99999999999999999999999", "0.05") + data, "'size' must be a node count");
  expectRejected(header("-3", "0.05") + data, "'size' must be a node count");
  expectRejected(header("0", "0.05") + data, "after an empty tree");
}

TEST(BtReader, RejectsBadResolutions) {
  const std::string data = chain(16);
  for (const char* res : {"nan", "inf", "-inf", "0", "-0.05", "1e-9", "1e9", "0.05x", "0x1p-4"})
    expectRejected(header("17", res) + data, "'res'");
}

TEST(BtReader, RejectsMalformedHeadersAndStreams) {
  const std::string data = chain(16);
  expectRejected("P5\n2 2\n255\nabcd", "not an OctoMap binary");
  expectRejected(header("17", "0.05", "ColorOcTree") + data, "'ColorOcTree' is not supported");
  expectRejected("# Octomap OcTree binary file\nsize 17\nres 0.05\ndata\n" + data, "missing 'id'");
  expectRejected("# Octomap OcTree binary file\nid OcTree\nres 0.05\ndata\n" + data,
                 "missing 'size'");
  expectRejected("# Octomap OcTree binary file\nid OcTree\nsize 17\ndata\n" + data,
                 "missing 'res'");
  expectRejected(
      "# Octomap OcTree binary file\nid OcTree\nsize 17\nres 0.05\nres 0.1\ndata\n" + data,
      "'res' given twice");
  expectRejected(
      "# Octomap OcTree binary file\nid OcTree\nsize 17\ncolour red\nres 0.05\ndata\n" + data,
      "unknown keyword 'colour'");
  expectRejected("# Octomap OcTree binary file\nid OcTree\nsize 17\nres 0.05\n", "'data' line");
  expectRejected(header("17", "0.05") + data + "x", "1 bytes after the end of the tree");
  // An inner node whose bitfield declares no child (OctoMap never writes one).
  expectRejected(header("2", "0.05") + std::string("\x03\x00\x00\x00", 4),
                 "an inner node without children");
  expectRejected(header("1", "0.05") + std::string("\x00", 1), "truncated");
}

TEST(BtReader, RejectsTreesWiderThanAMapWindow) {
  // A root without children is one leaf covering the whole key space: 65536 x 65536 voxels.
  expectRejected(header("1", "0.05") + std::string("\x00\x00", 2), "more than the 16777216 cells");
}

TEST(BtReader, LoadNamesTheFile) {
  const auto path = std::filesystem::temp_directory_path() / "hybridnav_bt_ones.bt";
  core::writeFileAtomic(path, header("1000", "0.05") + std::string(4096, '\xff'));
  try {
    OccupancyMap::load(path);
    ADD_FAILURE() << "accepted a stream of ones";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path.string(), 0), 0u) << e.what();
  }
  std::filesystem::remove(path);
}
