// The tracker on known pedestrian trajectories: agents of the world's AgentSystem (constant
// velocity, patrols with corners, social-force pedestrians) in a walled room, scanned by the
// real LiDAR, with track position and velocity errors measured against the true states.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "hybridnav/mapping/scan_repair.hpp"
#include "hybridnav/mapping/tracking.hpp"
#include "hybridnav/world/agent_system.hpp"
#include "hybridnav/world/corruption.hpp"
#include "hybridnav/world/lidar.hpp"
#include "test_support.hpp"

using namespace hybridnav;
using world::AgentKind;
using world::AgentSpec;
using world::Vec2;

namespace {

constexpr double kDt = 0.1;           // scan period (s)
constexpr double kSettle = 1.0;       // errors count from this long after a track or a turn (s)
constexpr double kMatchRadius = 0.5;  // a track this close to an agent is its track (m)

/// A 12 m x 10 m room (5 cm cells), walled, with two square pillars.
std::shared_ptr<world::OccupancyGrid> room() {
  auto grid = test::walledGrid(240, 200, 0.05);
  const auto block = [&](int i0, int j0, int size) {
    for (int j = j0; j < j0 + size; ++j)
      for (int i = i0; i < i0 + size; ++i) grid->set(i, j, world::CellState::Occupied);
  };
  block(70, 130, 12);  // 0.6 m at (3.5 .. 4.1, 6.5 .. 7.1)
  block(160, 50, 12);  // at (8.0 .. 8.6, 2.5 .. 3.1)
  return grid;
}

AgentSpec constantVelocity(Vec2 p, Vec2 v) {
  AgentSpec s;
  s.kind = AgentKind::ConstantVelocity;
  s.position = p;
  s.velocity = v;
  return s;
}

AgentSpec patrol(std::vector<Vec2> route, double speed) {
  AgentSpec s;
  s.kind = AgentKind::Patrol;
  s.position = route.front();
  s.waypoints = std::move(route);
  s.speed = speed;
  return s;
}

AgentSpec pedestrian(Vec2 p) {
  AgentSpec s;
  s.kind = AgentKind::Pedestrian;
  s.position = p;
  s.speed = 1.0;
  return s;
}

struct Scenario {
  std::vector<AgentSpec> agents;
  std::function<world::Pose2D(double)> robot;  ///< the robot pose at time t
  double duration = 20.0;                      ///< (s)
  std::uint64_t seed = 1;
  std::string corruption;  ///< a corruption spec applied to every scan ("" = clean)
};

/// Sums of squared errors.
struct Errors {
  double position = 0.0, velocity = 0.0;
  int samples = 0;
  void add(const mapping::Track& t, const world::AgentState& a) {
    position += (t.position - a.position).squaredNorm();
    velocity += (t.velocity - a.velocity).squaredNorm();
    ++samples;
  }
  double positionRmse() const { return std::sqrt(position / std::max(1, samples)); }
  double velocityRmse() const { return std::sqrt(velocity / std::max(1, samples)); }
};

struct Report {
  Errors steady;  ///< samples kSettle after the agent's last change of velocity
  Errors seen;    ///< ... of those, the ones where the track was updated (not coasting)
  Errors all;     ///< every sample of a track older than kSettle
  int visible = 0, tracked = 0;  ///< agent-scans with the agent in view, and of those tracked
  int ghosts = 0;       ///< confirmed track-scans with no agent near (coasting after a turn)
  int false_fixes = 0;  ///< ... of those, updated by a cluster: tracking something static
  int max_tracks = 0;   ///< most confirmed tracks at once
};

/// Whether at least three beams of the scan end on the agent's disc.
bool inView(const world::AgentState& a, const world::Pose2D& pose, const world::LidarSpec& spec,
            std::span<const float> scan) {
  const Vec2 o = pose.transform(spec.mount.position());
  int hits = 0;
  for (int k = 0; k < spec.beams; ++k) {
    const double angle = pose.theta + spec.mount.theta + spec.beamAngle(k);
    const Vec2 end = o + scan[static_cast<std::size_t>(k)] * Vec2{std::cos(angle), std::sin(angle)};
    hits += std::abs(world::distance(end, a.position) - a.radius) < 1e-3;
  }
  return hits >= 3;
}

Report run(const Scenario& s, mapping::PerceptionConfig config = {}) {
  const auto grid = room();
  world::AgentSystem agents(s.agents, grid);
  agents.reset(s.seed);
  world::LidarSpec spec;  // 360 beams, full circle, 10 m
  const world::Lidar lidar(spec, grid);
  mapping::Perception perception(*grid, config);
  world::Corruption corruption = world::Corruption::parse(s.corruption);
  corruption.reset(s.seed);
  std::vector<double> last_change(s.agents.size(), 0.0);
  std::vector<Vec2> last_velocity(s.agents.size());
  for (std::size_t i = 0; i < s.agents.size(); ++i) last_velocity[i] = agents.states()[i].velocity;
  std::vector<double> first_seen;  // by track id
  Report r;
  std::vector<float> scan(static_cast<std::size_t>(spec.beams));
  const int steps = static_cast<int>(std::lround(s.duration / kDt));
  for (int step = 0; step <= steps; ++step) {
    const double t = step * kDt;
    const world::Pose2D pose = s.robot(t);
    if (step > 0) {  // pedestrians keep clear of the robot
      const world::AgentState robot{s.robot(t - kDt).position(), {}, 0.2};
      agents.step(kDt, std::span(&robot, 1));
    }
    lidar.scan(pose, agents.states(), scan);
    const std::vector<float> clean = scan;
    corruption.apply(scan, spec);
    perception.update(t, pose, spec, scan);
    const std::span<const mapping::Track> tracks = perception.tracks();
    r.max_tracks = std::max(r.max_tracks, static_cast<int>(tracks.size()));
    for (const mapping::Track& tr : tracks) {
      if (first_seen.size() <= tr.id) first_seen.resize(tr.id + 1, -1.0);
      if (first_seen[tr.id] < 0.0) first_seen[tr.id] = t;
      bool near_agent = false;
      for (const world::AgentState& a : agents.states())
        near_agent = near_agent || world::distance(a.position, tr.position) < 1.5 * kMatchRadius;
      if (near_agent) continue;
      ++r.ghosts;
      r.false_fixes += tr.detection.has_value();
    }
    for (std::size_t i = 0; i < agents.states().size(); ++i) {
      const world::AgentState& a = agents.states()[i];
      if ((a.velocity - last_velocity[i]).norm() > 1e-6) last_change[i] = t;
      last_velocity[i] = a.velocity;
      const bool seen = inView(a, pose, spec, clean);
      r.visible += seen;
      const mapping::Track* best = nullptr;
      for (const mapping::Track& tr : tracks)
        if (world::distance(tr.position, a.position) < kMatchRadius &&
            (!best || world::distance(tr.position, a.position) <
                          world::distance(best->position, a.position)))
          best = &tr;
      if (!best) continue;
      r.tracked += seen;
      if (t - first_seen[best->id] < kSettle) continue;
      r.all.add(*best, a);
      if (t - last_change[i] < kSettle) continue;
      r.steady.add(*best, a);
      if (best->detection) r.seen.add(*best, a);
    }
  }
  return r;
}

void print(const char* name, const Report& r) {
  std::printf("%s:\n", name);
  if (r.steady.samples > 0)
    std::printf(
        "  steady: position RMSE %.3f m, velocity RMSE %.3f m/s over %d samples (while "
        "seen: %.3f m, %.3f m/s)\n",
        r.steady.positionRmse(), r.steady.velocityRmse(), r.steady.samples, r.seen.positionRmse(),
        r.seen.velocityRmse());
  std::printf("  all: position RMSE %.3f m, velocity RMSE %.3f m/s over %d samples\n",
              r.all.positionRmse(), r.all.velocityRmse(), r.all.samples);
  std::printf("  tracked in %.1f %% of views; track-scans away from people %d, updated there %d\n",
              100.0 * r.tracked / std::max(1, r.visible), r.ghosts, r.false_fixes);
}

world::Pose2D standing(double) {
  return {6.0, 5.0, 0.3};
}

/// Drives a 2 m circle about the room's centre at 0.4 m/s, heading along its motion.
world::Pose2D touring(double t) {
  const double a = 0.4 / 2.0 * t;
  return {6.0 + 2.0 * std::cos(a), 5.0 + 2.0 * std::sin(a), world::wrapAngle(a + world::kPi / 2)};
}

/// Drives a wide ellipse past both pillars and close to the walls, about 0.5 m/s.
world::Pose2D roaming(double t) {
  const double a = 0.5 / 4.1 * t;
  return {6.0 + 4.5 * std::cos(a), 5.0 + 3.7 * std::sin(a),
          std::atan2(3.7 * std::cos(a), -4.5 * std::sin(a))};
}

}  // namespace

