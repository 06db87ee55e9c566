#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "hybridnav/core/error.hpp"
#include "hybridnav/mapping/occupancy_map.hpp"
#include "hybridnav/planning/ompl_planner.hpp"
#include "planner_test_maps.hpp"
#include "test_support.hpp"

using namespace hybridnav;
using planning::ObjectiveKind;
using planning::OmplPlanner;
using planning::OmplPlannerConfig;
using planning::PlanRequest;
using planning::PlanResult;
using planning::PlanStatus;
using planning::StateSpaceKind;
using world::CellState;
using world::OccupancyGrid;
using world::Pose2D;

namespace {

// OmplPlanner certifies motions to within 0.005 cells; the ground truth samples every 0.002.
constexpr double kToleranceCells = 0.006;

PlanRequest request(double time_limit, double radius = 0.1, double margin = 0.0) {
  PlanRequest r;
  r.time_limit = time_limit * test::kTimeScale;
  r.robot_radius = radius;
  r.clearance_margin = margin;
  return r;
}

/// An open map with a box over [1.5, 2.5]^2.
OccupancyGrid centralBoxMap() {
  OccupancyGrid g = test::openMap();
  for (int j = 15; j < 25; ++j)
    for (int i = 15; i < 25; ++i) g.set(i, j, CellState::Occupied);
  return g;
}

void expectSolvedAndValid(const OccupancyGrid& g, const PlanResult& r, Pose2D s, Pose2D e,
                          double required, const std::string& what) {
  ASSERT_EQ(r.status, PlanStatus::Exact) << what << ": " << toString(r.status);
  ASSERT_GE(r.path.size(), 2u) << what;
  EXPECT_NEAR(r.path.front().x, s.x, 1e-9) << what;
  EXPECT_NEAR(r.path.front().y, s.y, 1e-9) << what;
  EXPECT_NEAR(r.path.back().x, e.x, 1e-9) << what;
  EXPECT_NEAR(r.path.back().y, e.y, 1e-9) << what;
  EXPECT_GE(test::pathClearance(g, r.path), required - kToleranceCells * g.resolution()) << what;
}

/// n poses drawn uniformly over the map whose exact clearance is at least `clearance`.
std::vector<Pose2D> freePoses(const OccupancyGrid& g, core::Rng& rng, std::size_t n,
                              double clearance) {
  std::vector<Pose2D> out;
  while (out.size() < n) {
    const Pose2D p{rng.uniform(0.05, 3.95), rng.uniform(0.05, 3.95), rng.uniform(-3.0, 3.0)};
    if (test::pathClearance(g, {p}) >= clearance) out.push_back(p);
  }
  return out;
}

std::string serialise(const std::vector<Pose2D>& path) {
  std::ostringstream os;
  os.precision(17);
  for (const auto& p : path) os << p.x << ' ' << p.y << ' ' << p.theta << '\n';
  return os.str();
}

/// The query the determinism tests repeat in this process and in a fresh one.
std::string deterministicQueryPath() {
  const OccupancyGrid g = test::clutteredMap(11);
  core::Rng rng(11);
  const std::vector<Pose2D> q = freePoses(g, rng, 2, 0.15);
  OmplPlanner planner(g, {.planner = "RRTConnect", .seed = 42});
  const PlanResult r = planner.plan(q[0], q[1], request(1.0));
  return std::string(toString(r.status)) + "\n" + serialise(r.path);
}

/// Largest heading change between consecutive interior vertices (rad).
double maxTurn(const std::vector<Pose2D>& path) {
  double worst = 0.0;
  for (std::size_t k = 1; k + 1 < path.size(); ++k) {
    const world::Vec2 a = path[k].position() - path[k - 1].position();
    const world::Vec2 b = path[k + 1].position() - path[k].position();
    worst = std::max(worst, std::abs(std::atan2(a.cross(b), a.dot(b))));
  }
  return worst;
}

}  // namespace

TEST(OmplPlanner, UnknownPlannerNameListsTheValidNames) {
  const OccupancyGrid g = test::openMap();
  try {
    OmplPlanner planner(g, {.planner = "RRTFast"});
    FAIL() << "no exception";
  } catch (const core::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'planner'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("RRTFast"), std::string::npos) << msg;
    for (const auto& name : OmplPlanner::plannerNames())
      EXPECT_NE(msg.find(name), std::string::npos) << name << " missing from: " << msg;
  }
}

