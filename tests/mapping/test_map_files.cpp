#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <variant>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/mapping/map_files.hpp"
#include "hybridnav/mapping/occupancy_map.hpp"
#include "hybridnav/world/map_io.hpp"

using namespace hybridnav;
using world::CellState;
using world::OccupancyGrid;

namespace {

/// A belief as a robot builds one: a room's scans from two poses over an all-unknown window,
/// so that it holds free, occupied and never-observed cells.
OccupancyGrid scannedBelief() {
  OccupancyGrid room(80, 60, 0.05, {-1.0, 0.5});
  for (int i = 0; i < 80; ++i) room.set(i, 50, CellState::Occupied);
  for (int j = 0; j < 50; ++j) room.set(60, j, CellState::Occupied);
  mapping::OccupancyMap belief(room);
  world::LidarSpec spec;
  spec.beams = 90;
  spec.max_range = 3.0;
  for (const world::Pose2D pose : {world::Pose2D{0.5, 1.5, 0.0}, world::Pose2D{1.5, 2.0, 1.0}}) {
    std::vector<float> ranges(static_cast<std::size_t>(spec.beams));
    // Exact ranges to the two walls (y = 3.0, x = 2.0) or max range, by ray geometry.
    for (int b = 0; b < spec.beams; ++b) {
      const double a = pose.theta + spec.beamAngle(b);
      double r = spec.max_range;
      if (std::sin(a) > 1e-9) r = std::min(r, (3.0 - pose.y) / std::sin(a));
      if (std::cos(a) > 1e-9) r = std::min(r, (2.0 - pose.x) / std::cos(a));
      ranges[static_cast<std::size_t>(b)] = static_cast<float>(r);
    }
    belief.insertScan(pose, spec, ranges);
  }
  return belief.toGrid();
}

std::size_t differingCells(const OccupancyGrid& a, const OccupancyGrid& b) {
  std::size_t n = 0;
  for (int j = 0; j < a.height(); ++j)
    for (int i = 0; i < a.width(); ++i) n += a.at(i, j) != b.at(i, j);
  return n;
}

std::filesystem::path tempPrefix(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("hybridnav_map_files_" + name);
}

}  // namespace

TEST(MapFiles, BeliefThroughMapServerFilesKeepsEveryCellsClass) {
  const OccupancyGrid belief = scannedBelief();
  const world::CellCounts c = belief.counts();
  ASSERT_GT(c.free, 0u);
  ASSERT_GT(c.occupied, 0u);
  ASSERT_GT(c.unknown, 0u);
  const world::MapServerFiles files = world::saveMapServer(belief, tempPrefix("belief"));
  const OccupancyGrid back = mapping::loadMapFile(files.yaml);
  ASSERT_EQ(back.width(), belief.width());
  ASSERT_EQ(back.height(), belief.height());
  EXPECT_EQ(back.origin().x, belief.origin().x);
  EXPECT_EQ(back.origin().y, belief.origin().y);
  EXPECT_EQ(differingCells(back, belief), 0u);
  std::filesystem::remove(files.yaml);
  std::filesystem::remove(files.pgm);
}

TEST(MapFiles, OctoMapFileReadsAsABareMapOverItsBoundingBox) {
  const OccupancyGrid belief = scannedBelief();
  const std::filesystem::path bt = tempPrefix("belief.bt");
  mapping::OccupancyMap::fromGrid(belief).save(bt);
  const OccupancyGrid back = mapping::loadMapFile(bt);
  // The tree's bounding box covers the observed cells; resampled onto the original window,
  // every cell is back in its class (unobserved cells outside the box read unknown).
  EXPECT_EQ(differingCells(mapping::resampleOnto(back, belief), belief), 0u);
  const auto loaded = mapping::loadSceneOrMapFile(bt);
  ASSERT_TRUE(std::holds_alternative<OccupancyGrid>(loaded));
  EXPECT_EQ(std::get<OccupancyGrid>(loaded).counts().occupied, belief.counts().occupied);
  std::filesystem::remove(bt);
  EXPECT_THROW(mapping::loadMapFile(tempPrefix("missing.bt")), core::InputError);
}

TEST(MapFiles, ResampleOntoTakesTheStateAtEachCellCentre) {
  // Prior: 2 x 1 cells of 1 m from x = 0: free, occupied. Window: 4 x 2 cells of 0.5 m from
  // (-0.5, 0): centres x = -0.25 (outside), 0.25, 0.75 (free cell), 1.25 (occupied cell);
  // both rows y = 0.25, 0.75 lie in the prior's row.
  OccupancyGrid prior(2, 1, 1.0);
  prior.set(0, 0, CellState::Free);
  prior.set(1, 0, CellState::Occupied);
  const OccupancyGrid window(4, 2, 0.5, {-0.5, 0.0});
  const OccupancyGrid out = mapping::resampleOnto(prior, window);
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(out.at(0, j), CellState::Unknown);
    EXPECT_EQ(out.at(1, j), CellState::Free);
    EXPECT_EQ(out.at(2, j), CellState::Free);
    EXPECT_EQ(out.at(3, j), CellState::Occupied);
  }
  EXPECT_EQ(out.resolution(), 0.5);
}