TEST(TrackingScenario, ConstantVelocityPeopleFromAStandingRobot) {
  Scenario s;
  s.agents = {constantVelocity({1.0, 1.5}, {1.0, 0.0}), constantVelocity({10.5, 8.5}, {-0.8, -0.3}),
              constantVelocity({2.0, 8.0}, {0.5, -0.9})};
  s.robot = standing;
  s.duration = 30.0;  // several bounces off the walls
  const Report r = run(s);
  print("constant velocity, standing robot", r);
  EXPECT_LT(r.steady.positionRmse(), 0.1);
  EXPECT_LT(r.steady.velocityRmse(), 0.15);
  EXPECT_GT(r.steady.samples, 400);
  EXPECT_GT(r.tracked, 0.9 * r.visible);
  EXPECT_EQ(r.false_fixes, 0);
}

TEST(TrackingScenario, ConstantVelocityPeopleFromADrivingRobot) {
  Scenario s;
  s.agents = {constantVelocity({1.0, 1.5}, {1.0, 0.0}), constantVelocity({10.5, 8.5}, {-0.8, -0.3}),
              constantVelocity({2.0, 8.0}, {0.5, -0.9})};
  s.robot = touring;
  s.duration = 30.0;
  const Report r = run(s);
  print("constant velocity, driving robot", r);
  EXPECT_LT(r.steady.positionRmse(), 0.1);
  EXPECT_LT(r.steady.velocityRmse(), 0.15);
  EXPECT_GT(r.tracked, 0.9 * r.visible);
  EXPECT_EQ(r.false_fixes, 0);
}

