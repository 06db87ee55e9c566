#include <gtest/gtest.h>

#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/limits.hpp"
#include "hybridnav/world/map_io.hpp"
#include "loader_fixtures.hpp"
#include "test_support.hpp"

using namespace hybridnav::world;
using hybridnav::test::expectInputError;
using hybridnav::test::TempDir;

namespace {

constexpr CellState F = CellState::Free;
constexpr CellState O = CellState::Occupied;
constexpr CellState U = CellState::Unknown;

std::string yaml(const std::string& image, const std::string& extra = "",
                 const std::string& thresholds = "occupied_thresh: 0.6\nfree_thresh: 0.2\n") {
  return "image: " + image + "\nresolution: 0.5\norigin: [-1.5, 2.0, 0.0]\nnegate: 0\n" +
         thresholds + extra;
}

/// 3 x 2 image, top row first. With p = (255 - v) / 255: 0 -> 1, 102 -> 0.6 exactly,
/// 101 -> 0.604, 204 -> 0.2 exactly, 205 -> 0.196, 255 -> 0.
const std::string kP2 = "P2\n# a comment\n3 2\n# another\n255\n0 102 101\n204 205 255\n";

std::string p5(const std::string& header, std::initializer_list<int> bytes) {
  std::string s = header;
  for (int b : bytes) s.push_back(static_cast<char>(b));
  return s;
}

void expectCells(const OccupancyGrid& g, std::initializer_list<CellState> top,
                 std::initializer_list<CellState> bottom) {
  ASSERT_EQ(g.width(), 3);
  ASSERT_EQ(g.height(), 2);
  int i = 0;
  for (CellState s : top) EXPECT_EQ(g.at(i++, 1), s) << "top row, column " << i - 1;
  i = 0;
  for (CellState s : bottom) EXPECT_EQ(g.at(i++, 0), s) << "bottom row, column " << i - 1;
}

void expectCounts(const std::string& name, std::size_t free, std::size_t occupied,
                  std::size_t unknown, int width, int height) {
  const auto p = hybridnav::test::sharedData("rosmaps/" + name + ".yaml");
  if (!std::filesystem::exists(p)) GTEST_SKIP() << "no shared data at " << p;
  const OccupancyGrid g = loadMapServer(p);
  EXPECT_EQ(g.width(), width);
  EXPECT_EQ(g.height(), height);
  const CellCounts n = g.counts();
  EXPECT_EQ(n.free, free);
  EXPECT_EQ(n.occupied, occupied);
  EXPECT_EQ(n.unknown, unknown);
}

}  // namespace

TEST(MapServer, DepotKnownCounts) {
  expectCounts("depot", 179481, 5947, 0, 604, 307);
}

TEST(MapServer, Tb3SandboxKnownCounts) {
  expectCounts("tb3_sandbox", 7903, 870, 138683, 384, 384);
  const auto p = hybridnav::test::sharedData("rosmaps/tb3_sandbox.yaml");
  if (!std::filesystem::exists(p)) GTEST_SKIP();
  const OccupancyGrid g = loadMapServer(p);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.05);
  EXPECT_EQ(g.origin(), (Vec2{-10.0, -10.0}));
}

TEST(MapServer, WarehouseKnownCounts) {
  expectCounts("warehouse", 1422292, 30951, 230801, 1006, 1674);
}

TEST(MapServer, AsciiTrinaryThresholdsAreStrictAsInNav2) {
  TempDir dir;
  dir.write("m.pgm", kP2);
  const OccupancyGrid g = loadMapServer(dir.write("m.yaml", yaml("m.pgm")));
  // A sample exactly on a threshold (102, 204) is unknown: nav2 uses p > occ and p < free.
  expectCells(g, {O, U, O}, {U, F, F});
}

TEST(MapServer, BinaryNegateMatchesAscii) {
  TempDir dir;
  dir.write("m.pgm", p5("P5\n3 2\n255\n", {0, 102, 101, 204, 205, 255}));
  const OccupancyGrid plain = loadMapServer(dir.write("a.yaml", yaml("m.pgm")));
  expectCells(plain, {O, U, O}, {U, F, F});
  // Negated, p = v / 255: 0, 0.4, 0.396, 0.8, 0.804, 1.
  std::string negated = yaml("m.pgm");
  negated.replace(negated.find("negate: 0"), 9, "negate: true");
  expectCells(loadMapServer(dir.write("b.yaml", negated)), {F, U, U}, {O, O, O});
  negated.replace(negated.find("negate: true"), 12, "negate: 1");
  expectCells(loadMapServer(dir.write("c.yaml", negated)), {F, U, U}, {O, O, O});
}

