// Unit tests of the tracker's parts: the Kalman filter against a hand computation, gating,
// confirmation and deletion, the static/dynamic classifier and the clusters against geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/mapping/tracking.hpp"
#include "hybridnav/world/lidar.hpp"
#include "test_support.hpp"

using namespace hybridnav;
using mapping::Cluster;
using mapping::ObstacleTracker;
using mapping::ReturnClass;
using mapping::Track;
using mapping::TrackerConfig;

namespace {

Cluster clusterAt(world::Vec2 p, double radius = 0.25) {
  Cluster c;
  c.center = c.centroid = p;
  c.radius = radius;
  c.points = 5;
  return c;
}

std::vector<Cluster> one(world::Vec2 p) {
  return {clusterAt(p)};
}

}  // namespace

TEST(ObstacleTracker, KalmanPredictAndUpdateMatchAHandComputation) {
  // The axes are independent; per axis the state is (p, v) with P = [[a, b], [b, c]].
  const double p0 = 0.04, v0 = 0.25, q = 4.0, dt = 0.5, r = 0.01;
  Track t;
  t.position = {1.0, -2.0};
  t.velocity = {0.8, 0.0};
  t.covariance.diagonal() << p0, p0, v0, v0;
  ObstacleTracker::predictTrack(t, dt, std::sqrt(q));
  // F P F' + Q with Q = q [[dt^4 / 4, dt^3 / 2], [dt^3 / 2, dt^2]].
  const double a = p0 + dt * dt * v0 + q * std::pow(dt, 4) / 4;
  const double b = dt * v0 + q * std::pow(dt, 3) / 2;
  const double c = v0 + q * dt * dt;
  EXPECT_NEAR(t.position.x, 1.4, 1e-12);
  EXPECT_NEAR(t.position.y, -2.0, 1e-12);
  EXPECT_NEAR(t.time, 0.5, 1e-12);
  EXPECT_NEAR(t.covariance(0, 0), a, 1e-12);
  EXPECT_NEAR(t.covariance(1, 1), a, 1e-12);
  EXPECT_NEAR(t.covariance(0, 2), b, 1e-12);
  EXPECT_NEAR(t.covariance(2, 0), b, 1e-12);
  EXPECT_NEAR(t.covariance(2, 2), c, 1e-12);
  EXPECT_NEAR(t.covariance(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(t.covariance(0, 3), 0.0, 1e-12);

  // Update with z: gain (a, b) / (a + r) per axis.
  const world::Vec2 z{1.5, -1.9};
  ObstacleTracker::correctTrack(t, z, std::sqrt(r));
  const double s = a + r, kp = a / s, kv = b / s;
  EXPECT_NEAR(t.position.x, 1.4 + kp * 0.1, 1e-12);
  EXPECT_NEAR(t.position.y, -2.0 + kp * 0.1, 1e-12);
  EXPECT_NEAR(t.velocity.x, 0.8 + kv * 0.1, 1e-12);
  EXPECT_NEAR(t.velocity.y, kv * 0.1, 1e-12);
  EXPECT_NEAR(t.covariance(0, 0), a - kp * kp * s, 1e-12);
  EXPECT_NEAR(t.covariance(0, 2), b - kp * kv * s, 1e-12);
  EXPECT_NEAR(t.covariance(2, 2), c - kv * kv * s, 1e-12);
  EXPECT_NEAR(t.covariance(0, 1), 0.0, 1e-12);
  EXPECT_TRUE(t.covariance.isApprox(t.covariance.transpose(), 1e-12));
}

TEST(ObstacleTracker, ConvergesToAConstantVelocityAndPredictsAhead) {
  ObstacleTracker tracker;
  const world::Vec2 p0{1.0, 2.0}, v{0.7, -0.4};
  for (int k = 0; k <= 40; ++k) tracker.update(0.1 * k, one(p0 + (0.1 * k) * v));
  ASSERT_EQ(tracker.confirmed().size(), 1u);
  const Track t = tracker.confirmed()[0];
  EXPECT_NEAR(t.velocity.x, v.x, 1e-3);
  EXPECT_NEAR(t.velocity.y, v.y, 1e-3);
  const std::vector<Track> ahead = tracker.predict(5.0);
  ASSERT_EQ(ahead.size(), 1u);
  EXPECT_NEAR(ahead[0].position.x, p0.x + 5.0 * v.x, 1e-3);
  EXPECT_NEAR(ahead[0].position.y, p0.y + 5.0 * v.y, 1e-3);
  EXPECT_NEAR(t.positionAt(5.0).x, ahead[0].position.x, 1e-12);
  // Uncertainty grows with the prediction time; the tracker itself is unchanged.
  EXPECT_GT(ahead[0].covariance(0, 0), 10.0 * t.covariance(0, 0));
  EXPECT_EQ(tracker.tracks()[0].time, 4.0);
  EXPECT_THROW(tracker.predict(3.0), core::InputError);
  EXPECT_THROW(tracker.update(3.9, {}), core::InputError);
}

TEST(ObstacleTracker, GatesByMahalanobisDistance) {
  TrackerConfig config;
  config.acceleration_std = 2.0;
  config.measurement_std = 0.1;
  config.initial_velocity_std = 0.1;
  config.gate = 3.0;
  ObstacleTracker tracker(config);
  tracker.update(0.0, one({0.0, 0.0}));
  ASSERT_EQ(tracker.tracks().size(), 1u);
  // After 1 s the predicted position variance is 0.01 + 0.01 + q / 4 = 1.02 (per axis) and the
  // innovation variance 1.03: the distance of an offset d is d / sqrt(1.03).
  Track predicted = tracker.tracks()[0];
  ObstacleTracker::predictTrack(predicted, 1.0, config.acceleration_std);
  EXPECT_NEAR(tracker.mahalanobis(predicted, clusterAt({1.0, 0.0})), 1.0 / std::sqrt(1.03), 1e-9);
  // Inside the gate: the same track. Outside: a new one (and the old one is missed).
  tracker.update(1.0, one({2.9, 0.0}));
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].hits, 2);
  tracker.update(1.1, one({20.0, 0.0}));
  ASSERT_EQ(tracker.tracks().size(), 1u);  // the tentative first track went at its first miss
  EXPECT_EQ(tracker.tracks()[0].id, 2u);
  EXPECT_EQ(tracker.tracks()[0].hits, 1);
}