TEST(TrackingScenario, ConstantVelocityPeopleThroughANoisyLidar) {
  Scenario s;
  s.agents = {constantVelocity({1.0, 1.5}, {1.0, 0.0}), constantVelocity({10.5, 8.5}, {-0.8, -0.3}),
              constantVelocity({2.0, 8.0}, {0.5, -0.9})};
  s.robot = touring;
  s.duration = 30.0;
  s.corruption = "noise:sigma=0.02+dropout:p=5%";
  const Report r = run(s);
  print("constant velocity, driving robot, 2 cm noise and 5 % dropout", r);
  EXPECT_LT(r.steady.positionRmse(), 0.1);
  EXPECT_LT(r.steady.velocityRmse(), 0.15);
  EXPECT_GT(r.tracked, 0.9 * r.visible);
  EXPECT_EQ(r.false_fixes, 0);
}

TEST(TrackingScenario, PatrolsWithCorners) {
  Scenario s;
  s.agents = {patrol({{1.5, 1.5}, {5.0, 1.5}, {5.0, 4.0}, {1.5, 4.0}}, 1.0),
              patrol({{6.5, 6.0}, {10.5, 6.0}, {10.5, 8.5}, {6.5, 8.5}}, 1.0),
              patrol({{10.5, 1.0}, {10.5, 4.5}}, 0.8)};
  s.robot = touring;
  s.duration = 40.0;
  const Report r = run(s);
  print("patrols, driving robot", r);
  EXPECT_LT(r.steady.positionRmse(), 0.1);
  EXPECT_LT(r.steady.velocityRmse(), 0.15);
  // Corners (a 90 degree turn at 1 m/s within one step) cost the most.
  EXPECT_LT(r.all.positionRmse(), 0.15);
  EXPECT_LT(r.all.velocityRmse(), 0.4);
  EXPECT_GT(r.tracked, 0.9 * r.visible);
  EXPECT_EQ(r.false_fixes, 0);
}

TEST(TrackingScenario, SocialForcePedestrians) {
  Scenario s;
  s.agents = {pedestrian({2.0, 2.0}), pedestrian({10.0, 8.0}), pedestrian({2.0, 8.5}),
              pedestrian({10.0, 1.5})};
  s.robot = touring;
  s.duration = 60.0;
  s.seed = 7;
  const Report r = run(s);
  print("social-force pedestrians, driving robot", r);
  EXPECT_LT(r.all.positionRmse(), 0.1);
  EXPECT_LT(r.all.velocityRmse(), 0.2);
  EXPECT_GT(r.tracked, 0.85 * r.visible);
  EXPECT_EQ(r.false_fixes, 0);
}

