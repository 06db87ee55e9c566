#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/planning/ompl_guidance.hpp"
#include "hybridnav/planning/ompl_planner.hpp"
#include "hybridnav/planning/planner_registry.hpp"
#include "planner_test_maps.hpp"
#include "test_support.hpp"

using namespace hybridnav;
using planning::OmplPlanner;
using planning::OmplPlannerConfig;
using planning::PlanRequest;
using planning::PlanStatus;
using world::CellState;
using world::OccupancyGrid;
using world::Pose2D;
using world::Vec2;

namespace {

/// Distance from p to the polyline, computed here independently of the library.
double distanceToPolyline(Vec2 p, const std::vector<Vec2>& line) {
  double best = std::hypot(p.x - line[0].x, p.y - line[0].y);
  for (std::size_t k = 1; k < line.size(); ++k) {
    const double ax = line[k - 1].x, ay = line[k - 1].y;
    const double dx = line[k].x - ax, dy = line[k].y - ay;
    double t = ((p.x - ax) * dx + (p.y - ay) * dy) / (dx * dx + dy * dy);
    t = std::clamp(t, 0.0, 1.0);
    best = std::min(best, std::hypot(p.x - (ax + t * dx), p.y - (ay + t * dy)));
  }
  return best;
}

PlanRequest request(double time_limit, double radius) {
  PlanRequest r;
  r.time_limit = time_limit * test::kTimeScale;
  r.robot_radius = radius;
  return r;
}

/// 4 m x 4 m, a wall at x in [1.9, 2.1] with two doors of 4 cells: a near one at y in
/// [1.9, 2.3] (on the straight line) and a far one at y in [3.4, 3.8].
OccupancyGrid twoDoorMap(bool near_door_open) {
  OccupancyGrid g = test::openMap();
  for (int j = 0; j < g.height(); ++j) {
    const bool near = j >= 19 && j < 23, far = j >= 34 && j < 38;
    if (far || (near && near_door_open)) continue;
    g.set(19, j, CellState::Occupied);
    g.set(20, j, CellState::Occupied);
  }
  return g;
}

OmplPlannerConfig guidedConfig(const std::string& planner, bool seed) {
  OmplPlannerConfig c;
  c.planner = planner;
  c.guidance.enabled = true;
  c.guidance.seed_solution = seed;
  return c;
}

}  // namespace

TEST(OmplGuidance, TubeSamplesStayInTheTubeAndCoverIt) {
  // An L through the box: (1, 1) -> (8, 1) -> (8, 6).
  const std::vector<Vec2> guide{{1, 1}, {8, 1}, {8, 6}};
  const double radius = 0.5;
  const auto samples =
      planning::sampleGuidedPositions(guide, radius, {0, 0}, {10, 10}, 1.0, 5000, 7);
  ASSERT_EQ(samples.size(), 5000u);
  int first_leg = 0, second_leg = 0;
  for (const Vec2& p : samples) {
    ASSERT_LE(distanceToPolyline(p, guide), radius + 1e-9) << p.x << ", " << p.y;
    ASSERT_TRUE(p.x >= 0 && p.x <= 10 && p.y >= 0 && p.y <= 10);
    first_leg += p.y < 1.5 && p.x < 7.5;
    second_leg += p.x > 7.5 && p.y > 1.5;
  }
  // Arc length uniform: legs of 7 and 5 m get about 7/12 and 5/12 of the samples (less the
  // corner's share); both well represented.
  EXPECT_GT(first_leg, 5000 * 0.45);
  EXPECT_GT(second_leg, 5000 * 0.30);
}

TEST(OmplGuidance, TubeIsClippedToTheMap) {
  // A guide along the map's edge: the samples beyond it are projected back inside and stay
  // within the radius of the guide.
  const std::vector<Vec2> guide{{0, 0.2}, {5, 0.2}};
  const auto samples = planning::sampleGuidedPositions(guide, 1.0, {0, 0}, {5, 5}, 1.0, 2000, 3);
  for (const Vec2& p : samples) {
    ASSERT_GE(p.y, 0.0);
    ASSERT_LE(distanceToPolyline(p, guide), 1.0 + 1e-9);
  }
}

TEST(OmplGuidance, MixedSamplerKeepsUniformSamples) {
  const std::vector<Vec2> guide{{1, 1}, {9, 1}};
  const double radius = 0.5;
  const auto samples =
      planning::sampleGuidedPositions(guide, radius, {0, 0}, {10, 10}, 0.5, 4000, 11);
  int outside = 0;
  for (const Vec2& p : samples) outside += distanceToPolyline(p, guide) > radius;
  // Half the draws are uniform over 100 m^2, of which the tube covers about 8.8 m^2: about
  // 0.5 * 0.91 = 46 % of the samples lie outside the tube.
  EXPECT_GT(outside, 4000 * 0.40);
  EXPECT_LT(outside, 4000 * 0.52);
  // Same seed, same samples.
  EXPECT_EQ(planning::sampleGuidedPositions(guide, radius, {0, 0}, {10, 10}, 0.5, 4000, 11),
            samples);
}

