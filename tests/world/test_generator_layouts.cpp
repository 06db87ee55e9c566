// The layout each generator promises: maze passages, cave fill, office rooms and doors,
// warehouse shelves, random obstacles.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/world/generators.hpp"
#include "world/independent_checks.hpp"

using namespace hybridnav::world;
using namespace hybridnav::test;

// ---- Maze ----

namespace {

struct MazeCount {
  int passages = 0;
  int dead_ends = 0;
  bool spanning = false;  // every maze cell joined through open passages
};

// Reads the passages back from the grid through the documented layout.
MazeCount countMaze(const OccupancyGrid& g, const MazeConfig& c) {
  const int k = static_cast<int>(std::lround(c.corridor_width / c.resolution));
  const int w = static_cast<int>(std::lround(c.wall_thickness / c.resolution));
  auto x0 = [&](int col) { return w + col * (k + w); };
  UnionFind uf(static_cast<std::size_t>(c.cols * c.rows));
  std::vector<int> degree(static_cast<std::size_t>(c.cols * c.rows), 0);
  MazeCount out;
  for (int r = 0; r < c.rows; ++r) {
    for (int col = 0; col < c.cols; ++col) {
      const int id = col + r * c.cols;
      // The wall cell midway between two maze cells is free exactly when they are joined.
      if (col + 1 < c.cols && g.isFree(x0(col) + k + w / 2, x0(r) + k / 2)) {
        ++out.passages, ++degree[id], ++degree[id + 1];
        uf.join(id, id + 1);
      }
      if (r + 1 < c.rows && g.isFree(x0(col) + k / 2, x0(r) + k + w / 2)) {
        ++out.passages, ++degree[id], ++degree[id + c.cols];
        uf.join(id, id + c.cols);
      }
    }
  }
  out.dead_ends = static_cast<int>(std::count(degree.begin(), degree.end(), 1));
  out.spanning = true;
  for (int id = 1; id < c.cols * c.rows; ++id) out.spanning &= uf.find(id) == uf.find(0);
  return out;
}

}  // namespace

TEST(Maze, GridSizeFollowsTheLayout) {
  MazeConfig c;
  c.cols = 7;
  c.rows = 4;
  c.corridor_width = 1.2;
  c.wall_thickness = 0.15;
  const Scene s = generateScene(c, 1);
  EXPECT_EQ(s.grid->width(), 7 * 24 + 8 * 3);
  EXPECT_EQ(s.grid->height(), 4 * 24 + 5 * 3);
}

TEST(Maze, UnbraidedMazeIsASpanningTree) {
  MazeConfig c;
  c.cols = 9;
  c.rows = 6;
  for (int seed = 0; seed < 50; ++seed) {
    const Scene s = generateScene(c, seed);
    const MazeCount m = countMaze(*s.grid, c);
    EXPECT_EQ(m.passages, c.cols * c.rows - 1) << "seed " << seed;
    EXPECT_TRUE(m.spanning) << "seed " << seed;
  }
}

TEST(Maze, FullBraidLeavesNoDeadEndAndAddsLoops) {
  MazeConfig c;
  c.braid = 1.0;
  for (int seed = 0; seed < 20; ++seed) {
    const MazeCount m = countMaze(*generateScene(c, seed).grid, c);
    EXPECT_EQ(m.dead_ends, 0) << "seed " << seed;
    EXPECT_GT(m.passages, c.cols * c.rows - 1);
    EXPECT_TRUE(m.spanning);
  }
}

TEST(Maze, PartialBraidOpensAboutThatFractionOfDeadEnds) {
  // Each opened dead end adds one passage (one extra when two dead ends meet, which only
  // lowers the count of dead ends further), so the dead ends left over many seeds lie
  // between none and (1 - braid) of the perfect maze's dead ends.
  MazeConfig perfect, braided;
  braided.braid = 0.5;
  int before = 0, after = 0;
  for (int seed = 0; seed < 30; ++seed) {
    before += countMaze(*generateScene(perfect, seed).grid, perfect).dead_ends;
    after += countMaze(*generateScene(braided, seed).grid, braided).dead_ends;
  }
  EXPECT_GT(before, 0);
  EXPECT_LT(after, 0.6 * before);
  EXPECT_GT(after, 0.2 * before);
}

