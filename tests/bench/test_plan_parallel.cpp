// The benchmark's runs do not depend on the number of threads; registered planners run in it
// like built-in ones; its picture shows what the runs say.
#include <cairo.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <random>

#include "hybridnav/bench/plan_benchmark.hpp"
#include "hybridnav/bench/plan_plots.hpp"
#include "hybridnav/planning/planner_registry.hpp"
#include "test_support.hpp"
#include "world/loader_fixtures.hpp"

using namespace hybridnav;
using planning::PlanStatus;

namespace {

/// A 48 x 48 grid (1 m cells) with a border and 12 % random blocks, and 16 queries between
/// free cells: the same set for every call.
bench::ScenarioSet randomSet() {
  auto grid = std::make_shared<world::OccupancyGrid>(48, 48, 1.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 48; ++i)
    for (int j = 0; j < 48; ++j)
      if (i == 0 || j == 0 || i == 47 || j == 47 || u(rng) < 0.12)
        grid->set(i, j, world::CellState::Occupied);
  bench::ScenarioSet set;
  set.name = "random48";
  set.maps.push_back({"random48", grid, bench::pointOnGridCheck(grid)});
  std::uniform_int_distribution<int> cell(1, 46);
  while (set.scenarios.size() < 16) {
    const int a = cell(rng), b = cell(rng), c = cell(rng), d = cell(rng);
    if (!grid->isFree(a, b) || !grid->isFree(c, d)) continue;
    const int id = static_cast<int>(set.scenarios.size());
    set.scenarios.push_back(
        {0, id, -1, {a + 0.5, b + 0.5, 0}, {c + 0.5, d + 0.5, 0}, std::hypot(c - a, d - b)});
  }
  return set;
}

void expectSameRuns(const bench::PlanBenchResult& a, const bench::PlanBenchResult& b) {
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t k = 0; k < a.runs.size(); ++k) {
    const auto &x = a.runs[k], &y = b.runs[k];
    EXPECT_EQ(x.planner, y.planner) << k;
    EXPECT_EQ(x.scenario, y.scenario) << k;
    EXPECT_EQ(x.status, y.status) << k;
    EXPECT_EQ(x.valid, y.valid) << k;
    EXPECT_EQ(x.length, y.length) << k;  // bit for bit
    EXPECT_EQ(x.ratio, y.ratio) << k;
    EXPECT_EQ(x.waypoints, y.waypoints) << k;
  }
}

/// Straight from start to goal when no blocked cell meets the segment (sampled every 0.01
/// cells), else NoPath: a planner written outside the library.
class StraightLine final : public planning::GlobalPlanner {
 public:
  explicit StraightLine(std::shared_ptr<const world::OccupancyGrid> grid)
      : grid_(std::move(grid)) {}
  planning::PlanResult plan(const world::Pose2D& start, const world::Pose2D& goal,
                            const planning::PlanRequest&) override {
    planning::PlanResult r;
    const double d = world::distance(start.position(), goal.position());
    const int steps = std::max(1, static_cast<int>(std::ceil(d / (0.01 * grid_->resolution()))));
    for (int k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      const world::Vec2 p = start.position() + t * (goal.position() - start.position());
      const world::CellIndex c = grid_->cellAtUnchecked(p);
      if (!grid_->isFree(c.i, c.j)) return r;
    }
    r.status = PlanStatus::Exact;
    r.path = {start, goal};
    r.cost = d;
    return r;
  }
  std::string name() const override { return "straight"; }

 private:
  std::shared_ptr<const world::OccupancyGrid> grid_;
};

}  // namespace

