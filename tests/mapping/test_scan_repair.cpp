#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/mapping/scan_repair.hpp"
#include "hybridnav/world/lidar.hpp"
#include "test_support.hpp"

using namespace hybridnav;

namespace {

std::shared_ptr<world::OccupancyGrid> roomWithPillar() {
  auto grid = test::walledGrid(100, 80, 0.05);  // 5 m x 4 m
  for (int j = 30; j < 40; ++j)
    for (int i = 60; i < 70; ++i) grid->set(i, j, world::CellState::Occupied);
  return grid;
}

}  // namespace

TEST(ScanRepair, DeadBeamsGetTheRangesTheExactLidarMeasuresOnTheSameMap) {
  const auto grid = roomWithPillar();
  world::LidarSpec spec;
  spec.beams = 180;
  spec.max_range = 4.0;
  spec.mount = {0.1, 0.0, 0.2};
  const world::Lidar lidar(spec, grid);
  const world::Pose2D pose{1.3, 1.7, 0.4};
  std::vector<float> truth(180), scan(180);
  lidar.scan(pose, {}, truth);
  scan = truth;
  for (std::size_t k = 0; k < scan.size(); k += 3) scan[k] = 0.0f;
  scan[1] = 7.5f;  // a live beam, whatever it reads, is left alone
  EXPECT_EQ(mapping::fillDeadBeams(*grid, pose, spec, scan), 60u);
  for (std::size_t k = 0; k < scan.size(); ++k) {
    if (k == 1)
      EXPECT_EQ(scan[k], 7.5f);
    else
      EXPECT_NEAR(scan[k], truth[k], 1e-4) << "beam " << k;
  }
  // Beams that hit nothing within range read max_range; unknown cells let beams through.
  world::OccupancyGrid unknown = *grid;
  for (int j = 1; j < 79; ++j)
    for (int i = 1; i < 99; ++i) unknown.set(i, j, world::CellState::Unknown);
  EXPECT_NEAR(mapping::castGridRay(unknown, {2.5, 2.0}, 0.0, 10.0), 2.45, 1e-9);
  EXPECT_EQ(mapping::castGridRay(unknown, {2.5, 2.0}, 0.0, 1.0), 1.0);
  // Beyond the map's edge is open space, as for the LiDAR.
  const world::OccupancyGrid open(20, 20, 0.1);
  EXPECT_EQ(mapping::castGridRay(open, {1.0, 1.0}, 0.3, 6.0), 6.0);
  std::vector<float> wrong(10, 0.0f);
  EXPECT_THROW(mapping::fillDeadBeams(*grid, pose, spec, wrong), core::InputError);
}

TEST(ScanRepair, DeadBeamsAlsoMeetTheTracksAtTheirPredictedPositions) {
  const auto grid = roomWithPillar();
  world::LidarSpec spec;
  spec.beams = 360;
  spec.max_range = 4.0;
  const world::Lidar lidar(spec, grid);
  const world::Pose2D pose{1.0, 2.0, 0.3};
  // A track seen at t = 2 s at (1.5, 1.0) walking at (0.4, 0.3) m/s, filled at t = 3 s: the
  // exact LiDAR's ranges to a disc at (1.9, 1.3).
  mapping::Track track;
  track.time = 2.0;
  track.position = {1.5, 1.0};
  track.velocity = {0.4, 0.3};
  track.radius = 0.25;
  const world::AgentState person{{1.9, 1.3}, {}, 0.25};
  std::vector<float> truth(360);
  lidar.scan(pose, std::span(&person, 1), truth);
  std::vector<float> scan(360, 0.0f);  // all dead
  EXPECT_EQ(mapping::fillDeadBeams(*grid, std::span(&track, 1), 3.0, pose, spec, scan), 360u);
  for (std::size_t k = 0; k < scan.size(); ++k)
    EXPECT_NEAR(scan[k], truth[k], 1e-4) << "beam " << k;
  // Live beams are left alone; no tracks is the map-only fill; inside a disc reads min_range.
  std::vector<float> live = truth;
  live[5] = 0.0f;
  EXPECT_EQ(mapping::fillDeadBeams(*grid, std::span(&track, 1), 3.0, pose, spec, live), 1u);
  const world::Pose2D inside{1.85, 1.3, 0.0};
  std::fill(scan.begin(), scan.end(), 0.0f);
  mapping::fillDeadBeams(*grid, std::span(&track, 1), 3.0, inside, spec, scan);
  EXPECT_EQ(scan[0], static_cast<float>(spec.min_range));
}

TEST(ScanMemory, FillsDeadBeamsWithObstaclesSeenFromEarlierPoses) {
  const auto grid = roomWithPillar();
  world::LidarSpec spec;
  spec.beams = 360;
  spec.max_range = 4.0;
  const world::Lidar lidar(spec, grid);
  mapping::ScanMemory memory(*grid);
  // A first scan from the room's left part sees the pillar's west face and the walls.
  const world::Pose2D first{1.0, 1.75, 0.0};
  std::vector<float> scan(360);
  lidar.scan(first, {}, scan);
  memory.insert(first, spec, scan);
  // From a pose 0.3 m further on, the beams toward the pillar are dead.
  const world::Pose2D later{1.3, 1.75, 0.0};
  std::vector<float> truth(360);
  lidar.scan(later, {}, truth);
  scan = truth;
  for (int k = 170; k < 190; ++k) scan[static_cast<std::size_t>(k)] = 0.0f;  // straight ahead
  EXPECT_EQ(memory.fill(later, spec, scan), 20u);
  for (int k = 170; k < 190; ++k) {
    // The exact range to the pillar (at x = 3.0) within a cell and a half of the true one.
    EXPECT_NEAR(scan[static_cast<std::size_t>(k)], truth[static_cast<std::size_t>(k)], 0.075)
        << "beam " << k;
  }
  // Nothing seen yet: an empty memory reads max_range; clear() forgets.
  memory.clear();
  for (int k = 170; k < 190; ++k) scan[static_cast<std::size_t>(k)] = 0.0f;
  memory.fill(later, spec, scan);
  EXPECT_EQ(scan[180], 4.0f);
}
