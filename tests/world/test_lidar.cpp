#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/world/lidar.hpp"

using namespace hybridnav::world;
namespace core = hybridnav::core;

namespace {

constexpr double kExact = 1e-9;  // double-precision answers (castRay)
constexpr double kFloat = 1e-5;  // float scan ranges up to ~10 m
constexpr double kDeg = kPi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::shared_ptr<OccupancyGrid> makeGrid(int w, int h, double res, Vec2 origin,
                                        CellState fill = CellState::Free) {
  return std::make_shared<OccupancyGrid>(w, h, res, origin, fill);
}

void fillColumn(OccupancyGrid& g, int i, CellState s = CellState::Occupied) {
  for (int j = 0; j < g.height(); ++j) g.set(i, j, s);
}

void fillRow(OccupancyGrid& g, int j, CellState s = CellState::Occupied) {
  for (int i = 0; i < g.width(); ++i) g.set(i, j, s);
}

LidarSpec spec(int beams = 360, double fov = 2.0 * kPi, double min_range = 0.0,
               double max_range = 10.0) {
  LidarSpec s;
  s.beams = beams;
  s.fov = fov;
  s.min_range = min_range;
  s.max_range = max_range;
  return s;
}

/// Entry distance of the ray o + t d (t >= 0) into the closed rectangle [lo, hi], or inf.
double rayRect(Vec2 o, Vec2 d, Vec2 lo, Vec2 hi) {
  double t0 = 0.0, t1 = kInf;
  const double os[2] = {o.x, o.y}, ds[2] = {d.x, d.y}, los[2] = {lo.x, lo.y}, his[2] = {hi.x, hi.y};
  for (int a = 0; a < 2; ++a) {
    if (ds[a] == 0.0) {
      if (os[a] < los[a] || os[a] > his[a]) return kInf;
      continue;
    }
    double ta = (los[a] - os[a]) / ds[a], tb = (his[a] - os[a]) / ds[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 ? t0 : kInf;
}

/// Brute force: the ray against every blocking cell of the grid as an exact rectangle.
double bruteForceGrid(const OccupancyGrid& g, bool unknown_blocks, Vec2 o, double angle,
                      double max_range) {
  const Vec2 d{std::cos(angle), std::sin(angle)};
  double best = max_range;
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) {
      const CellState s = g.at(i, j);
      if (s == CellState::Free || (s == CellState::Unknown && !unknown_blocks)) continue;
      const Vec2 lo{g.origin().x + i * g.resolution(), g.origin().y + j * g.resolution()};
      best = std::min(best, rayRect(o, d, lo, lo + Vec2{g.resolution(), g.resolution()}));
    }
  return best;
}

/// Independent ray-disc answer: smallest t >= 0 with |o + t d - c| = r, 0 inside, inf if none.
double refDisc(Vec2 o, Vec2 d, Vec2 c, double r) {
  const Vec2 m = o - c;
  if (m.squaredNorm() <= r * r) return 0.0;
  const double b = m.dot(d), disc = b * b - (m.squaredNorm() - r * r);
  if (disc < 0.0) return kInf;
  const double t = -b - std::sqrt(disc);
  return t >= 0.0 ? t : kInf;
}

/// Independent ray-box answer from its four edges as segments (0 when o is inside).
double refBox(Vec2 o, Vec2 d, const Box& b) {
  const Vec2 u{std::cos(b.yaw), std::sin(b.yaw)}, v{-std::sin(b.yaw), std::cos(b.yaw)};
  const Vec2 rel = o - b.center;
  if (std::abs(rel.dot(u)) <= b.half_extents.x && std::abs(rel.dot(v)) <= b.half_extents.y)
    return 0.0;
  const Vec2 corners[4] = {b.center + b.half_extents.x * u + b.half_extents.y * v,
                           b.center - b.half_extents.x * u + b.half_extents.y * v,
                           b.center - b.half_extents.x * u - b.half_extents.y * v,
                           b.center + b.half_extents.x * u - b.half_extents.y * v};
  double best = kInf;
  for (int k = 0; k < 4; ++k) {
    const Vec2 p = corners[k], e = corners[(k + 1) % 4] - p;
    const double den = d.cross(e);
    if (den == 0.0) continue;
    const double t = (p - o).cross(e) / den, s = (p - o).cross(d) / den;
    if (t >= 0.0 && s >= 0.0 && s <= 1.0) best = std::min(best, t);
  }
  return best;
}

}  // namespace

TEST(Lidar, PerpendicularWallReadsDistanceToCellBoundary) {
  auto g = makeGrid(100, 200, 0.05, {-1.3, 0.7});
  fillColumn(*g, 70);
  const Lidar lidar(spec(), g);
  const Vec2 o{-1.3 + 1.234, 0.7 + 5.0};
  const double wall_x = -1.3 + 70 * 0.05;
  EXPECT_NEAR(lidar.castRay(o, 0.0), wall_x - o.x, kExact);
  // Beam 180 of a 360-beam full circle looks straight ahead; beam 0 looks back, off the map.
  const std::vector<float> r = lidar.scan({o.x, o.y, 0.0});
  ASSERT_EQ(r.size(), 360u);
  EXPECT_NEAR(r[180], wall_x - o.x, kFloat);
  EXPECT_NEAR(r[0], 10.0, kFloat);
}

TEST(Lidar, LongEmptyStretchesAreCrossedExactly) {
  // 588 free cells, more than one empty-space leap covers, before a wall at x = 11.8.
  auto g = makeGrid(600, 60, 0.02, {0.0, 0.0});
  fillColumn(*g, 590);
  const Lidar lidar(spec(360, 2.0 * kPi, 0.0, 20.0), g);
  const Vec2 o{0.0417, 0.5913};
  EXPECT_NEAR(lidar.castRay(o, 0.0), 11.8 - o.x, kExact);
  EXPECT_NEAR(lidar.castRay(o, 0.04), (11.8 - o.x) / std::cos(0.04), kExact);
  EXPECT_NEAR(lidar.castRay(o, -0.04), (11.8 - o.x) / std::cos(0.04), kExact);
}

TEST(Lidar, ObliqueBeamsOnWallReadDistanceAlongBeam) {
  auto g = makeGrid(100, 200, 0.05, {-1.3, 0.7});
  fillColumn(*g, 70);
  const Lidar lidar(spec(), g);
  const Vec2 o{-1.3 + 1.234, 0.7 + 5.0};
  const double dx = -1.3 + 70 * 0.05 - o.x;
  for (double deg : {-60.0, -50.0, -30.0, -10.0, 5.0, 10.0, 30.0, 50.0, 60.0}) {
    const double a = deg * kDeg;
    EXPECT_NEAR(lidar.castRay(o, a), dx / std::cos(a), kExact) << deg << " deg";
  }
}

TEST(Lidar, CircleShapeIsExact) {
  auto g = makeGrid(200, 200, 0.05, {0.0, 0.0});
  const Vec2 o{2.0, 5.0};
  const double dist = 3.0, radius = 0.5;
  const Lidar lidar(spec(), g, {Circle{{o.x + dist, o.y}, radius}});
  EXPECT_NEAR(lidar.castRay(o, 0.0), dist - radius, kExact);
  for (double deg : {-8.0, -3.0, 5.0, 9.0}) {
    const double a = deg * kDeg, h = dist * std::sin(a);
    EXPECT_NEAR(lidar.castRay(o, a), dist * std::cos(a) - std::sqrt(radius * radius - h * h),
                kExact)
        << deg << " deg";
  }
  EXPECT_DOUBLE_EQ(lidar.castRay(o, 12.0 * kDeg), 10.0);  // passes the circle (h > radius)
  EXPECT_DOUBLE_EQ(lidar.castRay(o, kPi), 10.0);          // looks away
}

TEST(Lidar, RotatedBoxIsExact) {
  auto g = makeGrid(200, 200, 0.05, {0.0, 0.0});
  const Vec2 c{6.0, 5.0};
  const double a = 0.4;
  // A square turned 45 deg is a diamond: a ray along +x at height h enters at x = -a sqrt2 + |h|.
  const Lidar diamond(spec(), g, {Box{c, {a, a}, kPi / 4}});
  for (double h : {0.0, 0.2, -0.3}) {
    EXPECT_NEAR(diamond.castRay({c.x - 5.0, c.y + h}, 0.0), 5.0 - a * std::sqrt(2.0) + std::abs(h),
                kExact)
        << "h = " << h;
  }
  // A long box at 30 deg, approached along its own axes.
  const double yaw = 30.0 * kDeg;
  const Vec2 u{std::cos(yaw), std::sin(yaw)}, v{-std::sin(yaw), std::cos(yaw)};
  const Lidar box(spec(), g, {Box{c, {1.0, 0.25}, yaw}});
  EXPECT_NEAR(box.castRay(c + 3.0 * v, yaw - kPi / 2), 2.75, kExact);
  EXPECT_NEAR(box.castRay(c + 3.0 * v + 0.5 * u, yaw - kPi / 2), 2.75, kExact);
  EXPECT_NEAR(box.castRay(c + 4.0 * u, yaw + kPi), 3.0, kExact);
  EXPECT_DOUBLE_EQ(box.castRay(c + 3.0 * v + 1.2 * u, yaw - kPi / 2), 10.0);  // beside the end
}

TEST(Lidar, CornerBeamsHitTheNearerWall) {
  auto g = makeGrid(100, 100, 0.05, {0.5, -0.5});
  fillColumn(*g, 60);
  fillRow(*g, 60);
  const Lidar lidar(spec(), g);
  const Vec2 o{0.5 + 1.01, -0.5 + 1.73};
  const double wx = 0.5 + 60 * 0.05 - o.x, wy = -0.5 + 60 * 0.05 - o.y;
  for (int k = 1; k < 30; ++k) {
    const double a = k * 3.0 * kDeg;
    EXPECT_NEAR(lidar.castRay(o, a), std::min(wx / std::cos(a), wy / std::sin(a)), kExact)
        << a / kDeg << " deg";
  }
  const double just_above_corner = std::atan2(wy, wx) + 1e-6;
  EXPECT_NEAR(lidar.castRay(o, just_above_corner), wy / std::sin(just_above_corner), kExact);
}

TEST(Lidar, EmptyMapReadsMaxRange) {
  auto g = makeGrid(400, 400, 0.05, {-10.0, -10.0});
  const Lidar lidar(spec(), g);
  for (float r : lidar.scan({0.0, 0.0, 0.3})) EXPECT_FLOAT_EQ(r, 10.0f);
  auto unknown = makeGrid(400, 400, 0.05, {-10.0, -10.0}, CellState::Unknown);
  const Lidar see_through(spec(), unknown, {}, /*unknown_blocks=*/false);
  for (float r : see_through.scan({0.0, 0.0, 0.3})) EXPECT_FLOAT_EQ(r, 10.0f);
}

TEST(Lidar, RaysLeavingTheGridReadMaxRangeUnlessSomethingIsHit) {
  auto g = makeGrid(20, 20, 0.1, {0.0, 0.0});
  g->set(15, 10, CellState::Occupied);
  const Lidar lidar(spec(72, 2.0 * kPi, 0.0, 5.0), g, {Circle{{1.0, 4.0}, 0.5}});
  const Vec2 o{1.02, 0.53};
  EXPECT_DOUBLE_EQ(lidar.castRay(o, kPi), 5.0);
  EXPECT_DOUBLE_EQ(lidar.castRay(o, -kPi / 2), 5.0);
  EXPECT_DOUBLE_EQ(lidar.castRay(o, 0.0), 5.0);
  EXPECT_NEAR(lidar.castRay(o, kPi / 2), 4.0 - std::sqrt(0.25 - 0.02 * 0.02) - o.y,
              kExact);  // a shape beyond the map
  // From outside the grid: the occupied cell (15, 10) is still seen, the map edge is not.
  EXPECT_NEAR(lidar.castRay({-2.0, 1.05}, 0.0), 1.5 + 2.0, kExact);
  EXPECT_DOUBLE_EQ(lidar.castRay({-2.0, 1.25}, 0.0), 5.0);
  EXPECT_DOUBLE_EQ(lidar.castRay({-2.0, 1.05}, kPi), 5.0);
}

TEST(Lidar, CloseReturnsAreClampedToMinRange) {
  auto g = makeGrid(100, 100, 0.05, {0.0, 0.0});
  fillColumn(*g, 50);
  const std::vector<AgentState> agent{{{4.0, 4.0}, {}, 0.3}};
  const Lidar lidar(spec(36, 2.0 * kPi, 0.1, 4.0), g, {Circle{{1.0, 1.0}, 0.2}});
  EXPECT_DOUBLE_EQ(lidar.castRay({2.47, 2.0}, 0.0), 0.1);  // wall 0.03 m ahead
  EXPECT_NEAR(lidar.castRay({2.3, 2.0}, 0.0), 0.2, kExact);
  // A sensor on the wall's left boundary is in the wall's cell, as OccupancyGrid::cellAt says.
  ASSERT_EQ(g->cellAt({2.5, 2.0})->i, 50);
  EXPECT_DOUBLE_EQ(lidar.castRay({2.5, 2.0}, kPi), 0.1);
  // A sensor inside a blocking cell, a shape or an agent hits at 0 on every beam: min_range.
  for (const Pose2D p : {Pose2D{2.52, 2.0, 0.0}, Pose2D{1.05, 1.0, 1.0}, Pose2D{4.1, 3.9, 2.0}})
    for (float r : lidar.scan(p, agent)) EXPECT_FLOAT_EQ(r, 0.1f);
}

TEST(Lidar, MountOffsetMovesAndTurnsTheSensor) {
  auto g = makeGrid(200, 200, 0.05, {0.0, 0.0});
  fillColumn(*g, 120);  // x = 6
  fillRow(*g, 140);     // y = 7
  LidarSpec s = spec(4);
  s.mount = {0.3, -0.2, kPi / 2};
  const Lidar lidar(s, g);
  // Robot heading +x: the sensor at (2.3, 2.8) faces +y; beams at -pi, -pi/2, 0, pi/2.
  std::vector<float> r = lidar.scan({2.0, 3.0, 0.0});
  EXPECT_NEAR(r[1], 6.0 - 2.3, kFloat);
  EXPECT_NEAR(r[2], 7.0 - 2.8, kFloat);
  EXPECT_NEAR(r[3], 10.0, kFloat);  // -x: leaves the map
  // Robot heading +y: the mount turns with it, the sensor sits at (2.2, 3.3) facing -x.
  r = lidar.scan({2.0, 3.0, kPi / 2});
  EXPECT_NEAR(r[0], 6.0 - 2.2, kFloat);
  EXPECT_NEAR(r[1], 7.0 - 3.3, kFloat);
  EXPECT_NEAR(r[2], 10.0, kFloat);
}

/// Expected range from p along angle a inside the closed room [lo, hi].
double roomRange(Vec2 p, double a, Vec2 lo, Vec2 hi) {
  const double c = std::cos(a), s = std::sin(a);
  double t = kInf;
  if (c > 0) t = std::min(t, (hi.x - p.x) / c);
  if (c < 0) t = std::min(t, (lo.x - p.x) / c);
  if (s > 0) t = std::min(t, (hi.y - p.y) / s);
  if (s < 0) t = std::min(t, (lo.y - p.y) / s);
  return t;
}

std::shared_ptr<OccupancyGrid> room() {
  auto g = makeGrid(80, 60, 0.1, {-3.0, -2.0});
  fillColumn(*g, 0);
  fillColumn(*g, 79);
  fillRow(*g, 0);
  fillRow(*g, 59);
  return g;
}

TEST(Lidar, BeamOrderFullCircle) {
  auto g = room();
  const Lidar lidar(spec(360), g);
  const Vec2 lo{-2.9, -1.9}, hi{4.9, 3.9};
  const Pose2D pose{0.37, 0.81, 0.3};
  const std::vector<float> r = lidar.scan(pose);
  ASSERT_EQ(r.size(), 360u);
  for (int k = 0; k < 360; ++k)  // beam k at -180 deg + k deg, counter-clockwise
    ASSERT_NEAR(r[k], roomRange(pose.position(), pose.theta + (-180.0 + k) * kDeg, lo, hi), kFloat)
        << "beam " << k;
}

TEST(Lidar, BeamOrderPartialFov) {
  auto g = room();
  const Lidar lidar(spec(271, 270.0 * kDeg), g);
  const Vec2 lo{-2.9, -1.9}, hi{4.9, 3.9};
  const Pose2D pose{-1.13, 2.21, -2.0};
  const std::vector<float> r = lidar.scan(pose);
  ASSERT_EQ(r.size(), 271u);
  for (int k = 0; k < 271; ++k)  // -135 deg to +135 deg in 1 deg steps, both ends included
    ASSERT_NEAR(r[k], roomRange(pose.position(), pose.theta + (-135.0 + k) * kDeg, lo, hi), kFloat)
        << "beam " << k;
}

TEST(Lidar, AgentsAreDiscs) {
  auto g = makeGrid(200, 200, 0.05, {0.0, 0.0});
  fillColumn(*g, 150);  // x = 7.5
  const Lidar lidar(spec(), g);
  const Vec2 o{2.0, 5.0};
  const std::vector<AgentState> agents{{{5.0, 5.0}, {0.5, 0.0}, 0.3},
                                       {{3.0, 6.0}, {}, 0.25},
                                       {{9.0, 2.0}, {}, 0.4}};  // behind the wall
  EXPECT_NEAR(lidar.castRay(o, 0.0, agents), 2.7, kExact);
  EXPECT_NEAR(lidar.castRay(o, kPi / 4, agents), std::sqrt(2.0) - 0.25, kExact);
  EXPECT_NEAR(lidar.castRay(o, 0.0), 5.5, kExact);
  EXPECT_NEAR(lidar.castRay(o, std::atan2(-3.0, 7.0), agents), 5.5 / std::cos(std::atan2(3.0, 7.0)),
              kExact);
  const std::vector<float> r = lidar.scan({o.x, o.y, 0.0}, agents);
  EXPECT_NEAR(r[180], 2.7, kFloat);
  EXPECT_NEAR(r[225], std::sqrt(2.0) - 0.25, kFloat);
}

TEST(Lidar, UnknownCellsBlockOnlyWhenAsked) {
  auto g = makeGrid(100, 100, 0.05, {0.0, 0.0});
  fillColumn(*g, 40, CellState::Unknown);
  fillColumn(*g, 60);
  const Vec2 o{1.03, 2.5};
  EXPECT_NEAR(Lidar(spec(), g, {}, true).castRay(o, 0.0), 2.0 - o.x, kExact);
  EXPECT_NEAR(Lidar(spec(), g, {}, false).castRay(o, 0.0), 3.0 - o.x, kExact);
}

/// Random rays on a grid of random single cells (p_occupied, p_unknown each) and `blocks`
/// random rectangles of 1 to 20 cells a side, against the brute-force answer.
void expectMatchesBruteForce(int w, int h, double res, double p_occupied, double p_unknown,
                             int blocks, std::uint64_t seed) {
  core::Rng rng(seed);
  auto g = makeGrid(w, h, res, {-2.05, 1.3});
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double u = rng.uniform();
      if (u < p_occupied)
        g->set(i, j, CellState::Occupied);
      else if (u < p_occupied + p_unknown)
        g->set(i, j, CellState::Unknown);
    }
  for (int n = 0; n < blocks; ++n) {
    const int i0 = rng.uniformInt(0, w - 1), j0 = rng.uniformInt(0, h - 1);
    const int bw = rng.uniformInt(1, 20), bh = rng.uniformInt(1, 20);
    const CellState s = n % 4 == 0 ? CellState::Unknown : CellState::Occupied;
    for (int j = j0; j < std::min(h, j0 + bh); ++j)
      for (int i = i0; i < std::min(w, i0 + bw); ++i) g->set(i, j, s);
  }
  const double max_range = 0.6 * std::max(w, h) * res;
  for (bool unknown_blocks : {true, false}) {
    const Lidar lidar(spec(360, 2.0 * kPi, 0.0, max_range), g, {}, unknown_blocks);
    int tested = 0, hits = 0;
    while (tested < 1500) {
      // Origins on and around the map (a quarter outside it), in cells that do not block.
      const Vec2 o{rng.uniform(g->origin().x - 1.0, g->maxCorner().x + 1.0),
                   rng.uniform(g->origin().y - 1.0, g->maxCorner().y + 1.0)};
      const CellIndex c = g->cellAtUnchecked(o);
      const CellState s = g->at(c.i, c.j, CellState::Free);
      if (s == CellState::Occupied || (unknown_blocks && s == CellState::Unknown)) continue;
      const double a = rng.uniform(-kPi, kPi);
      const double expected = bruteForceGrid(*g, unknown_blocks, o, a, max_range);
      ASSERT_NEAR(lidar.castRay(o, a), expected, 1e-7)
          << "origin (" << o.x << ", " << o.y << ") angle " << a << " unknown_blocks "
          << unknown_blocks;
      ++tested;
      hits += expected < max_range;
    }
    EXPECT_GT(hits, 300);  // the comparison is not only about rays that see nothing
  }
}