TEST(PlanBenchmarkThreads, TwoThreadsGiveTheRowsOfOne) {
  const bench::ScenarioSet set = randomSet();
  bench::PlanBenchConfig config;
  // Grid planners run concurrently; OMPL's queries are serialised by the registry, so that
  // its process-wide seed generator gives each query the same seeds as in a serial run.
  config.planners = {"astar", "thetastar", "RRTConnect"};
  config.time_limit = 5.0 * test::kTimeScale;
  config.seed = 3;
  const auto one = bench::runPlanBenchmark(set, config);
  config.jobs = 2;
  const auto two = bench::runPlanBenchmark(set, config);
  expectSameRuns(one, two);
  // The runs are not trivially equal: A* finds every connected query at ratio >= 1.
  std::size_t solved = 0;
  for (std::size_t s = 0; s < set.scenarios.size(); ++s) solved += one.runs[s].success;
  EXPECT_GE(solved, 8u);
  // A subset of scenarios, as an MPI rank runs it, gives those scenarios' runs.
  const auto part = bench::runPlanQueries(set, config, {3, 9});
  ASSERT_EQ(part.size(), 6u);
  const std::size_t n = set.scenarios.size();
  for (std::size_t i = 0; i < part.size(); ++i) {
    const auto& full = one.runs[part[i].planner * n + part[i].scenario];
    EXPECT_EQ(part[i].scenario, i < 3 ? 3u : 9u);
    EXPECT_EQ(part[i].status, full.status);
    EXPECT_EQ(part[i].length, full.length);
  }
  // Runs gathered in another order assemble into the same result; a missing one is an error.
  std::vector<bench::PlanRun> shuffled = two.runs;
  std::reverse(shuffled.begin(), shuffled.end());
  expectSameRuns(one, bench::assemblePlanBenchmark(set, config, shuffled, 1.0));
  shuffled.pop_back();
  test::expectInputError([&] { bench::assemblePlanBenchmark(set, config, shuffled, 1.0); },
                         {"no run"});
  config.jobs = 0;
  test::expectInputError([&] { bench::runPlanBenchmark(set, config); }, {"jobs"});
}

TEST(PlanBenchmarkThreads, QuerySeedsDependOnScenarioAndBaseSeedOnly) {
  EXPECT_EQ(bench::planQuerySeed(1, 5), bench::planQuerySeed(1, 5));
  EXPECT_NE(bench::planQuerySeed(1, 5), bench::planQuerySeed(1, 6));
  EXPECT_NE(bench::planQuerySeed(1, 5), bench::planQuerySeed(2, 5));
  for (std::uint32_t s = 0; s < 50; ++s) {
    EXPECT_GE(bench::planQuerySeed(s, s), 1u);
    EXPECT_LT(bench::planQuerySeed(s, s), 2147483648u);
  }
}

TEST(PlannerRegistry, AnOutsidePlannerIsListedBuiltAndBenchmarked) {
  planning::registerPlanner(
      "straight",
      [](std::shared_ptr<const world::OccupancyGrid> grid, const planning::PlannerOptions&) {
        return std::make_unique<StraightLine>(std::move(grid));
      },
      {true, "straight line or nothing"});
  const auto names = planning::plannerNames();
  EXPECT_EQ(names.back(), "straight");
  EXPECT_EQ(names.front(), "astar");
  EXPECT_TRUE(planning::hasPlanner("straight"));
  EXPECT_EQ(planning::plannerTraits("straight").summary, "straight line or nothing");
  EXPECT_FALSE(planning::plannerTraits("RRTConnect").concurrent);
  EXPECT_TRUE(planning::plannerTraits("astar").concurrent);

  // A wall at x = 5 with a gap at y = 8: the straight line crosses the free rows only.
  auto grid = std::make_shared<world::OccupancyGrid>(10, 10, 1.0);
  for (int j = 0; j < 8; ++j) grid->set(5, j, world::CellState::Occupied);
  bench::ScenarioSet set;
  set.name = "wall";
  set.maps.push_back({"wall", grid, bench::pointOnGridCheck(grid)});
  set.scenarios.push_back({0, 0, -1, {1.5, 8.5, 0}, {8.5, 8.5, 0}, 7.0});  // through the gap
  set.scenarios.push_back({0, 1, -1, {1.5, 1.5, 0}, {8.5, 1.5, 0}, 0.0});  // into the wall
  const auto r = bench::runPlanBenchmark(set, {.planners = {"straight", "astar"}, .jobs = 2});
  ASSERT_EQ(r.runs.size(), 4u);
  EXPECT_TRUE(r.runs[0].success);
  EXPECT_NEAR(*r.runs[0].length, 7.0, 1e-12);
  EXPECT_NEAR(*r.runs[0].ratio, 1.0, 1e-12);
  EXPECT_EQ(r.runs[1].status, PlanStatus::NoPath);
  EXPECT_TRUE(r.runs[3].success);  // A* goes round through the gap
  EXPECT_GT(*r.runs[3].length, 7.0 + 2.0);
  EXPECT_EQ(r.summaries[0].planner, "straight");
  EXPECT_DOUBLE_EQ(r.summaries[0].success_rate, 0.5);

  // Replacing keeps one entry; bad registrations are errors naming the problem.
  planning::registerPlanner("straight", [](std::shared_ptr<const world::OccupancyGrid> grid,
                                           const planning::PlannerOptions&) {
    return std::make_unique<StraightLine>(std::move(grid));
  });
  EXPECT_EQ(planning::plannerNames().size(), names.size());
  test::expectInputError(
      [] { planning::registerPlanner("a,b", [](auto, const auto&) { return nullptr; }); },
      {"'a,b'"});
  test::expectInputError([] { planning::registerPlanner("x", {}); }, {"factory"});
  planning::registerPlanner(
      "null", [](auto, const auto&) { return std::unique_ptr<planning::GlobalPlanner>(); });
  test::expectInputError([&] { planning::makePlanner("null", grid); }, {"null", "nothing"});
  test::expectInputError([] { planning::makePlanner("straight", nullptr); }, {"no grid"});
  test::expectInputError([&] { planning::makePlanner("straigth", grid); },
                         {"straigth", "straight", "astar"});
}

