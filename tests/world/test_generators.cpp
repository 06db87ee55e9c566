#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "hybridnav/world/error.hpp"
#include "hybridnav/world/generators.hpp"
#include "hybridnav/world/random.hpp"
#include "world/independent_checks.hpp"

using namespace hybridnav::world;
using namespace hybridnav::test;

namespace {

constexpr int kSeeds = 40;

const std::vector<std::string> kGenerators{"random", "maze", "office", "warehouse", "cave"};

const std::vector<Scene>& scenesOf(const std::string& name) {
  static std::map<std::string, std::vector<Scene>> cache;
  auto& v = cache[name];
  if (v.empty())
    for (int s = 0; s < kSeeds; ++s) v.push_back(generateScene(*defaultGeneratorConfig(name), s));
  return v;
}

bool borderOccupied(const OccupancyGrid& g) {
  for (int i = 0; i < g.width(); ++i)
    if (g.isFree(i, 0) || g.isFree(i, g.height() - 1)) return false;
  for (int j = 0; j < g.height(); ++j)
    if (g.isFree(0, j) || g.isFree(g.width() - 1, j)) return false;
  return true;
}

class EveryGenerator : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(EveryGenerator, StartAndGoalAreFreeWithClearanceAndFarApart) {
  const GeneratorConfig config = *defaultGeneratorConfig(GetParam());
  const PlacementConfig& p = placementOf(config);
  for (const Scene& s : scenesOf(GetParam())) {
    const double needed = s.robot.footprint.boundingRadius() + p.clearance_margin;
    EXPECT_GE(bruteClearance(*s.grid, s.start.position()), needed - 1e-9) << s.name;
    EXPECT_GE(bruteClearance(*s.grid, s.goal.position()), needed - 1e-9) << s.name;
    EXPECT_GE(distance(s.start.position(), s.goal.position()), p.min_start_goal_distance) << s.name;
  }
}

TEST_P(EveryGenerator, StartAndGoalConnectedByIndependentFloodFill) {
  for (const Scene& s : scenesOf(GetParam())) {
    const double r = s.robot.footprint.boundingRadius();
    Components comp(*s.grid, r);
    const int a = comp.label(s.start.position()), b = comp.label(s.goal.position());
    EXPECT_GE(a, 0) << s.name;
    EXPECT_EQ(a, b) << s.name;
    EXPECT_TRUE(connected(*s.grid, s.start.position(), s.goal.position(), r)) << s.name;
  }
}

TEST_P(EveryGenerator, BorderWallsSurroundTheMap) {
  for (const Scene& s : scenesOf(GetParam())) {
    EXPECT_TRUE(borderOccupied(*s.grid)) << s.name;
    EXPECT_EQ(s.grid->origin(), (Vec2{0.0, 0.0}));
    EXPECT_TRUE(s.shapes.empty());  // everything is rasterised
  }
}

TEST_P(EveryGenerator, SameSeedGivesTheSameScene) {
  const GeneratorConfig config = *defaultGeneratorConfig(GetParam());
  for (int seed : {0, 7, 123456789}) {
    const Scene a = generateScene(config, seed), b = generateScene(config, seed);
    EXPECT_EQ(*a.grid, *b.grid);
    EXPECT_EQ(a.start, b.start);
    EXPECT_EQ(a.goal, b.goal);
    EXPECT_EQ(a.name, b.name);
  }
}

TEST_P(EveryGenerator, DifferentSeedsGiveDifferentGrids) {
  const auto& scenes = scenesOf(GetParam());
  for (std::size_t a = 0; a < 10; ++a)
    for (std::size_t b = a + 1; b < 10; ++b)
      EXPECT_NE(*scenes[a].grid, *scenes[b].grid) << "seeds " << a << " and " << b;
}

TEST_P(EveryGenerator, StartYawPointsAtTheGoalOrIsRandom) {
  GeneratorConfig config = *defaultGeneratorConfig(GetParam());
  const Scene toward = generateScene(config, 3);
  const Vec2 d = toward.goal.position() - toward.start.position();
  EXPECT_NEAR(toward.start.theta, std::atan2(d.y, d.x), 1e-12);
  placementOf(config).start_yaw = StartYaw::Random;
  int aligned = 0;
  for (int seed = 0; seed < 10; ++seed) {
    const Scene s = generateScene(config, seed);
    const Vec2 e = s.goal.position() - s.start.position();
    if (std::abs(wrapAngle(s.start.theta - std::atan2(e.y, e.x))) < 1e-6) ++aligned;
    EXPECT_GT(s.start.theta, -kPi);
    EXPECT_LE(s.start.theta, kPi);
  }
  EXPECT_EQ(aligned, 0);
}

TEST_P(EveryGenerator, AgentsStartInFreeSpaceAwayFromRobotAndPatrolsAreClear) {
  GeneratorConfig config = *defaultGeneratorConfig(GetParam());
  PlacementConfig& p = placementOf(config);
  p.pedestrians = 5;
  p.patrols = 2;
  if (GetParam() == "cave") {  // the BARN field is too small for a crowd of this size
    p.pedestrians = 2;
    p.patrols = 1;
    p.agent_radius = 0.15;
    p.min_patrol_length = 0.5;
    p.agent_keep_out = 0.3;
  }
  for (int seed = 0; seed < 5; ++seed) {
    const Scene s = generateScene(config, seed);
    const double r = s.robot.footprint.boundingRadius();
    ASSERT_EQ(s.agents.size(), static_cast<std::size_t>(p.pedestrians + p.patrols));
    Components robot_space(*s.grid, r);
    const int start_label = robot_space.label(s.start.position());
    for (std::size_t k = 0; k < s.agents.size(); ++k) {
      const AgentSpec& a = s.agents[k];
      EXPECT_EQ(a.kind, k < static_cast<std::size_t>(p.pedestrians) ? AgentKind::Pedestrian
                                                                    : AgentKind::Patrol);
      EXPECT_DOUBLE_EQ(a.radius, p.agent_radius);
      EXPECT_GE(bruteClearance(*s.grid, a.position), a.radius);
      EXPECT_GE(distance(a.position, s.start.position()), r + a.radius + p.agent_keep_out);
      EXPECT_GE(distance(a.position, s.goal.position()), r + a.radius + p.agent_keep_out);
      EXPECT_EQ(robot_space.label(a.position), start_label);
      for (std::size_t m = 0; m < k; ++m)
        EXPECT_GE(distance(a.position, s.agents[m].position), 2.0 * a.radius);
      if (a.kind == AgentKind::Patrol) {
        ASSERT_EQ(a.waypoints.size(), 2u);
        EXPECT_EQ(a.waypoints[0], a.position);
        const double len = distance(a.waypoints[0], a.waypoints[1]);
        EXPECT_GE(len, p.min_patrol_length);
        EXPECT_LE(len, p.max_patrol_length);
        EXPECT_DOUBLE_EQ(a.speed, p.patrol_speed);
        for (int t = 0; t <= 20; ++t) {
          const Vec2 q = a.waypoints[0] + (t / 20.0) * (a.waypoints[1] - a.waypoints[0]);
          EXPECT_GE(bruteClearance(*s.grid, q), a.radius);
        }
      } else {
        EXPECT_DOUBLE_EQ(a.speed, p.pedestrian_speed);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Generators, EveryGenerator, ::testing::ValuesIn(kGenerators),
                         [](const auto& info) { return info.param; });

TEST(Generators, NamesMatchTheirDefaultConfigs) {
  for (const std::string& name : kGenerators) {
    const auto config = defaultGeneratorConfig(name);
    ASSERT_TRUE(config.has_value()) << name;
    EXPECT_EQ(generatorName(*config), name);
  }
  EXPECT_FALSE(defaultGeneratorConfig("forest").has_value());
}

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
  double sum = 0.0;
  const auto& scenes = scenesOf("cave");
  for (const Scene& s : scenes) sum += latticeFill(*s.grid, c, 2);
  const double fill = sum / scenes.size();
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
    const OccupancyGrid& g = *generateScene(c, seed).grid;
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

// ---- Connectivity primitives ----

namespace {

// A 4 m x 2 m room split by a wall at x = 2 with one gap of `gap` cells centred at y = 1.
OccupancyGrid wallWithGap(int gap) {
  OccupancyGrid g(80, 40, 0.05);
  for (int j = 0; j < 40; ++j) {
    const bool in_gap = j >= 20 - gap / 2 && j < 20 - gap / 2 + gap;
    if (!in_gap) g.set(40, j, CellState::Occupied);
  }
  return g;
}

}  // namespace

TEST(Connectivity, GapWidthDecidesWhetherADiscPasses) {
  // A disc of radius 0.2 needs a 0.4 m gap; the centre lattice lets 9 cells (0.45 m) through,
  // not 8 (0.40 m: the free centres are 0.025 m off the gap's middle).
  EXPECT_TRUE(connected(wallWithGap(9), {1.0, 1.0}, {3.0, 1.0}, 0.2));
  EXPECT_FALSE(connected(wallWithGap(8), {1.0, 1.0}, {3.0, 1.0}, 0.2));
  EXPECT_TRUE(connected(wallWithGap(8), {1.0, 1.0}, {3.0, 1.0}, 0.17));
  EXPECT_FALSE(connected(wallWithGap(0), {1.0, 1.0}, {3.0, 1.0}, 0.01));
  EXPECT_TRUE(connected(wallWithGap(0), {1.0, 1.0}, {1.5, 0.5}, 0.2));
  EXPECT_FALSE(connected(wallWithGap(9), {1.0, 1.0}, {5.0, 1.0}, 0.2));  // outside the grid
  EXPECT_FALSE(connected(wallWithGap(9), {1.0, 0.1}, {3.0, 1.0}, 0.2));  // too near the edge
}

TEST(Connectivity, UnknownCellsBlockUnlessTreatedAsFree) {
  OccupancyGrid g(40, 20, 0.1);
  for (int j = 0; j < 20; ++j) g.set(20, j, CellState::Unknown);
  EXPECT_FALSE(connected(g, {0.5, 1.0}, {3.5, 1.0}, 0.2));
  EXPECT_TRUE(connected(g, {0.5, 1.0}, {3.5, 1.0}, 0.2, true));
}

TEST(Connectivity, InflateMatchesBruteForceOnRandomGrids) {
  for (int seed = 0; seed < 5; ++seed) {
    Rng rng(seed);
    OccupancyGrid g(60, 45, 0.05, {-1.0, 2.0});
    for (int j = 0; j < 45; ++j)
      for (int i = 0; i < 60; ++i)
        if (rng.bernoulli(0.04)) g.set(i, j, CellState::Occupied);
    for (double r : {0.0, 0.05, 0.12, 0.2, 0.33}) {
      const OccupancyGrid inflated = inflate(g, r);
      const std::vector<char> ok = bruteTraversable(g, r);
      for (int j = 0; j < 45; ++j)
        for (int i = 0; i < 60; ++i)
          ASSERT_EQ(inflated.isFree(i, j), static_cast<bool>(ok[g.index(i, j)]))
              << "cell " << i << ", " << j << ", radius " << r << ", seed " << seed;
    }
  }
}

TEST(Connectivity, ClearanceIsTheDistanceToTheNearestCellSquare) {
  OccupancyGrid g(100, 100, 0.1);
  g.set(50, 50, CellState::Occupied);  // square [5.0, 5.1] x [5.0, 5.1]
  EXPECT_NEAR(clearance(g, {4.0, 5.05}, 10.0), 1.0, 1e-12);
  EXPECT_NEAR(clearance(g, {4.7, 4.6}, 10.0), 0.5, 1e-12);  // to the corner (5.0, 5.0)
  EXPECT_NEAR(clearance(g, {5.05, 5.05}, 10.0), 0.0, 1e-12);
  EXPECT_NEAR(clearance(g, {1.0, 5.0}, 10.0), 1.0, 1e-12);  // the left edge is nearer
  EXPECT_NEAR(clearance(g, {2.5, 5.05}, 0.3), 0.3, 1e-12);  // capped
  EXPECT_EQ(clearance(g, {-1.0, 5.0}, 1.0), 0.0);
}

// ---- Bad input ----

namespace {

template <class Config>
std::string errorOf(const Config& config, RobotSpec robot = {}) {
  try {
    generateScene(config, 0, robot);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Generators, BadConfigNamesTheField) {
  using ::testing::HasSubstr;
  RandomObstaclesConfig random;
  random.min_size = 2.0;
  EXPECT_THAT(errorOf(random), HasSubstr("random.min_size"));
  random = {};
  random.resolution = -0.05;
  EXPECT_THAT(errorOf(random), HasSubstr("random.resolution"));
  random = {};
  random.width = std::nan("");
  EXPECT_THAT(errorOf(random), HasSubstr("random.width"));
  random = {};
  random.placement.max_attempts = 0;
  EXPECT_THAT(errorOf(random), HasSubstr("random.max_attempts"));

  MazeConfig maze;
  maze.braid = 1.5;
  EXPECT_THAT(errorOf(maze), HasSubstr("maze.braid"));
  maze = {};
  maze.cols = 0;
  EXPECT_THAT(errorOf(maze), HasSubstr("maze.cols"));
  maze = {};
  maze.corridor_width = 0.5;  // a 0.2 m robot with a 0.1 m margin needs 0.6 m
  EXPECT_THAT(errorOf(maze), HasSubstr("maze.corridor_width"));

  OfficeConfig office;
  office.door_width = 0.5;
  EXPECT_THAT(errorOf(office), HasSubstr("office.door_width"));
  office = {};
  office.max_rooms_per_side = 1;
  EXPECT_THAT(errorOf(office), HasSubstr("office.max_rooms_per_side"));
  office = {};
  office.min_rooms_per_side = office.max_rooms_per_side = 7;
  EXPECT_THAT(errorOf(office), HasSubstr("office.min_rooms_per_side"));
  office = {};
  office.corridor_width = 13.0;
  EXPECT_THAT(errorOf(office), HasSubstr("office.corridor_width"));

  WarehouseConfig warehouse;
  warehouse.aisle_width = 0.3;
  EXPECT_THAT(errorOf(warehouse), HasSubstr("warehouse.aisle_width"));
  warehouse = {};
  warehouse.shelf_rows = 0;
  EXPECT_THAT(errorOf(warehouse), HasSubstr("warehouse.shelf_rows"));

  CaveConfig cave;
  cave.fill = -0.1;
  EXPECT_THAT(errorOf(cave), HasSubstr("cave.fill"));
  cave = {};
  cave.birth_threshold = 10;
  EXPECT_THAT(errorOf(cave), HasSubstr("cave.birth_threshold"));
  cave = {};
  cave.placement.agent_radius = 0.0;
  EXPECT_THAT(errorOf(cave), HasSubstr("cave.agent_radius"));

  RobotSpec robot;
  robot.footprint.radius = -1.0;
  EXPECT_THAT(errorOf(CaveConfig{}, robot), HasSubstr("robot.radius"));
}

TEST(Generators, InfeasibleConfigThrowsAfterMaxAttempts) {
  CaveConfig cave;
  cave.fill = 0.9;
  cave.placement.max_attempts = 3;
  EXPECT_THAT(errorOf(cave), ::testing::HasSubstr("no draw out of 3"));
  RandomObstaclesConfig random;
  random.placement.min_start_goal_distance = 20.0;  // longer than the 10 m x 10 m diagonal
  random.placement.max_attempts = 2;
  EXPECT_THAT(errorOf(random), ::testing::HasSubstr("random: no draw"));
}
