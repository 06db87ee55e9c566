#include <gtest/gtest.h>

#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/limits.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

using namespace hybridnav::world;
namespace core = hybridnav::core;

TEST(OccupancyGrid, CellWorldRoundTrip) {
  OccupancyGrid g(10, 5, 0.5, {-1.0, 2.0});
  EXPECT_EQ(g.maxCorner(), (Vec2{4.0, 4.5}));
  const Vec2 c = g.cellCenter(3, 4);
  EXPECT_DOUBLE_EQ(c.x, 0.75);
  EXPECT_DOUBLE_EQ(c.y, 4.25);
  ASSERT_TRUE(g.cellAt(c).has_value());
  EXPECT_EQ(*g.cellAt(c), (CellIndex{3, 4}));
  EXPECT_FALSE(g.cellAt({4.0, 3.0}).has_value());  // the upper bound is open
  EXPECT_FALSE(g.cellAt({-1.01, 3.0}).has_value());
  EXPECT_EQ(*g.cellAt({-1.0, 2.0}), (CellIndex{0, 0}));
}

TEST(OccupancyGrid, CountsAndOutsideReadsOccupied) {
  OccupancyGrid g(4, 3, 1.0);
  g.set(0, 0, CellState::Occupied);
  g.set(3, 2, CellState::Unknown);
  g.set(1, 2, CellState::Unknown);
  const CellCounts n = g.counts();
  EXPECT_EQ(n.free, 9u);
  EXPECT_EQ(n.occupied, 1u);
  EXPECT_EQ(n.unknown, 2u);
  EXPECT_TRUE(g.isOccupied(-1, 0));
  EXPECT_EQ(g.at(4, 0, CellState::Unknown), CellState::Unknown);
}

TEST(OccupancyGrid, RejectsBadSizes) {
  EXPECT_THROW(OccupancyGrid(0, 3, 1.0), core::InputError);
  EXPECT_THROW(OccupancyGrid(3, 3, 0.0), core::InputError);
  EXPECT_THROW(OccupancyGrid(3, 3, std::nan("")), core::InputError);
}

TEST(OccupancyGrid, CellCountIsBoundedBeforeTheAllocation) {
  // 2^15 x 2^14 = 2^29 cells: twice the limit.
  try {
    OccupancyGrid(1 << 15, 1 << 14, 1.0);
    ADD_FAILURE() << "no InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(kMaxGridCells)), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(OccupancyGrid(1 << 10, 1 << 10, 1.0));
}
