#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "hybridnav/bench/plan_benchmark.hpp"
#include "hybridnav/planning/planner_registry.hpp"
#include "hybridnav/world/barn.hpp"
#include "hybridnav/world/generators.hpp"
#include "test_support.hpp"
#include "world/loader_fixtures.hpp"

using namespace hybridnav;
using planning::PlanStatus;

namespace {

/// The sample of one MovingAI map the tests run: 40 scenarios spread over all buckets.
std::optional<bench::ScenarioSet> movingAiSample(const std::string& map_rel) {
  const auto map = test::sharedData("movingai/" + map_rel);
  if (!std::filesystem::exists(map)) return std::nullopt;
  bench::MovingAiSelection sel;
  sel.limit = 40;
  return bench::loadMovingAiScenarios(map, map.string() + ".scen", sel);
}

}  // namespace

class MovingAiBenchmark : public ::testing::TestWithParam<const char*> {};

TEST_P(MovingAiBenchmark, AStarRatiosAreOneAndThetaStarNeverLonger) {
  const auto set = movingAiSample(GetParam());
  if (!set) GTEST_SKIP() << "no MovingAI data for " << GetParam();
  ASSERT_EQ(set->scenarios.size(), 40u);
  bench::PlanBenchConfig config;
  config.planners = {"astar", "thetastar"};
  config.time_limit = 10.0;
  const auto result = bench::runPlanBenchmark(*set, config);
  ASSERT_EQ(result.runs.size(), 80u);
  const std::size_t n = set->scenarios.size();
  for (std::size_t s = 0; s < n; ++s) {
    const auto& sc = set->scenarios[s];
    const auto& a = result.runs[s];
    const auto& t = result.runs[n + s];
    ASSERT_EQ(a.planner, 0u);
    ASSERT_EQ(t.planner, 1u);
    ASSERT_TRUE(a.success) << "A* on scenario " << sc.id << ": " << planning::toString(a.status);
    ASSERT_TRUE(t.success) << "Theta* on scenario " << sc.id;
    // The .scen optimal lengths: exact octile A* matches them to 1e-4.
    EXPECT_NEAR(*a.length, sc.reference_length, 1e-4) << "scenario " << sc.id;
    EXPECT_NEAR(*a.ratio, 1.0, 1e-4) << "scenario " << sc.id;
    // Any-angle paths are never longer than the octile optimum (1e-9 relative, plus the
    // file's rounding of lengths to 8 decimals), and never shorter than the straight line.
    EXPECT_LE(*t.length, (1.0 + 1e-9) * sc.reference_length + 5e-9) << "scenario " << sc.id;
    EXPECT_GE(*t.length, world::distance(sc.start.position(), sc.goal.position()) - 1e-9);
  }
  ASSERT_EQ(result.summaries.size(), 2u);
  EXPECT_DOUBLE_EQ(result.summaries[0].success_rate, 1.0);
  EXPECT_NEAR(result.summaries[0].worst_ratio, 1.0, 1e-4);
  EXPECT_LE(result.summaries[1].worst_ratio, 1.0 + 1e-8);
}

INSTANTIATE_TEST_SUITE_P(FourMaps, MovingAiBenchmark,
                         ::testing::Values("maze/maze512-1-0.map", "room/8room_000.map",
                                           "random/random512-10-0.map", "arena/arena.map"));

TEST(PlanBenchmark, SameInputSameRuns) {
  const auto set = movingAiSample("arena/arena.map");
  if (!set) GTEST_SKIP() << "no MovingAI arena data";
  bench::PlanBenchConfig config;
  config.planners = {"thetastar"};
  const auto a = bench::runPlanBenchmark(*set, config);
  const auto b = bench::runPlanBenchmark(*set, config);
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t k = 0; k < a.runs.size(); ++k) {
    EXPECT_EQ(a.runs[k].status, b.runs[k].status);
    EXPECT_EQ(a.runs[k].length, b.runs[k].length);
    EXPECT_EQ(a.runs[k].waypoints, b.runs[k].waypoints);
  }
}