TEST(MapServer, SixteenBitSamplesAreBigEndian) {
  TempDir dir;
  // maxval 1000; samples 0, 1000, 500 / 800, 300, 750 -> p = 1, 0, 0.5 / 0.2, 0.7, 0.25.
  dir.write("m.pgm", p5("P5 3 2 1000\n",
                        {0x00, 0x00, 0x03, 0xE8, 0x01, 0xF4, 0x03, 0x20, 0x01, 0x2C, 0x02, 0xEE}));
  const OccupancyGrid g = loadMapServer(
      dir.write("m.yaml", yaml("m.pgm", "", "occupied_thresh: 0.65\nfree_thresh: 0.25\n")));
  expectCells(g, {O, F, U}, {F, O, U});
}

TEST(MapServer, ScaleModeEqualsTrinaryWithoutAlpha) {
  TempDir dir;
  dir.write("m.pgm", kP2);
  const OccupancyGrid trinary =
      loadMapServer(dir.write("t.yaml", yaml("m.pgm", "mode: trinary\n")));
  const OccupancyGrid scale = loadMapServer(dir.write("s.yaml", yaml("m.pgm", "mode: scale\n")));
  const OccupancyGrid deflt = loadMapServer(dir.write("d.yaml", yaml("m.pgm")));
  EXPECT_EQ(scale, trinary);
  EXPECT_EQ(deflt, trinary);
}

TEST(MapServer, RawModeReadsPercentagesAndIgnoresNegate) {
  TempDir dir;
  // Raw values as occupancy percent: 0 free, 100 occupied, 66 > 65 occupied, 24 < 25 free,
  // 25 on the threshold unknown, 101 and 255 out of range unknown.
  dir.write("m.pgm", "P2 4 2 255\n0 100 66 24\n25 101 255 50\n");
  const std::string t = "occupied_thresh: 0.65\nfree_thresh: 0.25\n";
  const OccupancyGrid g = loadMapServer(dir.write("r.yaml", yaml("m.pgm", "mode: raw\n", t)));
  ASSERT_EQ(g.width(), 4);
  const CellState top[] = {F, O, O, F}, bottom[] = {U, U, U, U};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(g.at(i, 1), top[i]) << i;
    EXPECT_EQ(g.at(i, 0), bottom[i]) << i;
  }
  std::string negated = yaml("m.pgm", "mode: raw\n", t);
  negated.replace(negated.find("negate: 0"), 9, "negate: 1");
  EXPECT_EQ(loadMapServer(dir.write("n.yaml", negated)), g);
}

TEST(MapServer, ImagePathRelativeToYamlFolderOrAbsolute) {
  TempDir dir;
  const auto pgm = dir.write("maps/img/m.pgm", kP2);
  const OccupancyGrid rel = loadMapServer(dir.write("maps/m.yaml", yaml("img/m.pgm")));
  expectCells(rel, {O, U, O}, {U, F, F});
  const OccupancyGrid abs = loadMapServer(dir.write("elsewhere/a.yaml", yaml(pgm.string())));
  EXPECT_EQ(abs, rel);
  EXPECT_EQ(loadMap(dir.path() / "maps/m.yaml"), rel);
}

TEST(MapServer, OriginIsTheLowerLeftPixelCorner) {
  TempDir dir;
  // Only the bottom-left pixel is black.
  dir.write("m.pgm", "P2 3 2 255\n255 255 255\n0 255 255\n");
  const OccupancyGrid g = loadMapServer(dir.write("m.yaml", yaml("m.pgm")));
  EXPECT_DOUBLE_EQ(g.resolution(), 0.5);
  EXPECT_EQ(g.origin(), (Vec2{-1.5, 2.0}));
  EXPECT_EQ(g.maxCorner(), (Vec2{0.0, 3.0}));
  EXPECT_EQ(g.cellCenter(0, 0), (Vec2{-1.25, 2.25}));
  EXPECT_EQ(g.at(*g.cellAt({-1.25, 2.25})), O);
  EXPECT_EQ(g.at(*g.cellAt({-1.25, 2.75})), F);
  EXPECT_EQ(g.counts().occupied, 1u);
}

TEST(MapServer, MissingFilesNameThePath) {
  TempDir dir;
  expectInputError([&] { loadMapServer(dir.path() / "absent.yaml"); }, {"absent.yaml"});
  const auto y = dir.write("m.yaml", yaml("nothere.pgm"));
  expectInputError([&] { loadMapServer(y); }, {"m.yaml", "image", "nothere.pgm"});
}

