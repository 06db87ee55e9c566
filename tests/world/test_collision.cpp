#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/world/collision.hpp"
#include "hybridnav/world/diff_drive.hpp"

using namespace hybridnav::world;
namespace core = hybridnav::core;

namespace {

Footprint disc(double r) {
  Footprint f;
  f.kind = Footprint::Kind::Circle;
  f.radius = r;
  return f;
}

Footprint rectangle(double length, double width) {
  Footprint f;
  f.kind = Footprint::Kind::Rectangle;
  f.length = length;
  f.width = width;
  return f;
}

/// A square grid of `n` cells at `res` m/cell with column `wall_column` fully occupied.
OccupancyGrid gridWithWall(int n, double res, int wall_column) {
  OccupancyGrid g(n, n, res);
  for (int j = 0; j < n; ++j) g.set(wall_column, j, CellState::Occupied);
  return g;
}

/// A perfect maze on a (2 cells + 1) x (2 cells + 1) grid (walls one cell thick), carved by a
/// seeded depth-first search.
OccupancyGrid maze(int cells, double resolution, std::uint64_t seed) {
  const int n = 2 * cells + 1;
  OccupancyGrid g(n, n, resolution, {}, CellState::Occupied);
  core::Rng rng(seed);
  std::vector<char> seen(static_cast<std::size_t>(cells * cells), 0);
  std::vector<std::pair<int, int>> stack{{0, 0}};
  seen[0] = 1;
  g.set(1, 1, CellState::Free);
  const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
  while (!stack.empty()) {
    const auto [ci, cj] = stack.back();
    std::vector<int> options;
    for (int d = 0; d < 4; ++d) {
      const int ni = ci + di[d], nj = cj + dj[d];
      if (ni >= 0 && nj >= 0 && ni < cells && nj < cells && !seen[nj * cells + ni])
        options.push_back(d);
    }
    if (options.empty()) {
      stack.pop_back();
      continue;
    }
    const int d = options[rng.uniformIndex(options.size())];
    const int ni = ci + di[d], nj = cj + dj[d];
    seen[nj * cells + ni] = 1;
    g.set(2 * ci + 1 + di[d], 2 * cj + 1 + dj[d], CellState::Free);
    g.set(2 * ni + 1, 2 * nj + 1, CellState::Free);
    stack.push_back({ni, nj});
  }
  return g;
}

bool blocked(const OccupancyGrid& g, int i, int j, bool unknown_is_occupied) {
  const CellState s = g.at(i, j);
  return s == CellState::Occupied || (unknown_is_occupied && s == CellState::Unknown);
}

/// Every blocked cell covered exactly once, every other cell not at all.
void expectExactCover(const OccupancyGrid& g, const std::vector<CellBlock>& blocks,
                      bool unknown_is_occupied) {
  std::vector<int> cover(g.cells().size(), 0);
  std::size_t area = 0;
  for (const CellBlock& b : blocks) {
    ASSERT_GE(b.width, 1);
    ASSERT_GE(b.height, 1);
    ASSERT_TRUE(g.inBounds(b.i, b.j));
    ASSERT_TRUE(g.inBounds(b.i + b.width - 1, b.j + b.height - 1));
    area += static_cast<std::size_t>(b.width) * static_cast<std::size_t>(b.height);
    for (int j = b.j; j < b.j + b.height; ++j)
      for (int i = b.i; i < b.i + b.width; ++i) ++cover[g.index(i, j)];
  }
  std::size_t blocked_cells = 0;
  for (int j = 0; j < g.height(); ++j) {
    for (int i = 0; i < g.width(); ++i) {
      const bool b = blocked(g, i, j, unknown_is_occupied);
      blocked_cells += b;
      EXPECT_EQ(cover[g.index(i, j)], b ? 1 : 0) << "cell " << i << "," << j;
    }
  }
  EXPECT_EQ(area, blocked_cells);
}

}  // namespace

class CollisionWorldTest : public ::testing::TestWithParam<Narrowphase> {
 protected:
  CollisionConfig config() const {
    CollisionConfig c;
    c.narrowphase = GetParam();
    return c;
  }
};

INSTANTIATE_TEST_SUITE_P(Narrowphases, CollisionWorldTest,
                         ::testing::Values(Narrowphase::Planar, Narrowphase::FclGjk),
                         [](const ::testing::TestParamInfo<Narrowphase>& info) {
                           return info.param == Narrowphase::Planar ? "Planar" : "FclGjk";
                         });