// ---- Cave ----

namespace {

double binomialTail(int n, double p, int k_min) {  // P(X >= k_min), X ~ Bin(n, p)
  double total = 0.0;
  for (int k = std::max(k_min, 0); k <= n; ++k)
    total += std::tgamma(n + 1.0) / (std::tgamma(k + 1.0) * std::tgamma(n - k + 1.0)) *
             std::pow(p, k) * std::pow(1.0 - p, n - k);
  return total;
}

// Occupied fraction of the lattice cells at least `margin` cells in from the edge, read at
// each lattice cell's centre.
double latticeFill(const OccupancyGrid& g, const CaveConfig& c, int margin) {
  int occupied = 0, total = 0;
  for (int cj = margin; cj < c.cells_y - margin; ++cj) {
    for (int ci = margin; ci < c.cells_x - margin; ++ci) {
      const auto cell = g.cellAt({(ci + 0.5) * c.cell_size, (cj + 0.5) * c.cell_size});
      occupied += g.isOccupied(cell->i, cell->j);
      ++total;
    }
  }
  return static_cast<double>(occupied) / total;
}

CaveConfig openCave() {  // large, with a tiny robot so that almost every draw is accepted
  CaveConfig c;
  c.cells_x = 60;
  c.cells_y = 60;
  c.placement.min_start_goal_distance = 1.0;
  c.placement.clearance_margin = 0.01;
  return c;
}

}  // namespace

TEST(Cave, UnsmoothedFillMatchesTheProbability) {
  CaveConfig c = openCave();
  c.smoothing_iterations = 0;
  RobotSpec tiny;
  tiny.footprint.radius = 0.01;
  double sum = 0.0;
  const int seeds = 20;
  for (int seed = 0; seed < seeds; ++seed)
    sum += latticeFill(*generateScene(c, seed, tiny).grid, c, 1);
  // 20 x 58^2 Bernoulli(0.25) cells: standard error 0.0016.
  EXPECT_NEAR(sum / seeds, c.fill, 0.01);
}

TEST(Cave, OneSmoothingStepMatchesTheBinomialPrediction) {
  CaveConfig c = openCave();
  c.smoothing_iterations = 1;
  RobotSpec tiny;
  tiny.footprint.radius = 0.01;
  const double p = c.fill;
  // A cell two or more cells in from the ring sees 8 random neighbours, N ~ Bin(8, p).
  const double expected =
      p * binomialTail(8, p, c.death_threshold) + (1.0 - p) * binomialTail(8, p, c.birth_threshold);
  double sum = 0.0;
  const int seeds = 20;
  for (int seed = 0; seed < seeds; ++seed)
    sum += latticeFill(*generateScene(c, seed, tiny).grid, c, 2);
  EXPECT_NEAR(sum / seeds, expected, 0.01);
  EXPECT_LT(expected, p);  // the rule thins a sparse field
}

TEST(Cave, DefaultSmoothingKeepsTheFieldNearBarnDensity) {
  // Smoothing thins a sparse random field (isolated cells vanish) without erasing it.
  const CaveConfig c;
  constexpr int kSeeds = 40;
  double sum = 0.0;
  for (int seed = 0; seed < kSeeds; ++seed)
    sum += latticeFill(*generateScene(*defaultGeneratorConfig("cave"), seed).grid, c, 2);
  const double fill = sum / kSeeds;
  EXPECT_GT(fill, 0.4 * c.fill);
  EXPECT_LT(fill, 1.0 * c.fill);
}

TEST(Cave, GridIsTheLatticeRasterised) {
  const CaveConfig c;
  const Scene s = generateScene(c, 11);
  EXPECT_EQ(s.grid->width(), 90);  // 30 cells of 0.15 m at 0.05 m
  EXPECT_EQ(s.grid->height(), 90);
  // Every 3 x 3 block of grid cells is one lattice cell.
  for (int j = 0; j < 90; ++j)
    for (int i = 0; i < 90; ++i)
      ASSERT_EQ(s.grid->at(i, j), s.grid->at(3 * (i / 3) + 1, 3 * (j / 3) + 1));
}

