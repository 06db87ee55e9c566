#include <gtest/gtest.h>

#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/map_io.hpp"
#include "loader_fixtures.hpp"
#include "test_support.hpp"

using namespace hybridnav::world;
namespace core = hybridnav::core;
using hybridnav::test::expectInputError;
using hybridnav::test::TempDir;

namespace {

struct Benchmark {
  std::string map;         ///< relative to movingai/
  int size;                ///< width = height
  std::size_t passable;    ///< '.' and 'G' in the map rows (counted with tr on the file)
  std::size_t scenarios;   ///< lines of the .scen minus its header (wc -l)
  MovingAiScenario first;  ///< first scenario line, read off the file
};

const Benchmark kBenchmarks[] = {
    {"arena/arena.map", 49, 2054, 130, {0, "arena.map", 49, 49, 19, 26, 19, 29, 3.0}},
    {"maze/maze512-1-0.map",
     512,
     131071,
     12120,
     {0, "maze512-1-0.map", 512, 512, 477, 130, 476, 131, 2.0}},
    {"random/random512-10-0.map",
     512,
     235900,
     1780,
     {0, "random512-10-0.map", 512, 512, 174, 10, 172, 9, 2.41421356}},
    {"room/8room_000.map",
     512,
     206642,
     2140,
     {0, "8room_000.map", 512, 512, 105, 484, 105, 485, 1.0}},
};

}  // namespace

TEST(MovingAi, BenchmarkMapsAndScenarios) {
  for (const Benchmark& b : kBenchmarks) {
    SCOPED_TRACE(b.map);
    const auto map_path = hybridnav::test::sharedData("movingai/" + b.map);
    if (!std::filesystem::exists(map_path)) GTEST_SKIP() << "no shared data at " << map_path;
    const OccupancyGrid g = loadMovingAiMap(map_path);
    EXPECT_EQ(g.width(), b.size);
    EXPECT_EQ(g.height(), b.size);
    EXPECT_DOUBLE_EQ(g.resolution(), 1.0);
    EXPECT_EQ(g.origin(), (Vec2{0.0, 0.0}));
    EXPECT_EQ(g.counts().free, b.passable);
    EXPECT_EQ(g.counts().unknown, 0u);

    auto scen_path = map_path;
    scen_path += ".scen";
    const auto scen = loadMovingAiScen(scen_path);
    ASSERT_EQ(scen.size(), b.scenarios);
    const MovingAiScenario& s = scen.front();
    EXPECT_EQ(s.bucket, b.first.bucket);
    EXPECT_EQ(s.map, b.first.map);
    EXPECT_EQ(s.width, b.first.width);
    EXPECT_EQ(s.height, b.first.height);
    EXPECT_EQ(s.start_x, b.first.start_x);
    EXPECT_EQ(s.start_y, b.first.start_y);
    EXPECT_EQ(s.goal_x, b.first.goal_x);
    EXPECT_EQ(s.goal_y, b.first.goal_y);
    EXPECT_DOUBLE_EQ(s.optimal_length, b.first.optimal_length);
    int blocked = 0;
    for (const MovingAiScenario& t : scen) {
      EXPECT_EQ(t.width, g.width());
      EXPECT_EQ(t.height, g.height());
      EXPECT_EQ(t.map, b.first.map);
      // File (x, y) with y down is grid cell (x, H - 1 - y).
      blocked += !g.isFree(t.start_x, g.height() - 1 - t.start_y);
      blocked += !g.isFree(t.goal_x, g.height() - 1 - t.goal_y);
    }
    EXPECT_EQ(blocked, 0);
  }
}

TEST(MovingAi, ArenaOrientation) {
  const auto p = hybridnav::test::sharedData("movingai/arena/arena.map");
  if (!std::filesystem::exists(p)) GTEST_SKIP() << "no shared data at " << p;
  const OccupancyGrid g = loadMovingAiMap(p);
  // File row 1 reads "TTT............TTTT.TTT...": x = 2 blocked, x = 3 free, x = 19 free.
  EXPECT_TRUE(g.isOccupied(2, 47));
  EXPECT_TRUE(g.isFree(3, 47));
  EXPECT_TRUE(g.isOccupied(18, 47));
  EXPECT_TRUE(g.isFree(19, 47));
  // File row 7 has its only interior trees at x = 24, 25; row 48 is all trees.
  EXPECT_TRUE(g.isOccupied(24, 41));
  EXPECT_TRUE(g.isFree(23, 41));
  for (int x = 0; x < 49; ++x) EXPECT_TRUE(g.isOccupied(x, 0));
}

