#include <gtest/gtest.h>

#include <string>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/world/map_io.hpp"
#include "loader_fixtures.hpp"

using namespace hybridnav::world;
namespace core = hybridnav::core;
using hybridnav::test::TempDir;

namespace {

/// A grid with every class, seeded, at an off-zero origin and resolution.
OccupancyGrid mixedGrid(int width, int height) {
  OccupancyGrid grid(width, height, 0.1, {-2.25, 3.5});
  core::Rng rng(7);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const double u = rng.uniform(0.0, 1.0);
      grid.set(i, j,
               u < 0.5   ? CellState::Free
               : u < 0.8 ? CellState::Occupied
                         : CellState::Unknown);
    }
  return grid;
}

}  // namespace

TEST(MapServerWriter, WritesMapSaversTrinaryImageTopRowFirst) {
  // 3 x 2 grid; grid row 1 (the top) is free, occupied, unknown; row 0 unknown, free, occupied.
  OccupancyGrid grid(3, 2, 0.5);
  grid.set(0, 1, CellState::Free);
  grid.set(1, 1, CellState::Occupied);
  grid.set(2, 1, CellState::Unknown);
  grid.set(0, 0, CellState::Unknown);
  grid.set(1, 0, CellState::Free);
  grid.set(2, 0, CellState::Occupied);
  const std::string pgm = mapServerPgm(grid);
  const std::string header = "P5\n# CREATOR: hybridnav 0.5 m/pix\n3 2\n255\n";
  ASSERT_EQ(pgm.size(), header.size() + 6);
  EXPECT_EQ(pgm.substr(0, header.size()), header);
  const std::string pixels = pgm.substr(header.size());
  const unsigned char want[6] = {254, 0, 205, 205, 254, 0};
  for (int k = 0; k < 6; ++k) EXPECT_EQ(static_cast<unsigned char>(pixels[k]), want[k]) << k;
  EXPECT_EQ(mapServerYaml(grid, "m.pgm"),
            "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
}

TEST(MapServerWriter, RoundTripKeepsEveryCellsClassOriginAndResolution) {
  TempDir dir;
  const OccupancyGrid grid = mixedGrid(37, 23);
  const MapServerFiles files = saveMapServer(grid, dir.path() / "belief");
  EXPECT_EQ(files.yaml, dir.path() / "belief.yaml");
  EXPECT_EQ(files.pgm, dir.path() / "belief.pgm");
  const OccupancyGrid back = loadMapServer(files.yaml);
  ASSERT_EQ(back.width(), grid.width());
  ASSERT_EQ(back.height(), grid.height());
  EXPECT_EQ(back.resolution(), grid.resolution());
  EXPECT_EQ(back.origin().x, grid.origin().x);
  EXPECT_EQ(back.origin().y, grid.origin().y);
  std::size_t differ = 0;
  for (int j = 0; j < grid.height(); ++j)
    for (int i = 0; i < grid.width(); ++i) differ += back.at(i, j) != grid.at(i, j);
  EXPECT_EQ(differ, 0u);
  const CellCounts c = back.counts();
  EXPECT_GT(c.unknown, 0u);  // all three classes took part
  EXPECT_GT(c.occupied, 0u);
  EXPECT_GT(c.free, 0u);
}

TEST(MapServerWriter, RejectsAFolderAsPrefixAndLeavesNothing) {
  TempDir dir;
  EXPECT_THROW(saveMapServer(mixedGrid(4, 4), dir.path() / ""), core::InputError);
  EXPECT_THROW(saveMapServer(mixedGrid(4, 4), dir.path() / "no" / "such" / "map"),
               core::InputError);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}