TEST_P(CollisionWorldTest, CircleVersusSingleCell) {
  OccupancyGrid g(40, 40, 0.1);
  g.set(20, 20, CellState::Occupied);  // [2.0, 2.1] x [2.0, 2.1]
  const CollisionWorld world(g, {}, disc(0.2), config());
  EXPECT_EQ(world.obstacleCount(), 1u);

  const Pose2D away{2.1 + 0.2 + 1e-3, 2.05, 0.3};
  EXPECT_FALSE(world.collides(away));
  EXPECT_NEAR(world.clearance(away), 1e-3, 1e-6);

  const Pose2D touching{2.3, 2.05, 0.0};
  EXPECT_NEAR(world.clearance(touching), 0.0, 1e-6);

  const Pose2D micron_in{2.3 - 1e-6 * 10, 2.05, 0.0};
  EXPECT_TRUE(world.collides(micron_in));
  const Pose2D mm_in{2.3 - 1e-3, 2.05, 0.0};
  EXPECT_TRUE(world.collides(mm_in));
  EXPECT_NEAR(world.clearance(mm_in), -1e-3, 1e-9);

  // Diagonal of the corner (2.1, 2.1): distance to the corner minus the radius.
  const double k = 1.0 / std::sqrt(2.0);
  const Pose2D corner_away{2.1 + (0.2 + 1e-3) * k, 2.1 + (0.2 + 1e-3) * k, 0.0};
  EXPECT_FALSE(world.collides(corner_away));
  EXPECT_NEAR(world.clearance(corner_away), 1e-3, 1e-6);
  const Pose2D corner_in{2.2, 2.2, 0.0};
  EXPECT_TRUE(world.collides(corner_in));
  EXPECT_NEAR(world.clearance(corner_in), std::hypot(0.1, 0.1) - 0.2, 1e-9);
}

TEST_P(CollisionWorldTest, ClearanceToWallIsAnalytic) {
  // Wall x in [3, 3.1].
  const CollisionWorld world(gridWithWall(40, 0.1, 30), {}, disc(0.25), config());
  EXPECT_EQ(world.obstacleCount(), 1u);  // a full column merges into one block
  for (const double x : {2.0, 2.4, 2.7, 2.74}) {
    const Pose2D p{x, 2.0, 1.0};
    EXPECT_NEAR(world.clearance(p), 3.0 - x - 0.25, 1e-6) << "x = " << x;
    EXPECT_FALSE(world.collides(p));
  }
  const Pose2D beyond{3.3, 1.0, 0.0};  // right of the wall
  EXPECT_NEAR(world.clearance(beyond), 3.3 - 3.1 - 0.25, 1e-6);
  const Pose2D inside{3.05, 2.0, 0.0};  // centred in the wall: escape by r + half the wall
  EXPECT_NEAR(world.clearance(inside), -(0.25 + 0.05), 1e-9);
}

TEST_P(CollisionWorldTest, ClearanceToCircleShapes) {
  const OccupancyGrid g(100, 100, 0.1);  // free, 10 m square
  const Circle c{{5.0, 5.0}, 0.5};
  const CollisionWorld world(g, {c}, disc(0.3), config());
  EXPECT_EQ(world.obstacleCount(), 1u);
  const double a = 0.7;  // direction of approach (rad)
  for (const double d : {1.7, 0.9, 0.801}) {
    const Pose2D p{5.0 + d * std::cos(a), 5.0 + d * std::sin(a), 0.0};
    EXPECT_NEAR(world.clearance(p), d - 0.5 - 0.3, 1e-6) << "d = " << d;
    EXPECT_FALSE(world.collides(p));
  }
  const Pose2D overlap{5.0 + 0.7 * std::cos(a), 5.0 + 0.7 * std::sin(a), 0.0};
  EXPECT_TRUE(world.collides(overlap));
  EXPECT_NEAR(world.clearance(overlap), 0.7 - 0.8, 1e-9);

  // Rectangle footprint, its front face 0.2 m from the disc.
  const CollisionWorld rect_world(g, {c}, rectangle(0.6, 0.4), config());
  EXPECT_NEAR(rect_world.clearance({5.0 + 0.5 + 0.2 + 0.3, 5.0, 0.0}), 0.2, 1e-6);
  EXPECT_NEAR(rect_world.clearance({5.0, 5.0 - 0.5 - 0.1 - 0.2, 0.0}), 0.1, 1e-6);
  EXPECT_NEAR(rect_world.clearance({5.0 + 0.5 + 0.3 - 0.05, 5.0, 0.0}), -0.05, 1e-9);
}