TEST(ObstacleTracker, GreedyAssociationTakesTheClosestPairFirst) {
  ObstacleTracker tracker;
  // Two objects 0.6 m apart walking in parallel.
  for (int k = 0; k < 10; ++k)
    tracker.update(0.1 * k, std::vector{clusterAt({0.1 * k, 0.0}), clusterAt({0.1 * k, 0.6})});
  ASSERT_EQ(tracker.confirmed().size(), 2u);
  const std::uint64_t low = tracker.confirmed()[0].position.y < 0.3 ? tracker.confirmed()[0].id
                                                                    : tracker.confirmed()[1].id;
  // Clusters listed in the other order still go to the track they are nearest.
  tracker.update(1.0, std::vector{clusterAt({1.0, 0.6}), clusterAt({1.0, 0.0})});
  for (const Track& t : tracker.confirmed()) {
    EXPECT_EQ(t.position.y < 0.3, t.id == low);
    EXPECT_EQ(t.detection.value(), t.id == low ? 1u : 0u);
  }
}

TEST(ObstacleTracker, ConfirmsAfterNHitsAndDeletesAfterMMisses) {
  TrackerConfig config;
  config.confirm_hits = 4;
  config.max_misses = 3;
  config.max_coast_time = 1.0;
  ObstacleTracker tracker(config);
  double time = 0.0;
  for (int k = 0; k < 3; ++k, time += 0.1) tracker.update(time, one({1.0, 1.0}));
  EXPECT_EQ(tracker.tracks().size(), 1u);
  EXPECT_TRUE(tracker.confirmed().empty());
  tracker.update(time, one({1.0, 1.0}));
  time += 0.1;
  ASSERT_EQ(tracker.confirmed().size(), 1u);
  // Two observable misses: kept; the third deletes it.
  for (int k = 0; k < 2; ++k, time += 0.1) tracker.update(time, {});
  ASSERT_EQ(tracker.confirmed().size(), 1u);
  EXPECT_EQ(tracker.confirmed()[0].misses, 2);
  tracker.update(time, {});
  time += 0.1;
  EXPECT_TRUE(tracker.tracks().empty());

  // Unobservable (a dead sector): no misses, it coasts until max_coast_time.
  for (int k = 0; k < 4; ++k, time += 0.1) tracker.update(time, one({3.0, 1.0}));
  ASSERT_EQ(tracker.confirmed().size(), 1u);
  const double seen = time - 0.1;
  const auto hidden = [](const Track&) { return false; };
  while (time - seen <= 1.0 - 1e-9) {
    tracker.update(time, {}, hidden);
    ASSERT_EQ(tracker.confirmed().size(), 1u) << "t = " << time;
    EXPECT_EQ(tracker.confirmed()[0].misses, 0);
    time += 0.1;
  }
  tracker.update(time + 0.05, {}, hidden);
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(ObstacleTracker, RejectsBadSettings) {
  const auto bad = [](auto edit) {
    TrackerConfig c;
    edit(c);
    return c;
  };
  EXPECT_THROW(ObstacleTracker(bad([](TrackerConfig& c) { c.acceleration_std = 0; })),
               core::InputError);
  EXPECT_THROW(ObstacleTracker(bad([](TrackerConfig& c) { c.confirm_hits = 0; })),
               core::InputError);
  EXPECT_THROW(ObstacleTracker(bad([](TrackerConfig& c) { c.radius_smoothing = 1.5; })),
               core::InputError);
  try {
    ObstacleTracker(bad([](TrackerConfig& c) { c.gate = -1.0; }));
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tracker.gate"), std::string::npos) << e.what();
  }
  mapping::PerceptionConfig p;
  p.clustering.min_points = 0;
  EXPECT_THROW(p.validate(), core::InputError);
  p = {};
  p.classifier.static_tolerance = std::nan("");
  EXPECT_THROW(p.validate(), core::InputError);
}

// ---------------------------------------------------------------------------------------------

namespace {

/// A 6 m x 5 m room (5 cm cells) with a walled border and a 0.5 m pillar at (4.25, 2.75).
std::shared_ptr<world::OccupancyGrid> room() {
  auto grid = test::walledGrid(120, 100, 0.05);
  for (int j = 50; j < 60; ++j)
    for (int i = 80; i < 90; ++i) grid->set(i, j, world::CellState::Occupied);
  return grid;
}

}  // namespace

TEST(ReturnClassifier, LabelsPointsAgainstTheMap) {
  auto grid = room();
  for (int j = 20; j < 30; ++j)
    for (int i = 20; i < 30; ++i) grid->set(i, j, world::CellState::Unknown);
  const mapping::ReturnClassifier classifier(*grid, {.static_tolerance = 0.1});
  EXPECT_EQ(classifier.classifyPoint({4.0, 2.75}), ReturnClass::Static);    // pillar face
  EXPECT_EQ(classifier.classifyPoint({3.92, 2.9}), ReturnClass::Static);    // 8 cm off it
  EXPECT_EQ(classifier.classifyPoint({3.85, 2.9}), ReturnClass::Dynamic);   // 15 cm off it
  EXPECT_EQ(classifier.classifyPoint({0.05, 3.0}), ReturnClass::Static);    // the west wall
  EXPECT_EQ(classifier.classifyPoint({3.0, 2.5}), ReturnClass::Dynamic);    // open floor
  EXPECT_EQ(classifier.classifyPoint({1.25, 1.25}), ReturnClass::Dynamic);  // unknown cells
  EXPECT_EQ(classifier.classifyPoint({-0.5, 1.0}), ReturnClass::Dynamic);   // off the map
  EXPECT_EQ(classifier.classifyPoint({-0.04, 1.0}), ReturnClass::Static);   // ... by a wall
  EXPECT_EQ(classifier.classifyPoint({7.0, 1.0}), ReturnClass::Dynamic);
}

TEST(ReturnClassifier, ExactlyTheBeamsOnAPersonAreDynamic) {
  const auto grid = room();
  world::LidarSpec spec;
  spec.beams = 720;
  spec.max_range = 4.0;  // the far corners are out of range
  spec.mount = {0.1, 0.0, 0.3};
  const world::Lidar lidar(spec, grid);
  const world::Pose2D pose{1.5, 2.0, 0.2};
  const world::AgentState person{{3.0, 1.2}, {}, 0.25};
  std::vector<float> scan(720);
  lidar.scan(pose, std::span(&person, 1), scan);
  for (std::size_t k = 0; k < scan.size(); k += 97) scan[k] = 0.0f;  // a few dead beams
  std::vector<ReturnClass> classes(720);
  const mapping::ReturnClassifier classifier(*grid);
  classifier.classify(pose, spec, scan, classes);
  const world::Vec2 o = pose.transform(spec.mount.position());
  int dynamic = 0;
  for (int k = 0; k < spec.beams; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const double a = pose.theta + spec.mount.theta + spec.beamAngle(k);
    const world::Vec2 end = o + scan[kk] * world::Vec2{std::cos(a), std::sin(a)};
    const bool on_person = std::abs(world::distance(end, person.position) - 0.25) < 1e-3;
    ReturnClass expected = on_person ? ReturnClass::Dynamic : ReturnClass::Static;
    // No return: dead, or at max_range within the tolerance (where a noisy sensor reads).
    if (scan[kk] == 0.0f || scan[kk] >= spec.max_range - 0.1) expected = ReturnClass::None;
    EXPECT_EQ(classes[kk], expected) << "beam " << k << " range " << scan[kk];
    dynamic += classes[kk] == ReturnClass::Dynamic;
  }
  EXPECT_GT(dynamic, 15);
  std::vector<ReturnClass> wrong(10);
  EXPECT_THROW(classifier.classify(pose, spec, scan, wrong), core::InputError);
}

TEST(ReturnClassifier, FollowsAGrowingBelief) {
  auto grid = std::make_shared<world::OccupancyGrid>(100, 100, 0.05, world::Vec2{},
                                                     world::CellState::Unknown);
  mapping::ReturnClassifier classifier(*grid);
  EXPECT_EQ(classifier.classifyPoint({2.0, 2.0}), ReturnClass::Dynamic);
  for (int j = 38; j < 42; ++j)
    for (int i = 38; i < 42; ++i) grid->set(i, j, world::CellState::Occupied);
  classifier.updateMap(*grid, {38, 38, 41, 41});
  EXPECT_EQ(classifier.classifyPoint({2.0, 2.0}), ReturnClass::Static);
  EXPECT_EQ(classifier.classifyPoint({2.3, 2.0}), ReturnClass::Dynamic);
}

namespace {

/// The clusters of one scan of `agents` in an empty 30 m x 30 m hall (no walls in range).
std::vector<Cluster> clustersOf(const world::Pose2D& pose, const world::LidarSpec& spec,
                                std::span<const world::AgentState> agents,
                                mapping::ClusterConfig config = {}) {
  auto grid = std::make_shared<world::OccupancyGrid>(600, 600, 0.05, world::Vec2{-15.0, -15.0});
  const world::Lidar lidar(spec, grid);
  const std::vector<float> scan = lidar.scan(pose, agents);
  std::vector<ReturnClass> classes(scan.size());
  mapping::ReturnClassifier(*grid).classify(pose, spec, scan, classes);
  return mapping::clusterReturns(pose, spec, scan, classes, config);
}

}  // namespace

TEST(ClusterReturns, DiscFitPutsTheCentreBehindTheVisibleArc) {
  world::LidarSpec spec;  // 360 beams, 10 m
  double worst_center = 0.0, worst_radius = 0.0, best_centroid = 1e9;
  for (const double d : {0.6, 1.0, 2.0, 3.5, 5.0, 7.0}) {
    // The fit is exact up to the beam spacing: within 2 cm plus a quarter spacing at d.
    const double bound = 0.02 + 0.25 * d * spec.angleIncrement();
    for (const double bearing : {0.0, 0.37, 1.9, -2.6}) {
      const world::AgentState person{{d * std::cos(bearing), d * std::sin(bearing)}, {}, 0.25};
      const auto clusters = clustersOf({0.0, 0.0, 0.1}, spec, std::span(&person, 1));
      ASSERT_EQ(clusters.size(), 1u) << "d = " << d << ", bearing " << bearing;
      const Cluster& c = clusters[0];
      const double center_error = world::distance(c.center, person.position);
      EXPECT_LT(center_error, bound) << "d = " << d << ", bearing " << bearing;
      EXPECT_LT(std::abs(c.radius - 0.25), bound) << "d = " << d << ", bearing " << bearing;
      if (d <= 2.0) {
        worst_center = std::max(worst_center, center_error);
        worst_radius = std::max(worst_radius, std::abs(c.radius - 0.25));
      }
      best_centroid = std::min(best_centroid, world::distance(c.centroid, person.position));
    }
  }
  EXPECT_LT(worst_center, 0.015);
  EXPECT_LT(worst_radius, 0.015);
  EXPECT_GT(best_centroid, 0.15);  // the plain mean sits about 0.2 m short of the centre
}

TEST(ClusterReturns, GapsSplitAndTheRunWrapsPastBeamZero) {
  world::LidarSpec spec;
  spec.beams = 720;
  // Beam 0 points at -pi: a person straight behind the sensor straddles beam 0.
  const std::vector<world::AgentState> people = {
      {{-2.0, 0.0}, {}, 0.25}, {{2.0, 0.3}, {}, 0.25}, {{2.0, -0.3}, {}, 0.25}};
  auto clusters = clustersOf({}, spec, people);
  ASSERT_EQ(clusters.size(), 2u);  // the two in front touch: one cluster
  const Cluster& behind = clusters[0].center.x < 0 ? clusters[0] : clusters[1];
  EXPECT_GT(behind.first_beam, behind.last_beam);  // wraps
  EXPECT_NEAR(behind.center.x, -2.0, 0.04);
  EXPECT_NEAR(behind.center.y, 0.0, 0.04);
  // A smaller gap keeps the two in front apart (their facing points are ~0.1 m apart).
  clusters = clustersOf({}, spec, people, {.max_gap = 0.08});
  EXPECT_EQ(clusters.size(), 3u);
  // Too few points, or too wide, is no cluster.
  const world::AgentState far{{9.0, 0.0}, {}, 0.05};
  EXPECT_TRUE(clustersOf({}, spec, std::span(&far, 1)).empty());
  const world::AgentState wide{{4.0, 0.0}, {}, 1.5};
  EXPECT_TRUE(clustersOf({}, spec, std::span(&wide, 1)).empty());
  EXPECT_EQ(clustersOf({}, spec, std::span(&wide, 1), {.max_radius = 2.0}).size(), 1u);
}

TEST(Perception, KeepsMoversAndNewcomersOutOfAMapButLetsWhatStandsStillIn) {
  // A person walks through the room and a crate the map lacks stands by the pillar.
  const auto grid = room();
  world::LidarSpec spec;
  const world::Circle crate{{4.6, 1.2}, 0.2};
  const world::Lidar lidar(spec, grid, {crate});
  mapping::Perception perception(*grid);
  const world::Pose2D pose{1.0, 3.5, -0.4};
  const auto beamsOn = [&](world::Vec2 center, double radius, std::span<const float> scan) {
    std::vector<std::size_t> beams;
    for (int k = 0; k < spec.beams; ++k) {
      const double a = pose.theta + spec.beamAngle(k);
      const world::Vec2 end = pose.position() + scan[static_cast<std::size_t>(k)] *
                                                    world::Vec2{std::cos(a), std::sin(a)};
      if (std::abs(world::distance(end, center) - radius) < 1e-3)
        beams.push_back(static_cast<std::size_t>(k));
    }
    return beams;
  };
  for (int step = 0; step <= 20; ++step) {
    const double t = 0.1 * step;
    const world::AgentState person{{2.0 + 0.6 * t, 1.5}, {0.6, 0.0}, 0.25};
    const std::vector<float> scan = lidar.scan(pose, std::span(&person, 1));
    perception.update(t, pose, spec, scan);
    std::vector<float> masked = scan;
    const std::size_t zeroed = perception.maskMovingReturns(masked);
    const auto on_person = beamsOn(person.position, person.radius, scan);
    const auto on_crate = beamsOn(crate.center, crate.radius, scan);
    ASSERT_GT(on_person.size(), 5u);
    for (const std::size_t k : on_person) EXPECT_EQ(masked[k], 0.0f) << "t = " << t;
    // The crate is new at first (kept out), then a confirmed track that stands still.
    for (const std::size_t k : on_crate) EXPECT_EQ(masked[k] == 0.0f, step < 2) << "t = " << t;
    EXPECT_EQ(zeroed, on_person.size() + (step < 2 ? on_crate.size() : 0)) << "t = " << t;
  }
  ASSERT_EQ(perception.tracks().size(), 2u);
  for (const Track& t : perception.tracks()) {
    const bool is_person = t.speed() > 0.3;
    EXPECT_NEAR(t.position.x, is_person ? 3.2 : crate.center.x, 0.05);
    EXPECT_NEAR(t.radius, is_person ? 0.25 : 0.2, 0.05);
  }
  std::vector<float> wrong(10);
  EXPECT_THROW(perception.maskMovingReturns(wrong), core::InputError);
}
