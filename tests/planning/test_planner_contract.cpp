// The contract every GlobalPlanner keeps, as a typed suite over planner factories.
//
// Contract: plan(start, goal, request) returns
// - OutOfBounds when start or goal lies outside the map;
// - StartOccupied / GoalOccupied when that pose is closer than robot_radius + clearance_margin
//   to an obstacle (or inside one);
// - NoPath when no collision-free path exists, for complete planners; sampling planners, being
//   only probabilistically complete, may report Timeout instead, never a path;
// - otherwise, when solved, a path from exactly the start to exactly the goal whose every point
//   keeps robot_radius + clearance_margin of clearance, up to the planner's stated tolerance:
//   grid planners inflate at cell centres, so their paths may come within half a cell diagonal
//   (0.71 cells) of that clearance; OmplPlanner certifies motions to within 0.005 cells.
//
// The footprint check sweeps a disc of radius robot_radius + clearance_margin - tolerance along
// every segment through world::CollisionWorld (FCL broadphase, FCL GJK narrowphase),
// independent of the planners' own clearance computations.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/planning/ompl_planner.hpp"
#include "hybridnav/world/collision.hpp"
#include "planner_test_maps.hpp"

using namespace hybridnav;
using planning::GlobalPlanner;
using planning::OmplPlanner;
using planning::OmplPlannerConfig;
using planning::PlanRequest;
using planning::PlanResult;
using planning::PlanStatus;
using planning::StateSpaceKind;
using world::OccupancyGrid;
using world::Pose2D;

namespace {

struct AStarFactory {
  static std::unique_ptr<GlobalPlanner> make(const OccupancyGrid& g) {
    return std::make_unique<planning::GridPlanner>(std::make_shared<OccupancyGrid>(g));
  }
  static constexpr bool kComplete = true;
  static constexpr double kToleranceCells = 0.7072;
  static constexpr double kTimeLimit = 5.0;
};

struct ThetaStarFactory {
  static std::unique_ptr<GlobalPlanner> make(const OccupancyGrid& g) {
    return std::make_unique<planning::GridPlanner>(
        std::make_shared<OccupancyGrid>(g),
        planning::GridPlannerConfig{.algorithm = planning::GridAlgorithm::ThetaStar});
  }
  static constexpr bool kComplete = true;
  static constexpr double kToleranceCells = 0.7072;
  static constexpr double kTimeLimit = 5.0;
};

template <typename Config>
struct OmplFactory {
  static std::unique_ptr<GlobalPlanner> make(const OccupancyGrid& g) {
    return std::make_unique<OmplPlanner>(g, Config::config());
  }
  static constexpr bool kComplete = false;
  static constexpr double kToleranceCells = 0.006;
  static constexpr double kTimeLimit = Config::kTimeLimit;
};

struct RrtConnectR2 {
  static OmplPlannerConfig config() { return {.planner = "RRTConnect"}; }
  static constexpr double kTimeLimit = 1.0;
};
struct InformedRrtStarR2 {
  static OmplPlannerConfig config() { return {.planner = "InformedRRTstar"}; }
  static constexpr double kTimeLimit = 0.5;
};
struct RrtConnectSe2 {
  static OmplPlannerConfig config() {
    // Without smoothing (whose clearance buffer hides the margin): the simplified path hugs the
    // obstacles at exactly the required clearance.
    return {.planner = "RRTConnect", .space = StateSpaceKind::SE2, .smooth = false};
  }
  static constexpr double kTimeLimit = 1.0;
};

struct BitStarGuidedR2 {
  static OmplPlannerConfig config() {
    OmplPlannerConfig c{.planner = "BITstar"};
    c.guidance.enabled = true;
    return c;
  }
  static constexpr double kTimeLimit = 0.5;
};

template <typename Factory>
class PlannerContract : public ::testing::Test {
 protected:
  PlanResult plan(const OccupancyGrid& g, Pose2D s, Pose2D e, double radius = 0.2,
                  double margin = 0.0) {
    auto planner = Factory::make(g);
    PlanRequest request;
    request.time_limit = Factory::kTimeLimit;
    request.robot_radius = radius;
    request.clearance_margin = margin;
    return planner->plan(s, e, request);
  }