TEST_P(CollisionWorldTest, RotatedRectangleNearWall) {
  const CollisionWorld world(gridWithWall(40, 0.1, 30), {}, rectangle(0.6, 0.4), config());
  const double yaw = 0.25 * kPi;
  const double reach = (0.3 + 0.2) / std::sqrt(2.0);  // corner's x offset at 45 degrees
  const Pose2D near{2.5, 2.0, yaw};
  EXPECT_NEAR(world.clearance(near), 3.0 - 2.5 - reach, 1e-6);
  EXPECT_FALSE(world.collides(near));
  const Pose2D into{2.7, 2.0, yaw};
  EXPECT_TRUE(world.collides(into));
  EXPECT_NEAR(world.clearance(into), 3.0 - 2.7 - reach, 1e-9);

  // A yawed Box shape and a circle footprint centred inside it, 0.3 m off its long axis.
  const Box box{{5.0, 5.0}, {1.0, 0.5}, kPi / 6.0};
  const CollisionWorld boxes(OccupancyGrid(100, 100, 0.1), {box}, disc(0.2), config());
  const Pose2D box_frame{5.0, 5.0, kPi / 6.0};
  const Vec2 inside = box_frame.transform({0.0, 0.3});
  const Pose2D p{inside.x, inside.y, 0.0};
  EXPECT_TRUE(boxes.collides(p));
  EXPECT_NEAR(boxes.clearance(p), -(0.2 + 0.2), 1e-9);
  const Vec2 outside = box_frame.transform({1.0 + 0.2 + 0.05, 0.0});
  EXPECT_NEAR(boxes.clearance({outside.x, outside.y, 0.0}), 0.05, 1e-6);
}

TEST_P(CollisionWorldTest, AgentsCollideWhereTheyAre) {
  const CollisionWorld world(OccupancyGrid(40, 40, 0.1), {}, disc(0.2), config());
  const std::vector<AgentState> agents{{{2.0, 2.0}, {1.0, 0.0}, 0.3}};
  EXPECT_TRUE(world.collides({2.4, 2.0, 0.0}, agents));
  EXPECT_NEAR(world.clearance({2.4, 2.0, 0.0}, agents), -0.1, 1e-12);
  EXPECT_FALSE(world.collides({2.4, 2.0, 0.0}));
  EXPECT_FALSE(world.collides({2.6, 2.0, 0.0}, agents));
  EXPECT_NEAR(world.clearance({2.6, 2.0, 0.0}, agents), 0.1, 1e-12);

  const CollisionWorld rect_world(OccupancyGrid(40, 40, 0.1), {}, rectangle(0.6, 0.4), config());
  const std::vector<AgentState> above{{{2.0, 2.6}, {}, 0.25}};
  EXPECT_NEAR(rect_world.clearance({2.0, 2.0, 0.5 * kPi}, above), 0.6 - 0.3 - 0.25, 1e-12);
  EXPECT_NEAR(rect_world.clearance({2.0, 2.0, 0.0}, above), 0.6 - 0.2 - 0.25, 1e-12);
}

TEST_P(CollisionWorldTest, OutsideTheGrid) {
  const OccupancyGrid g = gridWithWall(40, 0.1, 30);
  const CollisionWorld closed(g, {}, disc(0.25), config());
  CollisionConfig open_config = config();
  open_config.outside_is_occupied = false;
  const CollisionWorld open(g, {}, disc(0.25), open_config);
  const Pose2D p{0.5, 2.0, 0.0};
  EXPECT_NEAR(closed.clearance(p), 0.5 - 0.25, 1e-12);
  EXPECT_NEAR(open.clearance(p), 3.0 - 0.5 - 0.25, 1e-6);
  const Pose2D out{-1.0, 2.0, 0.0};
  EXPECT_TRUE(closed.collides(out));
  EXPECT_NEAR(closed.clearance(out), -(1.0 + 0.25), 1e-12);
  EXPECT_FALSE(open.collides(out));
}