TEST(MapServer, MissingFieldNamesFileAndField) {
  TempDir dir;
  dir.write("m.pgm", kP2);
  const std::string full = yaml("m.pgm");
  for (const std::string field :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    std::string text;
    std::size_t start = 0;
    while (start < full.size()) {
      const std::size_t end = full.find('\n', start);
      const std::string line = full.substr(start, end - start + 1);
      if (line.rfind(field + ":", 0) != 0) text += line;
      start = end + 1;
    }
    const auto y = dir.write("no_" + field + ".yaml", text);
    expectInputError([&] { loadMapServer(y); }, {"no_" + field + ".yaml", "'" + field + "'"});
  }
}

TEST(MapServer, BadFieldValuesNameFileAndField) {
  TempDir dir;
  dir.write("m.pgm", kP2);
  const auto bad = [&](const std::string& name, const std::string& from, const std::string& to,
                       const std::string& field) {
    std::string text = yaml("m.pgm", "mode: trinary\n");
    text.replace(text.find(from), from.size(), to);
    const auto y = dir.write(name, text);
    expectInputError([&] { loadMapServer(y); }, {name, field});
  };
  bad("nan.yaml", "resolution: 0.5", "resolution: .nan", "resolution");
  bad("text.yaml", "resolution: 0.5", "resolution: fine", "resolution");
  bad("neg.yaml", "resolution: 0.5", "resolution: -0.5", "resolution");
  bad("yaw.yaml", "[-1.5, 2.0, 0.0]", "[-1.5, 2.0, 0.3]", "yaw");
  bad("two.yaml", "[-1.5, 2.0, 0.0]", "[-1.5, 2.0]", "origin");
  bad("mode.yaml", "mode: trinary", "mode: fancy", "mode");
  bad("negate.yaml", "negate: 0", "negate: 2", "negate");
  bad("order.yaml", "free_thresh: 0.2", "free_thresh: 0.7", "free_thresh");
  bad("range.yaml", "occupied_thresh: 0.6", "occupied_thresh: 1.5", "occupied_thresh");
  bad("syntax.yaml", "origin: [-1.5, 2.0, 0.0]", "origin: [-1.5, 2.0", "syntax.yaml");
}

TEST(MapServer, MalformedPgmNamesTheImage) {
  TempDir dir;
  const auto check = [&](const std::string& name, const std::string& pgm, const std::string& what) {
    dir.write(name + ".pgm", pgm);
    const auto y = dir.write(name + ".yaml", yaml(name + ".pgm"));
    expectInputError([&] { loadMapServer(y); }, {name + ".yaml", name + ".pgm", what});
  };
  check("magic", "P6\n3 2\n255\n", "magic");
  check("header", "P5\n3 x\n255\n", "height");
  check("maxval", "P5\n3 2\n70000\n", "maxval");
  check("short5", p5("P5\n3 2\n255\n", {0, 0, 0, 0, 0}), "truncated");
  check("short16", p5("P5\n3 2\n1000\n", {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}), "truncated");
  check("short2", "P2\n3 2\n255\n0 0 0\n0 0\n", "truncated");
  check("big", "P2\n3 2\n100\n0 0 0\n0 0 101\n", "maxval");
  check("empty", "", "magic");
}

TEST(MapServer, EchoedMagicStaysOnOneLine) {
  TempDir dir;
  dir.write("p.pgm", "P\n3 2\n255\n");
  const auto y = dir.write("p.yaml", yaml("p.pgm"));
  hybridnav::test::expectOneLineInputError([&] { loadMapServer(y); }, {"magic", "'P\\n'"});
}

TEST(MapServer, PixelCountIsBoundedBeforeTheImageIsRead) {
  TempDir dir;
  // 2^20 x 2^20 pixels: each side is allowed, the product is not (whatever the file holds).
  dir.write("huge.pgm", "P5\n1048576 1048576\n255\n");
  const auto y = dir.write("huge.yaml", yaml("huge.pgm"));
  expectInputError([&] { loadMapServer(y); },
                   {"huge.pgm", "1048576 x 1048576", std::to_string(kMaxGridCells)});
}

TEST(MapIo, UnknownExtensionListsSupportedOnes) {
  expectInputError([] { loadMap("maps/world.png"); },
                   {"world.png", ".png", ".yaml", ".yml", ".map", ".npy"});
}