TEST(TrackingScenario, WallsAndPillarsAreNeverTracked) {
  // No agents: a long drive past walls, corners and pillars gives no confirmed track at all,
  // with a clean sensor and with a noisy one that also drops and spikes beams.
  for (const std::string corruption : {"", "noise:sigma=0.03+dropout:p=5%+spikes:p=1%"}) {
    Scenario s;
    s.robot = [](double t) { return t < 90.0 ? roaming(t) : touring(t); };
    s.duration = 180.0;
    s.corruption = corruption;
    const Report r = run(s);
    EXPECT_EQ(r.max_tracks, 0) << corruption;
    EXPECT_EQ(r.ghosts, 0) << corruption;
  }
}

TEST(TrackingScenario, TrackedPeopleStayVisibleInADeadSector) {
  // One person stands and one walks into a sector of the scan that goes dead for 2 s; the
  // dead beams are filled from the map and the tracks' predicted discs.
  const auto grid = room();
  world::AgentSystem agents(
      {constantVelocity({8.0, 6.5}, {0.0, 0.0}), constantVelocity({9.5, 4.0}, {-0.2, 0.8})}, grid);
  agents.reset(1);
  world::LidarSpec spec;
  const world::Lidar lidar(spec, grid);
  mapping::Perception perception(*grid);
  const world::Pose2D pose{6.0, 5.0, 0.0};
  const auto dead = [&](int k) {  // bearings 10 .. 80 degrees
    const double a = spec.beamAngle(k);
    return a >= 10.0 * world::kPi / 180.0 && a <= 80.0 * world::kPi / 180.0;
  };
  std::vector<float> clean(360), scan(360), map_only(360);
  double worst = 0.0, sum_sq = 0.0, map_error = 0.0;
  int compared = 0;
  for (int step = 0; step <= 50; ++step) {
    const double t = step * kDt;
    if (step > 0) agents.step(kDt);
    lidar.scan(pose, agents.states(), clean);
    scan = clean;
    const bool damaged = t >= 3.0 - 1e-9;
    for (int k = 0; k < spec.beams; ++k)
      if (damaged && dead(k)) scan[static_cast<std::size_t>(k)] = 0.0f;
    perception.update(t, pose, spec, scan);
    if (!damaged) continue;
    ASSERT_EQ(perception.tracks().size(), 2u) << "t = " << t;
    map_only = scan;
    mapping::fillDeadBeams(*grid, pose, spec, map_only);
    mapping::fillDeadBeams(*grid, perception.tracks(), t, pose, spec, scan);
    for (int k = 0; k < spec.beams; ++k) {
      if (!dead(k)) continue;
      const auto kk = static_cast<std::size_t>(k);
      // Beams through a person, away from its rim (where a hair of error flips hit and miss).
      const double a = spec.beamAngle(k);
      const Vec2 u{std::cos(a), std::sin(a)};
      bool through = false, rim = false;
      for (const world::AgentState& p : agents.states()) {
        const Vec2 c = p.position - pose.position();
        const double miss = u.dot(c) > 0.0 ? std::abs(u.cross(c)) : 1e9;
        through = through || miss < 0.7 * p.radius;
        rim = rim || miss < p.radius + 0.1;
      }
      if (rim && !through) continue;
      if (!through) {
        // Everything else of the sector: the map's range, as without tracks.
        EXPECT_NEAR(scan[kk], map_only[kk], 1e-6) << "t = " << t << ", beam " << k;
        continue;
      }
      const double error = std::abs(scan[kk] - clean[kk]);
      worst = std::max(worst, error);
      sum_sq += error * error;
      map_error = std::max(map_error, static_cast<double>(std::abs(map_only[kk] - clean[kk])));
      ++compared;
    }
  }
  std::printf(
      "dead sector: %d beams through people filled, range RMSE %.3f m, worst %.3f m "
      "(map alone: %.2f m off)\n",
      compared, std::sqrt(sum_sq / std::max(1, compared)), worst, map_error);
  EXPECT_GT(compared, 100);
  EXPECT_LT(worst, 0.1);
  EXPECT_LT(std::sqrt(sum_sq / compared), 0.03);
  EXPECT_GT(map_error, 1.0);  // the map alone sees the wall behind them
}