TEST_P(CollisionWorldTest, UnknownCellsFollowTheConfig) {
  OccupancyGrid g(40, 40, 0.1);
  for (int j = 10; j < 20; ++j)
    for (int i = 10; i < 20; ++i) g.set(i, j, CellState::Unknown);  // [1, 2] x [1, 2]
  const CollisionWorld cautious(g, {}, disc(0.2), config());
  CollisionConfig optimistic_config = config();
  optimistic_config.unknown_is_occupied = false;
  const CollisionWorld optimistic(g, {}, disc(0.2), optimistic_config);
  EXPECT_EQ(cautious.obstacleCount(), 1u);
  EXPECT_EQ(optimistic.obstacleCount(), 0u);
  EXPECT_TRUE(cautious.collides({1.5, 1.5, 0.0}));
  EXPECT_FALSE(optimistic.collides({1.5, 1.5, 0.0}));
  EXPECT_NEAR(cautious.clearance({2.5, 1.5, 0.0}), 0.3, 1e-6);
}

TEST_P(CollisionWorldTest, CollidesAgreesWithClearanceSign) {
  core::Rng rng(7);
  OccupancyGrid g(60, 60, 0.1);
  for (int k = 0; k < 300; ++k)
    g.set(rng.uniformInt(0, 59), rng.uniformInt(0, 59), CellState::Occupied);
  std::vector<Shape> shapes;
  for (int k = 0; k < 10; ++k) {
    shapes.push_back(
        Circle{{rng.uniform(0.0, 6.0), rng.uniform(0.0, 6.0)}, rng.uniform(0.05, 0.3)});
    shapes.push_back(Box{{rng.uniform(0.0, 6.0), rng.uniform(0.0, 6.0)},
                         {rng.uniform(0.05, 0.3), rng.uniform(0.05, 0.3)},
                         rng.uniform(-kPi, kPi)});
  }
  for (const Footprint& f : {disc(0.2), rectangle(0.5, 0.3)}) {
    const CollisionWorld world(g, shapes, f, config());
    int checked = 0;
    for (int k = 0; k < 1000; ++k) {
      const Pose2D p{rng.uniform(-0.5, 6.5), rng.uniform(-0.5, 6.5), rng.uniform(-kPi, kPi)};
      const double c = world.clearance(p);
      if (std::abs(c) < 1e-6) continue;
      ++checked;
      EXPECT_EQ(world.collides(p), c < 0.0) << p.x << " " << p.y << " " << p.theta << " c=" << c;
    }
    EXPECT_GT(checked, 990);
  }
}

TEST_P(CollisionWorldTest, SweepCatchesOneCellWall) {
  // Wall x in [1, 1.05], crossed by one 1 m step.
  const CollisionWorld world(gridWithWall(40, 0.05, 20), {}, disc(0.1), config());
  const Pose2D a{0.3, 1.0, 0.0}, b{1.3, 1.0, 0.0};
  ASSERT_FALSE(world.collides(a));
  ASSERT_FALSE(world.collides(b));
  const std::optional<double> s = world.sweep(a, b);
  ASSERT_TRUE(s.has_value());
  const double first_contact = (1.0 - 0.1 - a.x) / (b.x - a.x);
  EXPECT_NEAR(*s, first_contact, 1e-3);
  EXPECT_LE(*s, first_contact + 1e-9);  // never past the contact

  // The same motion as a unicycle arc with w = 0.
  const std::optional<double> arc = world.sweepArc(a, {1.0, 0.0}, 1.0);
  ASSERT_TRUE(arc.has_value());
  EXPECT_NEAR(*arc, first_contact, 1e-3);
}

TEST_P(CollisionWorldTest, SweepFollowsRotation) {
  // A long thin rectangle turning in place from crosswise to lengthwise toward the wall.
  const CollisionWorld world(gridWithWall(40, 0.1, 30), {}, rectangle(0.6, 0.2), config());
  const Pose2D a{3.0 - 0.2, 2.0, 0.5 * kPi}, b{3.0 - 0.2, 2.0, 0.0};
  ASSERT_FALSE(world.collides(a));
  ASSERT_TRUE(world.collides(b));
  // x reach 0.3 cos(phi) + 0.1 sin(phi) equals the 0.2 m gap at phi = alpha + acos(0.2 / |.|).
  const double phi = std::atan2(0.1, 0.3) + std::acos(0.2 / std::hypot(0.3, 0.1));
  const double first_contact = 1.0 - phi / (0.5 * kPi);
  const std::optional<double> s = world.sweep(a, b);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(*s, first_contact, 1e-3);
  EXPECT_LE(*s, first_contact + 1e-9);
}