TEST(Lidar, TraversalMatchesBruteForceOnDenseGrid) {
  expectMatchesBruteForce(64, 48, 0.1, 0.08, 0.04, 0, 11);
}

TEST(Lidar, TraversalMatchesBruteForceOnSparseGrid) {
  expectMatchesBruteForce(160, 120, 0.05, 0.0005, 0.0005, 16, 12);
}

TEST(Lidar, ScanMatchesIndependentShapeGeometry) {
  core::Rng rng(5);
  auto g = makeGrid(10, 10, 0.5, {-2.5, -2.5});  // small, free: beams mostly meet shapes
  std::vector<Shape> shapes;
  std::vector<Circle> circles;
  std::vector<Box> boxes;
  for (int n = 0; n < 12; ++n) {
    const Vec2 c{rng.uniform(-8.0, 8.0), rng.uniform(-8.0, 8.0)};
    if (n % 2 == 0) {
      circles.push_back({c, rng.uniform(0.1, 1.5)});
      shapes.emplace_back(circles.back());
    } else {
      boxes.push_back({c, {rng.uniform(0.05, 1.5), rng.uniform(0.05, 1.5)}, rng.uniform(-4, 4)});
      shapes.emplace_back(boxes.back());
    }
  }
  std::vector<AgentState> agents;
  for (int n = 0; n < 6; ++n)
    agents.push_back({{rng.uniform(-6.0, 6.0), rng.uniform(-6.0, 6.0)}, {}, rng.uniform(0.2, 0.5)});

  for (const LidarSpec& s : {spec(360, 2.0 * kPi, 0.05, 7.0), spec(181, 200.0 * kDeg, 0.05, 7.0)}) {
    const Lidar lidar(s, g, shapes);
    int hits = 0;
    for (int trial = 0; trial < 40; ++trial) {
      const Pose2D pose{rng.uniform(-9.0, 9.0), rng.uniform(-9.0, 9.0), rng.uniform(-kPi, kPi)};
      const std::vector<float> r = lidar.scan(pose, agents);
      for (int k = 0; k < s.beams; ++k) {
        const double a = pose.theta + s.beamAngle(k);
        const Vec2 o = pose.position(), d{std::cos(a), std::sin(a)};
        double t = kInf;
        for (const Circle& c : circles) t = std::min(t, refDisc(o, d, c.center, c.radius));
        for (const AgentState& ag : agents) t = std::min(t, refDisc(o, d, ag.position, ag.radius));
        for (const Box& b : boxes) t = std::min(t, refBox(o, d, b));
        const double expected = std::clamp(t, s.min_range, s.max_range);
        ASSERT_NEAR(r[k], expected, kFloat) << "trial " << trial << " beam " << k;
        hits += expected < s.max_range;
      }
    }
    EXPECT_GT(hits, 1000);
  }
}