  /// Solved results start and end exactly at the query and keep the clearance.
  void expectValid(const OccupancyGrid& g, const PlanResult& r, Pose2D s, Pose2D e,
                   double required) {
    ASSERT_TRUE(r.solved());
    ASSERT_GE(r.path.size(), 2u);
    EXPECT_NEAR(r.path.front().x, s.x, 1e-9);
    EXPECT_NEAR(r.path.front().y, s.y, 1e-9);
    EXPECT_NEAR(r.path.back().x, e.x, 1e-9);
    EXPECT_NEAR(r.path.back().y, e.y, 1e-9);
    EXPECT_NEAR(r.cost, planning::pathLength(r.path), 1e-9);
    // A disc shrunk by the planner's tolerance must sweep the whole path without contact.
    world::Footprint disc;
    disc.radius = required - Factory::kToleranceCells * g.resolution();
    world::CollisionConfig fcl;
    fcl.outside_is_occupied = false;
    fcl.narrowphase = world::Narrowphase::FclGjk;
    const world::CollisionWorld collision(g, {}, disc, fcl);
    for (std::size_t k = 1; k < r.path.size(); ++k) {
      const auto contact = collision.sweep(r.path[k - 1], r.path[k]);
      EXPECT_FALSE(contact.has_value()) << "segment " << k << " touches at fraction " << *contact;
      if (contact) break;
    }
  }

  void expectNotFound(const PlanResult& r) {
    EXPECT_FALSE(r.solved());
    EXPECT_TRUE(r.path.empty());
    if (Factory::kComplete)
      EXPECT_EQ(r.status, PlanStatus::NoPath);
    else
      // A sampling planner ends when its work budget is spent (timeout) or, on a slow or
      // loaded machine (a sanitizer build), at the wall-clock cap first (time_cap).
      EXPECT_TRUE(r.status == PlanStatus::NoPath || r.status == PlanStatus::Timeout ||
                  r.status == PlanStatus::TimeCap)
          << toString(r.status);
  }
};

using Factories = ::testing::Types<AStarFactory, ThetaStarFactory, OmplFactory<RrtConnectR2>,
                                   OmplFactory<InformedRrtStarR2>, OmplFactory<RrtConnectSe2>,
                                   OmplFactory<BitStarGuidedR2>>;

class FactoryNames {
 public:
  template <typename T>
  static std::string GetName(int) {
    if constexpr (std::is_same_v<T, AStarFactory>) return "AStar";
    if constexpr (std::is_same_v<T, ThetaStarFactory>) return "ThetaStar";
    if constexpr (std::is_same_v<T, OmplFactory<RrtConnectR2>>) return "RRTConnectR2";
    if constexpr (std::is_same_v<T, OmplFactory<InformedRrtStarR2>>) return "InformedRRTstarR2";
    if constexpr (std::is_same_v<T, OmplFactory<RrtConnectSe2>>) return "RRTConnectSE2";
    if constexpr (std::is_same_v<T, OmplFactory<BitStarGuidedR2>>) return "BITstarGuidedR2";
    return "Unknown";
  }
};

TYPED_TEST_SUITE(PlannerContract, Factories, FactoryNames);

/// An open map with a box over cells 10..14 x 10..14 ([1.0, 1.5]^2).
OccupancyGrid boxMap() {
  OccupancyGrid g = test::openMap();
  for (int j = 10; j < 15; ++j)
    for (int i = 10; i < 15; ++i) g.set(i, j, world::CellState::Occupied);
  return g;
}

}  // namespace

TYPED_TEST(PlannerContract, StartInOrNearAnObstacleIsStartOccupied) {
  const OccupancyGrid g = boxMap();
  const Pose2D goal{3.05, 3.05, 0.0};
  EXPECT_EQ(this->plan(g, {1.25, 1.25, 0.0}, goal).status, PlanStatus::StartOccupied);
  // Free cell, but 0.05 m from the box: inside the 0.2 m radius.
  EXPECT_EQ(this->plan(g, {0.95, 1.25, 0.0}, goal).status, PlanStatus::StartOccupied);
  // The margin counts too: 0.25 m from the box, radius 0.2 + margin 0.1.
  EXPECT_EQ(this->plan(g, {0.75, 1.25, 0.0}, goal, 0.2, 0.1).status, PlanStatus::StartOccupied);
}