TEST_P(CollisionWorldTest, SweepArcHitsWallAboveTheCircle) {
  OccupancyGrid g(80, 80, 0.05);                                   // 4 m square
  for (int i = 0; i < 80; ++i) g.set(i, 50, CellState::Occupied);  // y in [2.5, 2.55]
  const CollisionWorld world(g, {}, disc(0.1), config());
  // v = 1, w = 1 from (1, 1) heading +x: the circle of radius 1 about (1, 2), y = 2 - cos t.
  const double t_contact = std::acos(-0.4);  // 2 - cos t + 0.1 = 2.5
  const double dt = 2.5;
  const std::optional<double> s = world.sweepArc({1.0, 1.0, 0.0}, {1.0, 1.0}, dt);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(*s * dt, t_contact, 1e-3);
  EXPECT_FALSE(world.sweepArc({1.0, 1.0, 0.0}, {1.0, 1.0}, 1.9).has_value());
}

TEST_P(CollisionWorldTest, SweepWithMovingAgent) {
  const CollisionWorld world(OccupancyGrid(40, 40, 0.1), {}, disc(0.2), config());
  const std::vector<AgentState> agents{{{2.0, 1.0}, {-1.0, 0.0}, 0.2}};
  const Pose2D still{1.0, 1.0, 0.0};
  const std::optional<double> s = world.sweep(still, still, agents, 1.0);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(*s, 0.6, 1e-3);  // the 0.6 m gap closes at 1 m/s
  EXPECT_FALSE(world.sweep(still, still, agents, 0.5).has_value());
  EXPECT_FALSE(world.sweep(still, still, agents).has_value());  // held still
}

TEST_P(CollisionWorldTest, SweepFreeSpaceAndStartInCollision) {
  const CollisionWorld world(gridWithWall(40, 0.05, 20), {}, rectangle(0.3, 0.2), config());
  EXPECT_FALSE(world.sweep({0.3, 0.3, 0.0}, {0.7, 1.6, 2.5}).has_value());
  EXPECT_FALSE(world.sweep({0.5, 0.5, 0.0}, {0.5, 0.5, 0.0}).has_value());
  const std::optional<double> s = world.sweep({1.0, 1.0, 0.0}, {0.3, 1.0, 0.0});
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(*s, 0.0);
}

TEST_P(CollisionWorldTest, SweepAgreesWithDenseSampling) {
  core::Rng rng(11);
  const OccupancyGrid g = maze(8, 0.3, 3);  // 17 x 17 cells of 0.3 m
  const CollisionWorld world(g, {}, rectangle(0.15, 0.08), config());
  int hits = 0, misses = 0;
  for (int k = 0; k < 300; ++k) {
    const Pose2D a{rng.uniform(0.0, 5.1), rng.uniform(0.0, 5.1), rng.uniform(-kPi, kPi)};
    if (world.collides(a)) continue;
    const Pose2D b{a.x + rng.uniform(-0.2, 0.2), a.y + rng.uniform(-0.2, 0.2),
                   rng.uniform(-kPi, kPi)};
    const std::optional<double> s = world.sweep(a, b);
    const double dtheta = wrapAngle(b.theta - a.theta);
    const double end = s.value_or(1.0);
    for (int i = 0; i <= 400; ++i) {
      const double u = end * i / 400.0;
      const Pose2D p{a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), a.theta + u * dtheta};
      ASSERT_GT(world.clearance(p), -1e-9) << "sweep missed a contact at " << u;
    }
    if (s) {
      const Pose2D p{a.x + end * (b.x - a.x), a.y + end * (b.y - a.y), a.theta + end * dtheta};
      EXPECT_LE(world.clearance(p), world.config().sweep_tolerance + 1e-12);
      ++hits;
    } else {
      ++misses;
    }
  }
  EXPECT_GT(hits, 20);
  EXPECT_GT(misses, 20) << hits << " hits";
}