TEST(Lidar, ScanAgreesWithCastRay) {
  auto g = room();
  g->set(30, 30, CellState::Occupied);
  const std::vector<Shape> shapes{Circle{{1.0, 1.0}, 0.3}, Box{{-1.0, 2.0}, {0.5, 0.2}, 0.7}};
  const std::vector<AgentState> agents{{{2.0, -1.0}, {}, 0.3}, {{0.6, 0.5}, {}, 0.1}};
  // Unwrapped headings, a single beam and a narrow fan exercise the beam culling of shapes.
  const Vec2 o{0.2, 0.4};
  const double at_circle = std::atan2(0.6, 0.8);  // the circle is 1 m away, 0.7 m to its edge
  for (const LidarSpec& s :
       {spec(90, 2.0 * kPi, 0.1, 6.0), spec(1, 0.5, 0.1, 6.0), spec(7, 10.0 * kDeg, 0.1, 6.0)})
    for (const double heading : {at_circle, at_circle + 8.0 * kPi, at_circle - 6.0 * kPi}) {
      const Lidar lidar(s, g, shapes);
      const Pose2D pose{o.x, o.y, heading};
      const std::vector<float> r = lidar.scan(pose, agents);
      for (int k = 0; k < s.beams; ++k)
        EXPECT_NEAR(r[k], lidar.castRay(o, heading + s.beamAngle(k), agents), kFloat)
            << s.beams << " beams, heading " << heading << ", beam " << k;
      if (s.beams == 7) {
        EXPECT_NEAR(r[3], 0.7, kFloat);
      }
    }
}

TEST(Lidar, RejectsBadInput) {
  auto g = makeGrid(10, 10, 0.1, {0.0, 0.0});
  EXPECT_THROW(Lidar(spec(), nullptr), core::InputError);
  EXPECT_THROW(Lidar(spec(0), g), core::InputError);
  EXPECT_THROW(Lidar(spec(360, 2.0 * kPi, 0.0, -1.0), g), core::InputError);
  EXPECT_THROW(Lidar(spec(), g, {Circle{{0.0, 0.0}, -0.1}}), core::InputError);
  EXPECT_THROW(Lidar(spec(), g, {Box{{0.0, 0.0}, {0.1, 0.0}, 0.0}}), core::InputError);
  const Lidar lidar(spec(), g);
  std::vector<float> wrong(10);
  EXPECT_THROW(lidar.scan({0.5, 0.5, 0.0}, {}, wrong), core::InputError);
  EXPECT_THROW(lidar.scan({std::nan(""), 0.5, 0.0}), core::InputError);
  EXPECT_THROW(lidar.castRay({0.5, 0.5}, std::nan("")), core::InputError);
}