TEST(MovingAi, CrlfAndCharacterClasses) {
  TempDir dir;
  const auto p =
      dir.write("tiny.map", "type octile\r\nheight 2\r\nwidth 5\r\nmap\r\n.@GTO\r\nSW...\r\n");
  const OccupancyGrid g = loadMovingAiMap(p);
  ASSERT_EQ(g.width(), 5);
  ASSERT_EQ(g.height(), 2);
  const bool top_free[] = {true, false, true, false, false};
  const bool bottom_free[] = {false, false, true, true, true};
  for (int x = 0; x < 5; ++x) {
    EXPECT_EQ(g.isFree(x, 1), top_free[x]) << x;
    EXPECT_EQ(g.isFree(x, 0), bottom_free[x]) << x;
  }
  EXPECT_EQ(loadMap(p), g);

  const auto s = dir.write("tiny.map.scen",
                           "version 1.0\r\n3\ttiny.map\t5\t2\t0\t0\t2\t0\t2.00000000\r\n\r\n");
  const auto scen = loadMovingAiScen(s);
  ASSERT_EQ(scen.size(), 1u);
  EXPECT_EQ(scen[0].bucket, 3);
  EXPECT_EQ(scen[0].map, "tiny.map");
  EXPECT_EQ(scen[0].goal_x, 2);
  EXPECT_DOUBLE_EQ(scen[0].optimal_length, 2.0);
}

TEST(MovingAi, TrailerAfterBlankLineIsIgnored) {
  TempDir dir;
  const auto p = dir.write("t.map", "type octile\nheight 1\nwidth 2\nmap\n.@\n\n@article{x}\n");
  const OccupancyGrid g = loadMovingAiMap(p);
  EXPECT_TRUE(g.isFree(0, 0));
  EXPECT_TRUE(g.isOccupied(1, 0));
}

TEST(MovingAi, MalformedMapsNameFileAndLine) {
  TempDir dir;
  const auto bad = [&](const std::string& name, const std::string& text,
                       std::initializer_list<std::string> parts) {
    const auto p = dir.write(name, text);
    std::vector<std::string> all{name};
    all.insert(all.end(), parts);
    try {
      loadMovingAiMap(p);
      ADD_FAILURE() << name << ": expected InputError";
    } catch (const core::InputError& e) {
      for (const std::string& part : all)
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  bad("width.map", "type octile\nheight 2\nwidth 3\nmap\n...\n..\n", {":6:", "width 3"});
  bad("rows.map", "type octile\nheight 3\nwidth 2\nmap\n..\n..\n", {"3 map rows"});
  bad("extra.map", "type octile\nheight 1\nwidth 2\nmap\n..\n..\n", {":6:", "height 1"});
  bad("height.map", "type octile\nheight -2\nwidth 2\nmap\n..\n", {":2:", "height"});
  bad("nowidth.map", "type octile\nheight 1\nmap\n..\n", {"width"});
  bad("type.map", "type hex\nheight 1\nwidth 1\nmap\n.\n", {":1:", "hex"});
  bad("nomap.map", "type octile\nheight 1\nwidth 1\n", {"map"});
  expectInputError([&] { loadMovingAiMap(dir.path() / "absent.map"); }, {"absent.map"});
}

TEST(MovingAi, GridSizeIsBoundedBeforeTheGridIsAllocated) {
  TempDir dir;
  // 10^8 cells declared by a 40-byte file: refused before any allocation.
  const auto tiny = dir.write("tiny.map", "type octile\nheight 10000\nwidth 10000\nmap\n");
  expectInputError([&] { loadMovingAiMap(tiny); }, {"tiny.map", "bytes"});
  const auto huge = dir.write("huge.map", "type octile\nheight 1048576\nwidth 1048576\nmap\n");
  expectInputError([&] { loadMovingAiMap(huge); }, {"huge.map", "limit"});
  const auto side = dir.write("side.map", "type octile\nheight 1048577\nwidth 1\nmap\n");
  hybridnav::test::expectOneLineInputError([&] { loadMovingAiMap(side); }, {"side.map", "height"});
  const auto type = dir.write("type.map", "type oct\x01ile\nheight 1\nwidth 1\nmap\n.\n");
  hybridnav::test::expectOneLineInputError([&] { loadMovingAiMap(type); }, {"\\x01"});
}

TEST(MovingAi, MalformedScenariosNameFileAndLine) {
  TempDir dir;
  const auto bad = [&](const std::string& name, const std::string& text, const std::string& part) {
    const auto p = dir.write(name, text);
    expectInputError([&] { loadMovingAiScen(p); }, {name, part});
  };
  const std::string ok = "0\tm.map\t4\t4\t0\t0\t3\t3\t4.24264069\n";
  bad("version.scen", "version 2\n" + ok, "version");
  bad("noversion.scen", ok, ":1:");
  bad("fields.scen", "version 1\n" + ok + "0\tm.map\t4\t4\t0\t0\t3\n", ":3:");
  bad("int.scen", "version 1\n0\tm.map\t4\t4\tx\t0\t3\t3\t1\n", "start_x");
  bad("len.scen", "version 1\n0\tm.map\t4\t4\t0\t0\t3\t3\tlong\n", "optimal_length");
  bad("outside.scen", "version 1\n0\tm.map\t4\t4\t0\t0\t4\t3\t1\n", "outside");
  bad("inf.scen", "version 1\n0\tm.map\t4\t4\t0\t0\t3\t3\tinf\n", "optimal_length");
  bad("nan.scen", "version 1\n0\tm.map\t4\t4\t0\t0\t3\t3\tnan\n", "optimal_length");
  EXPECT_EQ(loadMovingAiScen(dir.write("ok.scen", "version 1\n" + ok)).size(), 1u);
}