TEST(PlanBenchmark, ExpectedFailuresAreStatusesAndBadConfigIsAnError) {
  // A 10 x 10 grid split by a full wall: no path across it, start inside it is occupied.
  auto grid = std::make_shared<world::OccupancyGrid>(10, 10, 1.0);
  for (int j = 0; j < 10; ++j) grid->set(5, j, world::CellState::Occupied);
  bench::ScenarioSet set;
  set.name = "wall";
  set.maps.push_back({"wall", grid, bench::pointOnGridCheck(grid)});
  set.scenarios.push_back({0, 0, -1, {1.5, 1.5, 0}, {8.5, 1.5, 0}, 7.0});
  set.scenarios.push_back({0, 1, -1, {5.5, 1.5, 0}, {1.5, 1.5, 0}, 4.0});
  set.scenarios.push_back({0, 2, -1, {1.5, 1.5, 0}, {1.5, 8.5, 0}, 7.0});
  const auto r = bench::runPlanBenchmark(set, {.planners = {"astar"}});
  EXPECT_EQ(r.runs[0].status, PlanStatus::NoPath);
  EXPECT_EQ(r.runs[1].status, PlanStatus::StartOccupied);
  EXPECT_FALSE(r.runs[0].success);
  EXPECT_FALSE(r.runs[0].length);
  EXPECT_TRUE(r.runs[2].success);
  EXPECT_NEAR(*r.runs[2].ratio, 1.0, 1e-12);
  EXPECT_NEAR(r.summaries[0].success_rate, 1.0 / 3.0, 1e-12);

  test::expectInputError([&] { bench::runPlanBenchmark(set, {.planners = {"astra"}}); },
                         {"astra", "astar", "thetastar"});
  test::expectInputError([&] { bench::runPlanBenchmark(set, {.planners = {}}); }, {"planners"});
  test::expectInputError(
      [&] {
        bench::runPlanBenchmark(set, {.planners = {"astar", "astar"}});
      },
      {"twice"});
  test::expectInputError([&] { bench::runPlanBenchmark(set, {.time_limit = 0.0}); },
                         {"time_limit"});
  // Beyond the planning limits: 9.3e9 s once made every OMPL query time out at once.
  test::expectInputError([&] { bench::runPlanBenchmark(set, {.time_limit = 9.3e9}); },
                         {"time_limit", "1000000"});
  test::expectInputError([&] { bench::runPlanBenchmark(set, {.clearance_margin = 50.0}); },
                         {"clearance_margin"});
  test::expectOneLineInputError(
      [&] {
        bench::runPlanBenchmark(set, {.planners = {"astar", "theta\nstar"}});
      },
      {"'theta\\nstar'"});
  test::expectInputError([&] { bench::loadBarnScenarios("no/such/barn", {0}, 100.0); },
                         {"radius", "10"});
  set.scenarios.clear();
  test::expectInputError([&] { bench::runPlanBenchmark(set, {}); }, {"no scenarios"});
}

// BARN test split, Jackal-sized disc: every world whose start and goal are connected for the
// radius on the rasterised grid (world::connected, an independent flood fill) gets a plan
// that the exact cylinders-and-walls sweep accepts, and no path is shorter than the
// straight start-goal line (10 m).
TEST(PlanBenchmark, BarnTestSplitAStarValidWhereConnected) {
  const auto barn = test::sharedData("barn");
  if (!std::filesystem::exists(barn / "grid_files")) GTEST_SKIP() << "no BARN data at " << barn;
  const auto worlds = bench::parseBarnWorlds("test");
  const auto set = bench::loadBarnScenarios(barn, worlds, 0.25);
  ASSERT_EQ(set.scenarios.size(), 50u);
  const auto result = bench::runPlanBenchmark(set, {.planners = {"astar"}, .time_limit = 10.0});
  int connected = 0, valid = 0;
  for (std::size_t s = 0; s < set.scenarios.size(); ++s) {
    const auto& sc = set.scenarios[s];
    const auto& run = result.runs[s];
    const auto& grid = *set.maps[sc.map].grid;
    const bool c = world::connected(grid, sc.start.position(), sc.goal.position(), 0.25);
    connected += c;
    valid += run.success;
    if (c) {
      EXPECT_TRUE(run.success) << "world " << sc.id << ": " << planning::toString(run.status);
    }
    if (run.success) {
      EXPECT_GE(*run.length, 10.0 - 1e-9) << "world " << sc.id;
      EXPECT_NEAR(*run.ratio * sc.reference_length, *run.length, 1e-9);
    }
  }
  RecordProperty("barn_test_connected", connected);
  RecordProperty("barn_test_valid_astar", valid);
  std::cout << "BARN test split, A* at radius 0.25 m: " << valid << " of 50 worlds with a valid "
            << "plan (" << connected << " connected)\n";
  EXPECT_GE(valid, connected);
}

// The sweep is not vacuous: paths planned for a much thinner robot collide for the full
// radius, and where the sweep reports a collision a dense sample finds the overlap.
TEST(PlanBenchmark, BarnSweepRejectsPathsPlannedForAThinnerRobot) {
  const auto barn = test::sharedData("barn");
  if (!std::filesystem::exists(barn / "grid_files")) GTEST_SKIP() << "no BARN data at " << barn;
  int rejected = 0, checked = 0;
  for (int index : {0, 6, 12, 18, 24, 30, 36, 42, 48, 54}) {
    const world::Scene scene = world::loadBarnScene(barn, index);
    auto planner = planning::makePlanner("astar", scene.grid);
    planning::PlanRequest thin;
    thin.robot_radius = 0.05;
    const auto plan = planner->plan(scene.start, scene.goal, thin);
    if (!plan.solved()) continue;
    ++checked;
    const auto truth = bench::truthWorld(*scene.grid, scene.shapes, 0.25, true);
    const bool ok = bench::sweptFootprintCheck(truth)(plan.path);
    // Dense samples every 1 mm: the deepest overlap of the 0.25 m disc with the true world.
    double worst = 1e9;
    for (std::size_t k = 0; k + 1 < plan.path.size(); ++k) {
      const auto a = plan.path[k].position(), b = plan.path[k + 1].position();
      const int steps = static_cast<int>(std::ceil(world::distance(a, b) / 1e-3)) + 1;
      for (int i = 0; i <= steps; ++i) {
        const world::Vec2 p = a + (static_cast<double>(i) / steps) * (b - a);
        worst = std::min(worst, truth->clearance({p.x, p.y, 0.0}) - 2e-6);
      }
    }
    if (!ok) {
      ++rejected;
      EXPECT_LT(worst, 0.0) << "world " << index;
    } else {
      EXPECT_GE(worst, -1e-6) << "world " << index;
    }
  }
  EXPECT_GE(checked, 8);
  EXPECT_GE(rejected, 3);
}