TEST(CollisionWorld, PlanarAndFclNarrowphasesAgree) {
  core::Rng rng(19);
  OccupancyGrid g(50, 50, 0.1);
  for (int k = 0; k < 100; ++k)
    g.set(rng.uniformInt(0, 49), rng.uniformInt(0, 49), CellState::Occupied);
  std::vector<Shape> shapes;
  for (int k = 0; k < 8; ++k) {
    shapes.push_back(
        Circle{{rng.uniform(0.0, 5.0), rng.uniform(0.0, 5.0)}, rng.uniform(0.05, 0.3)});
    shapes.push_back(Box{{rng.uniform(0.0, 5.0), rng.uniform(0.0, 5.0)},
                         {rng.uniform(0.05, 0.3), rng.uniform(0.05, 0.3)},
                         rng.uniform(-kPi, kPi)});
  }
  CollisionConfig fcl_config;
  fcl_config.narrowphase = Narrowphase::FclGjk;
  for (const Footprint& f : {disc(0.15), rectangle(0.4, 0.25)}) {
    const CollisionWorld planar(g, shapes, f);
    const CollisionWorld fcl(g, shapes, f, fcl_config);
    int free = 0;
    for (int k = 0; k < 500; ++k) {
      const Pose2D p{rng.uniform(0.0, 5.0), rng.uniform(0.0, 5.0), rng.uniform(-kPi, kPi)};
      const double c = planar.clearance(p);
      EXPECT_NEAR(c, fcl.clearance(p), 1e-6) << p.x << " " << p.y << " " << p.theta;
      if (std::abs(c) > 1e-6) {
        EXPECT_EQ(planar.collides(p), fcl.collides(p));
      }
      free += c > 0.0;
    }
    EXPECT_GT(free, 50);
    EXPECT_LT(free, 450);
  }
}

TEST(MergeBlockedCells, MazeIsCoveredExactlyByFewBlocks) {
  const OccupancyGrid g = maze(30, 0.1, 42);  // 61 x 61
  const std::vector<CellBlock> blocks = mergeBlockedCells(g, true);
  expectExactCover(g, blocks, true);
  const std::size_t occupied = g.counts().occupied;
  // One-cell walls: a block is at most one straight stretch of wall; ask for >= 3 cells each.
  EXPECT_LT(blocks.size() * 3, occupied) << blocks.size() << " blocks for " << occupied;
  EXPECT_EQ(CollisionWorld(g, {Circle{{1.0, 1.0}, 0.1}}, disc(0.1)).obstacleCount(),
            blocks.size() + 1);
}

TEST(MergeBlockedCells, RandomCellsWithUnknown) {
  core::Rng rng(5);
  OccupancyGrid g(37, 23, 0.2);
  for (int j = 0; j < g.height(); ++j) {
    for (int i = 0; i < g.width(); ++i) {
      const double u = rng.uniform();
      g.set(i, j, u < 0.4 ? CellState::Occupied : u < 0.6 ? CellState::Unknown : CellState::Free);
    }
  }
  expectExactCover(g, mergeBlockedCells(g, true), true);
  expectExactCover(g, mergeBlockedCells(g, false), false);
  const OccupancyGrid full(9, 7, 1.0, {}, CellState::Occupied);
  EXPECT_EQ(mergeBlockedCells(full, true), (std::vector<CellBlock>{{0, 0, 9, 7}}));
  EXPECT_TRUE(mergeBlockedCells(OccupancyGrid(5, 5, 1.0), true).empty());
}

TEST(CollisionWorld, RejectsBadInput) {
  const OccupancyGrid g(10, 10, 0.1);
  CollisionConfig bad;
  bad.wall_height = 0.0;
  EXPECT_THROW(CollisionWorld(g, {}, disc(0.2), bad), core::InputError);
  bad = {};
  bad.sweep_tolerance = -1.0;
  EXPECT_THROW(CollisionWorld(g, {}, disc(0.2), bad), core::InputError);
  EXPECT_THROW(CollisionWorld(g, {}, disc(-0.2)), core::InputError);
  EXPECT_THROW(CollisionWorld(OccupancyGrid{}, {}, disc(0.2)), core::InputError);
  try {
    CollisionWorld(g, {Circle{{0.5, 0.5}, 0.1}, Circle{{0.5, 0.5}, 0.0}}, disc(0.2));
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shapes[1].radius"), std::string::npos) << e.what();
  }
  const CollisionWorld world(g, {}, disc(0.2));
  EXPECT_THROW((void)world.collides({std::nan(""), 0.5, 0.0}), core::InputError);
  EXPECT_THROW((void)world.sweep({0.5, 0.5, 0.0}, {0.5, 0.5, 0.0}, {}, -1.0), core::InputError);
}

TEST(CollisionWorld, MovedWorldStillAnswers) {
  CollisionWorld a(gridWithWall(40, 0.1, 30), {}, disc(0.25));
  CollisionWorld b(std::move(a));
  EXPECT_NEAR(b.clearance({2.0, 2.0, 0.0}), 0.75, 1e-6);
  CollisionWorld c(OccupancyGrid(5, 5, 1.0), {}, disc(0.1));
  c = std::move(b);
  EXPECT_NEAR(c.clearance({2.0, 2.0, 0.0}), 0.75, 1e-6);
  EXPECT_EQ(c.obstacleCount(), 1u);
}