TYPED_TEST(PlannerContract, GoalInOrNearAnObstacleIsGoalOccupied) {
  const OccupancyGrid g = boxMap();
  const Pose2D start{3.05, 3.05, 0.0};
  EXPECT_EQ(this->plan(g, start, {1.35, 1.15, 0.0}).status, PlanStatus::GoalOccupied);
  EXPECT_EQ(this->plan(g, start, {1.25, 1.55, 0.0}).status, PlanStatus::GoalOccupied);
}

TYPED_TEST(PlannerContract, OutsideTheMapIsOutOfBounds) {
  const OccupancyGrid g = test::openMap();
  EXPECT_EQ(this->plan(g, {-0.5, 1.0, 0.0}, {2.05, 2.05, 0.0}).status, PlanStatus::OutOfBounds);
  EXPECT_EQ(this->plan(g, {2.05, 2.05, 0.0}, {2.05, 4.5, 0.0}).status, PlanStatus::OutOfBounds);
}

TYPED_TEST(PlannerContract, WallAcrossTheMapGivesNoPath) {
  const OccupancyGrid g = test::wallMap(0);
  this->expectNotFound(this->plan(g, {0.55, 0.55, 0.0}, {3.45, 3.45, 0.0}));
}

TYPED_TEST(PlannerContract, TrivialPathInOpenSpace) {
  const OccupancyGrid g = test::openMap();
  const Pose2D s{1.05, 2.05, 0.0}, e{1.55, 2.05, 0.0};
  const PlanResult r = this->plan(g, s, e);
  EXPECT_EQ(r.status, PlanStatus::Exact);
  this->expectValid(g, r, s, e, 0.2);
  EXPECT_NEAR(r.cost, 0.5, 1e-6);
}

TYPED_TEST(PlannerContract, PassageWiderThanTheRobotIsFound) {
  // Gap of 0.5 m = 2.5 robot radii: the centre has a 0.1 m wide corridor through the wall.
  const OccupancyGrid g = test::wallMap(5);
  const Pose2D s{0.55, 0.55, 0.0}, e{3.45, 3.45, 0.0};
  const PlanResult r = this->plan(g, s, e);
  EXPECT_EQ(r.status, PlanStatus::Exact);
  this->expectValid(g, r, s, e, 0.2);
}

TYPED_TEST(PlannerContract, PassageNarrowerThanTheRobotIsNotFound) {
  // Gap of 0.3 m = 1.5 robot radii.
  const OccupancyGrid g = test::wallMap(3);
  this->expectNotFound(this->plan(g, {0.55, 0.55, 0.0}, {3.45, 3.45, 0.0}));
}

TYPED_TEST(PlannerContract, PathsKeepTheFootprintClearOfObstacles) {
  const double radius = 0.15, margin = 0.05, required = radius + margin;
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const OccupancyGrid g = test::clutteredMap(seed);
    // Queries between cell centres with some room to spare, picked with a fixed seed.
    core::Rng rng(100 + seed);
    std::vector<Pose2D> poses;
    while (poses.size() < 4) {
      const world::Vec2 c = g.cellCenter(rng.uniformInt(2, 37), rng.uniformInt(2, 37));
      const Pose2D p{c.x, c.y, 0.0};
      if (test::pathClearance(g, {p}) >= required + 0.1) poses.push_back(p);
    }
    for (std::size_t k = 0; k + 1 < poses.size(); k += 2) {
      const PlanResult r = this->plan(g, poses[k], poses[k + 1], radius, margin);
      if (!r.solved()) {
        this->expectNotFound(r);
        continue;
      }
      ++solved;
      this->expectValid(g, r, poses[k], poses[k + 1], required);
    }
  }
  EXPECT_GE(solved, 4);
}