// ---- Office ----

TEST(Office, EveryRoomHasADoorOntoTheCorridorAndIsReachable) {
  const OfficeConfig c;
  for (int seed = 0; seed < 25; ++seed) {
    const OfficeScene o = generateOffice(c, seed);
    const OccupancyGrid& g = *o.scene.grid;
    const double r = o.scene.robot.footprint.boundingRadius();
    ASSERT_GE(o.rooms.size(), 2u * c.min_rooms_per_side);
    ASSERT_LE(o.rooms.size(), 2u * c.max_rooms_per_side);
    Components comp(g, r);
    const int hall = comp.label(o.corridor.center());
    ASSERT_GE(hall, 0);
    for (const OfficeRoom& room : o.rooms) {
      EXPECT_NEAR(room.door.max.x - room.door.min.x, c.door_width, 1e-9);
      const bool below = std::abs(room.door.max.y - o.corridor.min.y) < 1e-9;
      const bool above = std::abs(room.door.min.y - o.corridor.max.y) < 1e-9;
      EXPECT_TRUE(below || above) << "door not on the corridor wall, seed " << seed;
      EXPECT_GE(room.door.min.x, room.interior.min.x);
      EXPECT_LE(room.door.max.x, room.interior.max.x);
      // The opening is free through the wall, and the wall beside it is solid.
      for (int k = 0; k < 10; ++k) {
        const Vec2 p{room.door.min.x + (k + 0.5) / 10 * (room.door.max.x - room.door.min.x),
                     room.door.center().y};
        EXPECT_TRUE(g.isFree(g.cellAt(p)->i, g.cellAt(p)->j));
      }
      const Vec2 jamb{room.door.min.x - 0.03, room.door.center().y};
      if (jamb.x > room.interior.min.x) {
        EXPECT_TRUE(g.isOccupied(g.cellAt(jamb)->i, g.cellAt(jamb)->j));
      }
      // Some robot position inside the room is reachable from the corridor.
      bool reachable = false;
      for (int j = 0; j < g.height() && !reachable; ++j)
        for (int i = 0; i < g.width() && !reachable; ++i)
          reachable =
              room.interior.contains(g.cellCenter(i, j)) && comp.label(g.cellCenter(i, j)) == hall;
      EXPECT_TRUE(reachable) << "room not reachable, seed " << seed;
    }
  }
}

TEST(Office, CorridorIsFreeAndRoomsFillTheFloor) {
  const OfficeConfig c;
  for (int seed = 0; seed < 10; ++seed) {
    const OfficeScene o = generateOffice(c, seed);
    const OccupancyGrid& g = *o.scene.grid;
    EXPECT_NEAR(o.corridor.max.y - o.corridor.min.y, c.corridor_width, 1e-9);
    for (int j = 0; j < g.height(); ++j)
      for (int i = 0; i < g.width(); ++i)
        if (o.corridor.contains(g.cellCenter(i, j))) {
          ASSERT_TRUE(g.isFree(i, j));
        }
    double room_area = 0.0;
    for (const OfficeRoom& room : o.rooms)
      room_area +=
          (room.interior.max.x - room.interior.min.x) * (room.interior.max.y - room.interior.min.y);
    // Rooms + corridor + walls tile the floor: the walls take less than a tenth of it.
    const double floor = c.width * c.height;
    const double corridor = (o.corridor.max.x - o.corridor.min.x) * c.corridor_width;
    EXPECT_LT(floor - room_area - corridor, 0.1 * floor);
    EXPECT_GT(floor - room_area - corridor, 0.0);
  }
}

TEST(Office, GenerateSceneMatchesGenerateOffice) {
  const OfficeConfig c;
  const Scene a = generateScene(c, 5);
  const OfficeScene b = generateOffice(c, 5);
  EXPECT_EQ(*a.grid, *b.scene.grid);
  EXPECT_EQ(a.start, b.scene.start);
}