TEST(PlanBenchmarkPicture, BoxesBarsAndStripShowTheRuns) {
  // Planner 0 solves both worlds at ratio 1; planner 1 fails both.
  bench::PlanBenchResult r;
  r.config.planners = {"good", "bad"};
  r.scenarios = {{0, 0, -1, {}, {}, 10.0}, {0, 6, -1, {}, {}, 10.0}};
  for (std::size_t p = 0; p < 2; ++p)
    for (std::size_t s = 0; s < 2; ++s) {
      bench::PlanRun run;
      run.planner = p;
      run.scenario = s;
      run.time_s = 0.01 * (1 + s + 10 * p);
      run.status = p == 0 ? PlanStatus::Exact : PlanStatus::Timeout;
      run.success = run.valid = p == 0;
      if (p == 0) run.length = 10.0, run.ratio = 1.0;
      r.runs.push_back(run);
    }
  r.summaries = bench::summarizeRuns(r.config.planners, r.runs);
  const auto path = std::filesystem::temp_directory_path() / "hybridnav_plan_picture.png";
  bench::writePlanBenchPicture(r, path, true);
  cairo_surface_t* png = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(png), bench::kPlanPictureWidth);
  EXPECT_EQ(cairo_image_surface_get_height(png),
            bench::kPlanPanelsHeight + bench::planStripHeight(2));
  const int stride = cairo_image_surface_get_stride(png);
  const unsigned char* data = cairo_image_surface_get_data(png);
  const auto pixel = [&](int x, int y) {  // ARGB32 little-endian: B, G, R, A
    const unsigned char* p = data + y * stride + 4 * x;
    return std::array<int, 3>{p[2], p[1], p[0]};
  };
  // Success bars: the third panel's plot area spans x 862..1186, y 34..310 for 0..105 %;
  // planner 0's bar (palette blue 31,120,181) is centred at x 943, planner 1 has none at 1105.
  const auto bar = pixel(943, 250);
  EXPECT_NEAR(bar[0], 31, 3);
  EXPECT_NEAR(bar[1], 120, 3);
  EXPECT_NEAR(bar[2], 181, 3);
  EXPECT_EQ(pixel(1105, 250), (std::array<int, 3>{255, 255, 255}));
  // Strip rows start at y 420, 22 px each, cells from x 110: green for good, red for bad.
  const auto good = pixel(300, 430), bad = pixel(300, 452);
  EXPECT_GT(good[1], good[0] + 50);
  EXPECT_GT(bad[0], 180);
  EXPECT_LT(bad[1], 80);
  // The ratio panel has pixels of planner 0's colour around ratio 1 and nothing else drawn in
  // planner 1's column (no successes).
  std::size_t non_background = 0;
  for (int y = 0; y < bench::kPlanPanelsHeight; ++y)
    for (int x = 0; x < 400; ++x)
      non_background += pixel(x, y) != std::array<int, 3>{255, 255, 255};
  EXPECT_GT(non_background, 1000u);
  cairo_surface_destroy(png);
  std::filesystem::remove(path);
  bench::PlanBenchResult empty;
  EXPECT_THROW(bench::writePlanBenchPicture(empty, path, false), core::InputError);
}
