// The in-memory entry points of the loaders (what the fuzz harnesses call) read bytes exactly
// as the file loaders read the same bytes from disk.
#include <gtest/gtest.h>

#include <string>

#include "hybridnav/world/barn.hpp"
#include "hybridnav/world/map_io.hpp"
#include "hybridnav/world/npy.hpp"
#include "hybridnav/world/scoring.hpp"
#include "loader_fixtures.hpp"

using namespace hybridnav::world;
using hybridnav::test::expectInputError;
using hybridnav::test::TempDir;

TEST(ParseFromBytes, MapServerYamlAndImage) {
  const TempDir dir;
  const std::string yaml =
      "image: tiny.pgm\nresolution: 0.5\norigin: [1.0, -2.0, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  // Row 0 (top): occupied, free, unknown; row 1: free, free, occupied.
  const std::string pgm =
      std::string("P5\n3 2\n255\n") + '\x00' + '\xff' + '\xcd' + '\xfe' + '\xff' + '\x00';
  dir.write("tiny.pgm", pgm);
  const auto file = dir.write("tiny.yaml", yaml);
  const OccupancyGrid g = parseMapServer(yaml, pgm, file);
  EXPECT_EQ(g, loadMapServer(file));
  EXPECT_EQ(g.width(), 3);
  EXPECT_EQ(g.at(0, 1), CellState::Occupied);
  EXPECT_EQ(g.at(2, 1), CellState::Unknown);
  EXPECT_EQ(g.at(2, 0), CellState::Occupied);
  EXPECT_EQ(g.counts().free, 3u);
  expectInputError([&] { parseMapServer(yaml, "P5\n3 2\n255\nab", file); },
                   {"tiny.yaml", "field 'image'", "truncated"});
}

TEST(ParseFromBytes, MovingAiMapAndScen) {
  const TempDir dir;
  const std::string map = "type octile\nheight 2\nwidth 3\nmap\n.@.\nG..\n";
  const std::string scen = "version 1\n0\tm.map\t3\t2\t0\t0\t2\t1\t2.41421356\n";
  const auto map_file = dir.write("m.map", map);
  const auto scen_file = dir.write("m.map.scen", scen);
  EXPECT_EQ(parseMovingAiMap(map, map_file.string()), loadMovingAiMap(map_file));
  EXPECT_EQ(parseMovingAiMap(map, "m.map").counts().occupied, 1u);
  const auto s = parseMovingAiScen(scen, "m.map.scen");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].goal_x, 2);
  EXPECT_DOUBLE_EQ(s[0].optimal_length, loadMovingAiScen(scen_file)[0].optimal_length);
  expectInputError([&] { parseMovingAiMap("type octile\nheight 2\n", "x.map"); }, {"x.map"});
}

TEST(ParseFromBytes, BarnWorldFromArrays) {
  NpyArray grid;
  grid.shape = {30, 30};
  grid.data.assign(900, 0.0);
  grid.data[3 * 30 + 4] = 1.0;
  NpyArray path;
  path.shape = {2, 2};
  path.data = {1.0, 15.0, 2.0, 15.0};
  const BarnWorld w = barnWorldFromArrays(grid, path, 7, "g.npy", "p.npy");
  EXPECT_EQ(w.index, 7);
  ASSERT_EQ(w.cylinders.size(), 1u);
  EXPECT_NEAR(w.cylinders[0].center.x, -4.425 + 0.15 * 3, 1e-12);
  // run.py's L: start, the two cells mapped to (0.15 r - 4.575, 0.15 c + 5.075), goal.
  const double x1 = 0.15 - 4.575, x2 = 0.3 - 4.575, y = 0.15 * 15 + 5.075;
  const double expected =
      std::hypot(x1 + 2.25, y - 3.0) + (x2 - x1) + std::hypot(-2.25 - x2, 13.0 - y);
  EXPECT_NEAR(w.reference_length, expected, 1e-9);
  path.data[0] = 30.0;
  expectInputError([&] { barnWorldFromArrays(grid, path, 7, "g.npy", "p.npy"); }, {"p.npy"});
}

TEST(ParseFromBytes, TrajectoryCsv) {
  const TempDir dir;
  const std::string text = "t,x,y,theta\n0,1,2,0.5\n0.1,1.1,2,0.5\n";
  const auto file = dir.write("run.csv", text);
  const auto a = parseTrajectoryCsv(text, "run.csv");
  const auto b = loadTrajectoryCsv(file);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(a[1].t, b[1].t);
  EXPECT_EQ(a[1].pose.x, 1.1);
  expectInputError([&] { parseTrajectoryCsv("t,x,y\n0,1,zz\n", "bad.csv"); }, {"bad.csv:2"});
}