// ---- Warehouse and random obstacles ----

TEST(Warehouse, SizeAndShelvesFollowTheLayout) {
  const WarehouseConfig c;
  const Scene s = generateScene(c, 2);
  const OccupancyGrid& g = *s.grid;
  EXPECT_NEAR(g.width() * g.resolution(), c.width(), 1e-9);
  EXPECT_NEAR(g.height() * g.resolution(), c.height(), 1e-9);
  EXPECT_NEAR(c.width(), 2 * 2.2 + 3 * 7.0 + 2 * 2.5, 1e-12);
  EXPECT_NEAR(c.height(), 2 * 2.2 + 5 * 1.0 + 4 * 2.4, 1e-12);
  for (int r = 0; r < c.shelf_rows; ++r) {
    for (int b = 0; b < c.shelves_per_row; ++b) {
      const double x = 2.2 + b * (c.shelf_length + c.cross_aisle_width) + 0.5 * c.shelf_length;
      const double y = 2.2 + r * (c.shelf_depth + c.aisle_width) + 0.5 * c.shelf_depth;
      const auto cell = g.cellAt({x, y});
      EXPECT_TRUE(g.isOccupied(cell->i, cell->j)) << "shelf " << r << ", " << b;
    }
  }
}

TEST(Warehouse, WithoutPalletsTheLayoutIsFixed) {
  WarehouseConfig c;
  c.pallets = 0;
  const Scene a = generateScene(c, 1), b = generateScene(c, 2);
  EXPECT_EQ(*a.grid, *b.grid);
  const OccupancyGrid& g = *a.grid;
  const std::size_t wall =
      g.cells().size() - static_cast<std::size_t>((g.width() - 8) * (g.height() - 8));
  const std::size_t shelves = static_cast<std::size_t>(c.shelf_rows * c.shelves_per_row * 140 * 20);
  EXPECT_EQ(g.counts().occupied, wall + shelves);
}

TEST(RandomObstacles, WithoutObstaclesOnlyTheBorderIsOccupied) {
  RandomObstaclesConfig c;
  c.boxes = 0;
  c.circles = 0;
  c.width = 8.0;
  c.height = 6.0;
  const Scene s = generateScene(c, 4);
  EXPECT_EQ(s.grid->width(), 160);
  EXPECT_EQ(s.grid->height(), 120);
  EXPECT_EQ(s.grid->counts().occupied, 160u * 120u - 156u * 116u);
}

TEST(RandomObstacles, AnAxisAlignedBoxCoversExactlyItsCells) {
  // A 0.8 m square box at a random position covers 16 x 16 cell centres at 0.05 m, unless it
  // reaches into the border wall.
  RandomObstaclesConfig c;
  c.boxes = 1;
  c.circles = 0;
  c.min_size = c.max_size = 0.8;
  c.rotate_boxes = false;
  c.placement.min_start_goal_distance = 1.0;
  int whole = 0;
  for (int seed = 0; seed < 20; ++seed) {
    const Scene scene = generateScene(c, seed);
    const OccupancyGrid& g = *scene.grid;
    int i0 = g.width(), i1 = -1, j0 = g.height(), j1 = -1, n = 0;
    for (int j = 2; j < g.height() - 2; ++j) {
      for (int i = 2; i < g.width() - 2; ++i) {
        if (!g.isOccupied(i, j)) continue;
        ++n;
        i0 = std::min(i0, i), i1 = std::max(i1, i), j0 = std::min(j0, j), j1 = std::max(j1, j);
      }
    }
    ASSERT_GT(n, 0) << "seed " << seed;
    if (i0 == 2 || j0 == 2 || i1 == g.width() - 3 || j1 == g.height() - 3) continue;
    ++whole;
    EXPECT_EQ(n, 16 * 16) << "seed " << seed;
    EXPECT_EQ(i1 - i0 + 1, 16);
    EXPECT_EQ(j1 - j0 + 1, 16);
  }
  EXPECT_GT(whole, 10);
}