TEST(OmplPlanner, BadConfigNamesTheField) {
  auto messageOf = [](OmplPlannerConfig c) -> std::string {
    try {
      c.validate();
    } catch (const core::InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(messageOf({.turning_radius = -1.0}).find("turning_radius"), std::string::npos);
  EXPECT_NE(messageOf({.seed = 0}).find("seed"), std::string::npos);
  EXPECT_NE(messageOf({.smooth_max_evaluations = 0}).find("smooth_max_evaluations"),
            std::string::npos);
  EXPECT_EQ(messageOf({}), "");
  const std::vector<std::string> required = {"RRTConnect",      "RRT",     "RRTstar",
                                             "InformedRRTstar", "BITstar", "PRMstar",
                                             "LazyPRMstar",     "FMT",     "KPIECE1"};
  for (const auto& name : required)
    EXPECT_NE(
        std::find(OmplPlanner::plannerNames().begin(), OmplPlanner::plannerNames().end(), name),
        OmplPlanner::plannerNames().end())
        << name;
}

TEST(OmplPlanner, EveryNamedPlannerSolvesAnEasyProblem) {
  const OccupancyGrid g = centralBoxMap();
  const Pose2D s{0.55, 0.55, 0.0}, e{3.45, 3.45, 0.0};
  for (const auto& name : OmplPlanner::plannerNames()) {
    OmplPlanner planner(g, {.planner = name});
    // A fixed work budget under a cap far above it: the result cannot depend on the load.
    PlanRequest q = request(10.0);
    q.iterations = 5000;
    const PlanResult r = planner.plan(s, e, q);
    expectSolvedAndValid(g, r, s, e, 0.1, name);
    // Around the box: never shorter than the straight line, never absurdly long.
    EXPECT_GE(r.cost, std::hypot(2.9, 2.9)) << name;
    EXPECT_LE(r.cost, 1.5 * std::hypot(2.9, 2.9)) << name;
  }
}

TEST(OmplPlanner, InformedPlannersWorkInEveryStateSpace) {
  const OccupancyGrid g = centralBoxMap();
  const Pose2D s{0.55, 0.55, 0.0}, e{3.45, 3.45, world::kPi / 2};
  for (const char* name : {"BITstar", "InformedRRTstar"})
    for (StateSpaceKind space :
         {StateSpaceKind::SE2, StateSpaceKind::Dubins, StateSpaceKind::ReedsShepp}) {
      OmplPlanner planner(g, {.planner = name, .space = space, .curve_spacing = 0.01});
      // A fixed work budget under a cap that leaves room for a busy machine.
      PlanRequest q = request(30.0);
      q.iterations = planner.name().rfind("BITstar", 0) == 0 ? 500 : 1000;
      const PlanResult r = planner.plan(s, e, q);
      expectSolvedAndValid(g, r, s, e, 0.1, planner.name());
    }
}

TEST(OmplPlanner, CurvedSpacesKeepHeadingsAndTheTurningRadius) {
  const OccupancyGrid g = centralBoxMap();
  const double rho = 0.4;
  const Pose2D s{0.55, 0.55, world::kPi}, e{3.45, 3.45, -world::kPi / 2};
  for (StateSpaceKind space : {StateSpaceKind::Dubins, StateSpaceKind::ReedsShepp}) {
    OmplPlanner planner(
        g, {.planner = "RRTConnect", .space = space, .turning_radius = rho, .curve_spacing = 0.01});
    const PlanResult r = planner.plan(s, e, request(1.0));
    expectSolvedAndValid(g, r, s, e, 0.1, planner.name());
    EXPECT_NEAR(world::wrapAngle(r.path.front().theta - s.theta), 0.0, 1e-9);
    EXPECT_NEAR(world::wrapAngle(r.path.back().theta - e.theta), 0.0, 1e-9);
    int reverse = 0;
    for (std::size_t k = 1; k < r.path.size(); ++k) {
      const world::Vec2 d = r.path[k].position() - r.path[k - 1].position();
      const double ds = d.norm();
      if (ds < 1e-9) continue;
      const double dtheta = std::abs(world::wrapAngle(r.path[k].theta - r.path[k - 1].theta));
      EXPECT_LE(dtheta / ds, 1.0 / rho * 1.02 + 1e-6) << planner.name() << " pose " << k;
      // Motion along (or, for Reeds-Shepp, against) the mean heading of the step.
      const double mid =
          r.path[k - 1].theta + 0.5 * world::wrapAngle(r.path[k].theta - r.path[k - 1].theta);
      const double along = (d.x * std::cos(mid) + d.y * std::sin(mid)) / ds;
      EXPECT_GT(std::abs(along), 0.99) << planner.name() << " pose " << k;
      if (along < 0.0) ++reverse;
    }
    if (space == StateSpaceKind::Dubins) {
      EXPECT_EQ(reverse, 0);
    }
  }
}

TEST(OmplPlanner, SmoothingNeverInvalidatesNorLengthensTheSimplifiedPath) {
  const double radius = 0.12, margin = 0.03, required = radius + margin;
  int accepted = 0, solved = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const OccupancyGrid g = test::clutteredMap(seed, 18);
    OmplPlanner planner(g, {.planner = "RRTConnect", .seed = static_cast<std::uint32_t>(seed)});
    core::Rng rng(seed);
    const std::vector<Pose2D> poses = freePoses(g, rng, 6, required + 0.02);
    for (int q = 0; q < 3; ++q) {
      const Pose2D s = poses[2 * q], e = poses[2 * q + 1];
      const PlanResult r = planner.plan(s, e, request(1.0, radius, margin));
      if (!r.solved()) continue;
      ++solved;
      const auto& st = planner.lastPlanStats();
      expectSolvedAndValid(g, r, s, e, required, "seed " + std::to_string(seed));
      EXPECT_TRUE(planner.pathValid(r.path, required));
      EXPECT_LE(st.simplified_length, st.raw_length + 1e-9);
      EXPECT_LE(r.cost,
                st.simplified_length * (1.0 + planner.config().smooth_max_length_increase) + 1e-9);
      if (st.smoothing_accepted) {
        ++accepted;
        EXPECT_NEAR(r.cost, st.smoothed_length, 1e-9);
      } else {
        EXPECT_NEAR(r.cost, st.simplified_length, 1e-9);
      }
    }
  }
  EXPECT_GE(solved, 6);
  EXPECT_GE(accepted, solved / 2);
}

TEST(OmplPlanner, SmoothingShortensARawPathAndRoundsCorners) {
  const OccupancyGrid g = centralBoxMap();
  const Pose2D s{0.55, 1.05, 0.0}, e{3.45, 2.95, 0.0};
  // Optimiser straight on the raw RRTConnect path.
  OmplPlanner raw_only(g, {.planner = "RRTConnect", .simplify = false});
  const PlanResult r = raw_only.plan(s, e, request(1.0));
  expectSolvedAndValid(g, r, s, e, 0.1, "raw + smoothing");
  const auto& st = raw_only.lastPlanStats();
  EXPECT_TRUE(st.smoothing_accepted);
  EXPECT_LT(r.cost, st.raw_length);

  // Same seed and query with and without smoothing: the same simplified path, then corners
  // spread over several vertices (one cell apart).
  OmplPlanner plain(g, {.planner = "RRTConnect", .smooth = false});
  OmplPlanner smooth(g, {.planner = "RRTConnect", .smooth_spacing_cells = 1.0});
  const PlanResult a = plain.plan(s, e, request(1.0));
  const PlanResult b = smooth.plan(s, e, request(1.0));
  ASSERT_TRUE(a.solved() && b.solved());
  EXPECT_NEAR(smooth.lastPlanStats().simplified_length, a.cost, 1e-9);
  ASSERT_TRUE(smooth.lastPlanStats().smoothing_accepted);
  ASSERT_GT(maxTurn(a.path), 0.2);
  EXPECT_LT(maxTurn(b.path), 0.5 * maxTurn(a.path));
  expectSolvedAndValid(g, b, s, e, 0.1, "simplified + smoothing");
}

TEST(OmplPlanner, SameSeedAndQueryOrderGiveTheSamePaths) {
  const OccupancyGrid g = test::clutteredMap(5);
  core::Rng rng(5);
  const std::vector<Pose2D> q = freePoses(g, rng, 4, 0.15);
  const Pose2D s1 = q[0], e1 = q[1], s2 = q[2], e2 = q[3];
  // Planners that stop at their first solution, so that the paths do not depend on timing.
  for (const char* name : {"RRTConnect", "FMT", "KPIECE1"}) {
    OmplPlanner a(g, {.planner = name, .seed = 7}), b(g, {.planner = name, .seed = 7});
    OmplPlanner other(g, {.planner = name, .seed = 8});
    // Interleaved with each other and with a differently seeded planner.
    const PlanResult a1 = a.plan(s1, e1, request(1.0));
    const double a1_raw = a.lastPlanStats().raw_length;
    const PlanResult o1 = other.plan(s1, e1, request(1.0));
    const double o1_raw = other.lastPlanStats().raw_length;
    const PlanResult b1 = b.plan(s1, e1, request(1.0));
    const PlanResult a2 = a.plan(s2, e2, request(1.0));
    const PlanResult b2 = b.plan(s2, e2, request(1.0));
    ASSERT_TRUE(a1.solved() && a2.solved() && o1.solved()) << name;
    EXPECT_EQ(serialise(a1.path), serialise(b1.path)) << name;
    EXPECT_EQ(serialise(a2.path), serialise(b2.path)) << name;
    EXPECT_NE(a1_raw, o1_raw) << name;
  }
}

TEST(OmplPlanner, SameSeedGivesTheSamePathInAFreshProcess) {
  const std::string here = deterministicQueryPath();
  const auto file = std::filesystem::temp_directory_path() /
                    ("hybridnav_ompl_path_" + std::to_string(::getpid()) + ".txt");
  if (!std::filesystem::exists("/proc/self/exe")) GTEST_SKIP() << "no /proc/self/exe";
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string cmd = "HYBRIDNAV_EMIT_OMPL_PATH='" + file.string() + "' '" + self +
                          "' --gtest_filter=OmplPlannerChild.EmitsPath > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(file);
  std::stringstream child;
  child << in.rdbuf();
  std::filesystem::remove(file);
  EXPECT_EQ(child.str(), here);
  EXPECT_EQ(here.rfind("exact", 0), 0u) << here.substr(0, 40);
}

// Run by the test above in a child process; skipped otherwise.
TEST(OmplPlannerChild, EmitsPath) {
  const char* target = std::getenv("HYBRIDNAV_EMIT_OMPL_PATH");
  if (!target) GTEST_SKIP() << "only run as the child of SameSeedGivesTheSamePathInAFreshProcess";
  std::ofstream(target) << deterministicQueryPath();
}

TEST(OmplPlanner, CancelStopsTheSearch) {
  const OccupancyGrid g = test::wallMap(3);  // no path for radius 0.2, not provable on the grid
  OmplPlanner planner(g);
  PlanRequest r = request(30.0, 0.2);
  int polls = 0;
  r.cancel = [&polls] { return ++polls > 200; };
  const PlanResult res = planner.plan({0.55, 0.55, 0.0}, {3.45, 3.45, 0.0}, r);
  EXPECT_EQ(res.status, PlanStatus::Cancelled);
  EXPECT_TRUE(res.path.empty());
  EXPECT_GT(polls, 200);
  r.cancel = [] { return true; };
  EXPECT_EQ(planner.plan({0.55, 0.55, 0.0}, {3.45, 3.45, 0.0}, r).status, PlanStatus::Cancelled);
}

TEST(OmplPlanner, ApproximatePathsOnlyWhenAllowed) {
  const OccupancyGrid g = test::wallMap(3);
  const Pose2D s{0.55, 0.55, 0.0}, e{3.45, 3.45, 0.0};
  OmplPlanner strict(g, {.planner = "RRT"});
  EXPECT_EQ(strict.plan(s, e, request(0.3, 0.2)).status, PlanStatus::Timeout);
  OmplPlanner lenient(g, {.planner = "RRT", .allow_approximate = true});
  const PlanResult r = lenient.plan(s, e, request(0.3, 0.2));
  ASSERT_EQ(r.status, PlanStatus::Approximate);
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_NEAR(r.path.front().x, s.x, 1e-9);
  EXPECT_LT(r.path.back().x, 1.9);  // still on the start side of the wall
  EXPECT_GE(test::pathClearance(g, r.path), 0.2 - kToleranceCells * g.resolution());
}

TEST(OmplPlanner, UnknownSpaceIsBlockedUnlessConfiguredFree) {
  OccupancyGrid g = test::openMap();
  for (int j = 0; j < g.height(); ++j) g.set(20, j, CellState::Unknown);
  const Pose2D s{0.55, 2.05, 0.0}, e{3.45, 2.05, 0.0};
  OmplPlanner blocked(g);
  EXPECT_EQ(blocked.plan(s, e, request(1.0)).status, PlanStatus::NoPath);
  OmplPlanner free(g, {.unknown_is_free = true});
  const PlanResult r = free.plan(s, e, request(1.0));
  EXPECT_EQ(r.status, PlanStatus::Exact);
  EXPECT_NEAR(r.cost, 2.9, 1e-6);
}

TEST(OmplPlanner, UpdateMapSeesNewObstacles) {
  OccupancyGrid g = test::openMap();
  const Pose2D s{0.55, 2.05, 0.0}, e{3.45, 2.05, 0.0};
  OmplPlanner planner(g);
  const PlanResult before = planner.plan(s, e, request(1.0));
  ASSERT_EQ(before.status, PlanStatus::Exact);
  EXPECT_NEAR(before.cost, 2.9, 1e-6);
  EXPECT_TRUE(planner.pathValid(before.path, 0.1));
  for (int j = 15; j < 25; ++j)
    for (int i = 18; i < 22; ++i) g.set(i, j, CellState::Occupied);
  planner.updateMap(g);
  EXPECT_FALSE(planner.pathValid(before.path, 0.1));
  EXPECT_EQ(planner.clearance({2.0, 2.0}), 0.0);
  const PlanResult after = planner.plan(s, e, request(1.0));
  expectSolvedAndValid(g, after, s, e, 0.1, "after update");
  EXPECT_GT(after.cost, 2.9 + 0.1);
  // A grid of another size replaces the map.
  const OccupancyGrid bigger(80, 40, 0.1);
  planner.updateMap(bigger);
  EXPECT_EQ(planner.plan(s, {7.5, 2.0, 0.0}, request(1.0)).status, PlanStatus::Exact);
}

TEST(OmplPlanner, FromOccupancyMapPlansOnItsProjection) {
  const OccupancyGrid g = test::wallMap(5);
  OmplPlanner planner = OmplPlanner::fromMap(mapping::OccupancyMap::fromGrid(g));
  const Pose2D s{0.55, 0.55, 0.0}, e{3.45, 3.45, 0.0};
  expectSolvedAndValid(g, planner.plan(s, e, request(1.0, 0.2)), s, e, 0.2, "from map");
}

TEST(OmplPlanner, ClearanceObjectiveKeepsAwayFromObstacles) {
  // Around a box: the shortest path grazes its corners, the clearance-weighted one does not.
  const OccupancyGrid g = centralBoxMap();
  const Pose2D s{0.35, 2.05, 0.0}, e{3.75, 2.05, 0.0};
  for (std::uint32_t seed = 1; seed <= 2; ++seed) {
    OmplPlanner shortest(g, {.planner = "InformedRRTstar", .seed = seed});
    OmplPlanner wide(g, {.planner = "InformedRRTstar",
                         .objective = ObjectiveKind::PathLengthClearance,
                         .clearance_weight = 0.5,
                         .seed = seed});
    const PlanResult a = shortest.plan(s, e, request(0.5, 0.0));
    const PlanResult b = wide.plan(s, e, request(0.5, 0.0));
    ASSERT_TRUE(a.solved() && b.solved());
    const double ca = test::pathClearance(g, a.path), cb = test::pathClearance(g, b.path);
    EXPECT_GT(cb, ca + 0.1) << "seed " << seed;
    EXPECT_GT(b.cost, a.cost) << "seed " << seed;
  }
}