TEST(OmplGuidance, RegistryListsTheGuidedConfigurations) {
  const auto names = planning::plannerNames();
  for (const char* n : {"BITstar+guided", "RRTConnect+guided", "InformedRRTstar+guided",
                        "BITstar+tube", "RRTConnect", "BITstar", "thetastar"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  auto grid = std::make_shared<const OccupancyGrid>(test::openMap());
  EXPECT_EQ(planning::makePlanner("BITstar+guided", grid)->name(), "BITstar+guided");
  EXPECT_EQ(planning::makePlanner("RRTConnect+tube", grid)->name(), "RRTConnect+tube");
  EXPECT_EQ(planning::makePlanner("BITstar", grid)->name(), "BITstar");
  EXPECT_THROW(planning::makePlanner("astar+guided", grid), core::InputError);
  EXPECT_THROW(planning::makePlanner("+guided", grid), core::InputError);
  EXPECT_THROW(planning::makePlanner("BITstar+guided+guided", grid), core::InputError);
}

TEST(OmplGuidance, BadGuidanceSettingsAreRejected) {
  OmplPlannerConfig c = guidedConfig("BITstar", true);
  c.guidance.tube_fraction = 1.0;  // no uniform samples: not complete
  EXPECT_THROW(OmplPlanner(test::openMap(), c), core::InputError);
  c = guidedConfig("BITstar", true);
  c.guidance.tube_radius_cells = 0.0;
  EXPECT_THROW(OmplPlanner(test::openMap(), c), core::InputError);
}

TEST(OmplGuidance, SeededPlannerIsNoLongerThanTheGridPath) {
  // Through the near door; the grid A* path's length bounds the guided result.
  const OccupancyGrid g = twoDoorMap(true);
  const Pose2D s{0.5, 0.5, 0.0}, e{3.5, 3.0, 0.0};
  const double radius = 0.1;
  planning::GridPlanner astar(std::make_shared<const OccupancyGrid>(g));
  const auto grid_path = astar.plan(s, e, request(5.0, radius));
  ASSERT_TRUE(grid_path.solved());
  for (const char* p : {"BITstar", "RRTConnect"}) {
    OmplPlanner planner(g, guidedConfig(p, true));
    const auto r = planner.plan(s, e, request(0.5, radius));
    ASSERT_EQ(r.status, PlanStatus::Exact) << p;
    EXPECT_TRUE(planner.lastPlanStats().guided) << p;
    EXPECT_TRUE(planner.lastPlanStats().seeded) << p;
    EXPECT_LE(r.cost, grid_path.cost + 1e-9) << p;
    EXPECT_GE(test::pathClearance(g, r.path), radius - 0.006 * g.resolution()) << p;
  }
}

TEST(OmplGuidance, StillSolvesWhenTheTubeIsWrong) {
  // The guide is found with the near door open; the door is closed before planning, so the tube
  // leads into the wall and only the far door remains.
  const Pose2D s{0.5, 2.1, 0.0}, e{3.5, 2.1, 0.0};
  const double radius = 0.1;
  planning::GridPlanner astar(std::make_shared<const OccupancyGrid>(twoDoorMap(true)));
  const auto stale = astar.plan(s, e, request(5.0, radius));
  ASSERT_TRUE(stale.solved());
  std::vector<Vec2> guide;
  for (const auto& p : stale.path) guide.push_back(p.position());
  for (const Vec2& p : guide) ASSERT_LT(p.y, 3.0);  // the guide takes the near door

  const OccupancyGrid closed = twoDoorMap(false);
  auto max_y = [](const std::vector<Pose2D>& path) {
    double y = -1.0;
    for (const auto& p : path) y = std::max(y, p.y);
    return y;
  };
  for (const char* p : {"RRTConnect", "BITstar"}) {
    for (const bool seed : {true, false}) {
      OmplPlanner planner(twoDoorMap(true), guidedConfig(p, seed));
      planner.updateMap(closed);
      // A wrong tube leaves 10 % of the samples to find the far door: more work than the
      // default budget of a 0.6 s cap.
      PlanRequest far = request(5.0, radius);
      far.iterations = 40000;
      const auto r = planner.planAlong(s, e, far, guide);
      ASSERT_EQ(r.status, PlanStatus::Exact) << p << " seed " << seed;
      EXPECT_TRUE(planner.lastPlanStats().guided);
      EXPECT_FALSE(planner.lastPlanStats().seeded) << "the stale guide crosses the closed door";
      EXPECT_GE(test::pathClearance(closed, r.path), radius - 0.006 * closed.resolution()) << p;
      EXPECT_GT(max_y(r.path), 3.4) << p << ": through the far door";
      // plan() searches the grid again on the current map and seeds with the far route.
      const auto fresh = planner.plan(s, e, request(0.3, radius));
      ASSERT_EQ(fresh.status, PlanStatus::Exact) << p;
      EXPECT_EQ(planner.lastPlanStats().seeded, seed) << p;
      EXPECT_GT(max_y(fresh.path), 3.4) << p;
    }
  }
}

TEST(OmplGuidance, BadGuidesAreRejected) {
  OmplPlanner planner(test::openMap(), guidedConfig("RRTConnect", true));
  const Pose2D s{0.5, 0.5, 0.0}, e{3.5, 3.5, 0.0};
  EXPECT_THROW(planner.planAlong(s, e, request(0.2, 0.1), {}), core::InputError);
  EXPECT_THROW(planner.planAlong(s, e, request(0.2, 0.1), {{0.5, 0.5}, {NAN, 1.0}}),
               core::InputError);
}

TEST(OmplGuidance, GuidedQueriesAreReproducible) {
  const OccupancyGrid g = twoDoorMap(true);
  const Pose2D s{0.5, 0.5, 0.0}, e{3.5, 3.0, 0.0};
  OmplPlanner a(g, guidedConfig("RRTConnect", false)), b(g, guidedConfig("RRTConnect", false));
  const auto ra = a.plan(s, e, request(1.0, 0.1)), rb = b.plan(s, e, request(1.0, 0.1));
  ASSERT_TRUE(ra.solved());
  EXPECT_EQ(ra.path, rb.path);
}
