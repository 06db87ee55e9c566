#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/agent_system.hpp"

using namespace hybridnav::world;
namespace core = hybridnav::core;

namespace {

std::shared_ptr<OccupancyGrid> freeGrid(double width_m, double height_m, double res) {
  return std::make_shared<OccupancyGrid>(static_cast<int>(std::lround(width_m / res)),
                                         static_cast<int>(std::lround(height_m / res)), res);
}

/// Marks every cell whose centre lies in [x0, x1) x [y0, y1) occupied.
void fill(OccupancyGrid& g, double x0, double y0, double x1, double y1) {
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) {
      const Vec2 c = g.cellCenter(i, j);
      if (c.x >= x0 && c.x < x1 && c.y >= y0 && c.y < y1) g.set(i, j, CellState::Occupied);
    }
}

/// A one-cell wall all around the map.
void border(OccupancyGrid& g) {
  const Vec2 lo = g.origin(), hi = g.maxCorner();
  const double r = g.resolution();
  fill(g, lo.x, lo.y, hi.x, lo.y + r);
  fill(g, lo.x, hi.y - r, hi.x, hi.y);
  fill(g, lo.x, lo.y, lo.x + r, hi.y);
  fill(g, hi.x - r, lo.y, hi.x, hi.y);
}

/// Brute force: the smallest gap between a disc and any occupied cell or the map border
/// (negative when they overlap).
double gapToObstacles(const OccupancyGrid& g, Vec2 p, double radius) {
  const Vec2 lo = g.origin(), hi = g.maxCorner();
  double gap = std::min({p.x - lo.x, hi.x - p.x, p.y - lo.y, hi.y - p.y}) - radius;
  const double r = g.resolution();
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) {
      if (g.isFree(i, j)) continue;
      const double x0 = lo.x + i * r, y0 = lo.y + j * r;
      const double dx = std::max({x0 - p.x, 0.0, p.x - (x0 + r)});
      const double dy = std::max({y0 - p.y, 0.0, p.y - (y0 + r)});
      const bool inside = dx == 0.0 && dy == 0.0;
      gap = std::min(gap, (inside ? -r : std::hypot(dx, dy)) - radius);
    }
  return gap;
}

AgentSpec constantVelocity(Vec2 p, Vec2 v, double radius = 0.25) {
  AgentSpec s;
  s.kind = AgentKind::ConstantVelocity;
  s.position = p;
  s.velocity = v;
  s.radius = radius;
  return s;
}

AgentSpec pedestrian(Vec2 p, std::vector<Vec2> waypoints = {}, double speed = 1.0) {
  AgentSpec s;
  s.kind = AgentKind::Pedestrian;
  s.position = p;
  s.waypoints = std::move(waypoints);
  s.speed = speed;
  s.radius = 0.25;
  return s;
}

void run(AgentSystem& agents, double seconds, double dt = 0.1) {
  const int steps = static_cast<int>(std::lround(seconds / dt));
  for (int k = 0; k < steps; ++k) agents.step(dt);
}

}  // namespace

TEST(AgentSystemConstantVelocity, MovesInAStraightLineInFreeSpace) {
  const Vec2 p0{5.0, 5.0}, v{0.7, -0.4};
  AgentSystem small_steps({constantVelocity(p0, v)}, freeGrid(20, 20, 0.1));
  run(small_steps, 5.0);
  EXPECT_NEAR(small_steps.time(), 5.0, 1e-9);
  EXPECT_NEAR(small_steps.states()[0].position.x, p0.x + 5.0 * v.x, 1e-9);
  EXPECT_NEAR(small_steps.states()[0].position.y, p0.y + 5.0 * v.y, 1e-9);
  EXPECT_EQ(small_steps.states()[0].velocity, v);

  AgentSystem one_step({constantVelocity(p0, v)}, freeGrid(20, 20, 0.1));
  one_step.step(5.0);
  EXPECT_NEAR(one_step.states()[0].position.x, p0.x + 5.0 * v.x, 1e-9);
  EXPECT_NEAR(one_step.states()[0].position.y, p0.y + 5.0 * v.y, 1e-9);
}

TEST(AgentSystemConstantVelocity, BouncesOffAWallWithTheNormalComponentReflected) {
  auto grid = freeGrid(10, 10, 0.1);
  fill(*grid, 6.0, 0.0, 6.1, 10.0);  // a wall whose face is x = 6
  AgentSystem agents({constantVelocity({3.0, 5.0}, {1.0, 0.5})}, grid);
  // Contact when the centre reaches x = 6 - 0.25 at t = 2.75; then x decreases at 1 m/s.
  run(agents, 4.0);
  const AgentState& s = agents.states()[0];
  EXPECT_NEAR(s.velocity.x, -1.0, 1e-9);
  EXPECT_NEAR(s.velocity.y, 0.5, 1e-9);
  EXPECT_NEAR(s.position.x, 5.75 - 1.25, 1e-6);
  EXPECT_NEAR(s.position.y, 5.0 + 4.0 * 0.5, 1e-6);
  EXPECT_GE(gapToObstacles(*grid, s.position, s.radius), -1e-9);
}

TEST(AgentSystemConstantVelocity, BouncesOffAStaticCircleAndTheMapBorder) {
  // Off-centre hit on a disc: reflection about the normal at the contact point.
  const Circle column{{5.0, 5.0}, 1.0};
  const double offset = 0.5, reach = 1.25;  // line y = 5.5; contact at centre distance 1.25
  AgentSystem agents({constantVelocity({2.0, 5.0 + offset}, {1.0, 0.0})}, freeGrid(10, 10, 0.1),
                     {column});
  const double contact_x = 5.0 - std::sqrt(reach * reach - offset * offset);
  const Vec2 n{(contact_x - 5.0) / reach, offset / reach};
  const Vec2 reflected = Vec2{1.0, 0.0} - 2.0 * n.x * n;
  const double t_contact = contact_x - 2.0;
  run(agents, 3.0);
  const AgentState& s = agents.states()[0];
  EXPECT_NEAR(s.velocity.x, reflected.x, 1e-6);
  EXPECT_NEAR(s.velocity.y, reflected.y, 1e-6);
  EXPECT_NEAR(s.position.x, contact_x + (3.0 - t_contact) * reflected.x, 1e-5);
  EXPECT_NEAR(s.position.y, 5.0 + offset + (3.0 - t_contact) * reflected.y, 1e-5);

  // Head-on into the map border at x = 0: contact at x = 0.25 after 1.75 s.
  AgentSystem border_hit({constantVelocity({2.0, 5.0}, {-1.0, 0.0})}, freeGrid(10, 10, 0.1));
  run(border_hit, 3.0);
  EXPECT_NEAR(border_hit.states()[0].position.x, 0.25 + 1.25, 1e-6);
  EXPECT_NEAR(border_hit.states()[0].velocity.x, 1.0, 1e-9);
}

TEST(AgentSystemConstantVelocity, StartOverlappingAWallMovesToTheNearestClearSpot) {
  auto grid = freeGrid(10, 10, 0.1);
  fill(*grid, 6.0, 0.0, 10.0, 10.0);
  AgentSystem agents({constantVelocity({5.9, 5.0}, {1.0, 0.0})}, grid);
  const AgentState& s = agents.states()[0];
  EXPECT_GE(gapToObstacles(*grid, s.position, s.radius), -1e-9);
  EXPECT_LE(distance(s.position, {5.9, 5.0}), 0.25 + 0.1);
  for (int k = 0; k < 10; ++k) {
    agents.step(0.1);
    ASSERT_GE(gapToObstacles(*grid, agents.states()[0].position, 0.25), -1e-9);
  }
  EXPECT_NEAR(agents.states()[0].velocity.x, -1.0, 1e-9);  // it bounced back off the wall
  EXPECT_LT(agents.states()[0].position.x, 6.0 - 0.25 - 0.9);
}

TEST(AgentSystemPatrol, VisitsWaypointsInOrderAndLoops) {
  AgentSpec s;
  s.kind = AgentKind::Patrol;
  s.position = {0.0, 1.0};  // lead-in of 1 m to the first waypoint
  s.waypoints = {{1.0, 1.0}, {4.0, 1.0}, {4.0, 3.0}, {1.0, 3.0}};  // a 10 m loop
  s.speed = 1.0;
  AgentSystem agents({s}, std::make_shared<OccupancyGrid>(70, 60, 0.1, Vec2{-1.0, -1.0}));
  struct Expect {
    double t;
    Vec2 position;
    Vec2 velocity;
  };
  const std::vector<Expect> expected = {
      {0.5, {0.5, 1.0}, {1.0, 0.0}},   {3.0, {3.0, 1.0}, {1.0, 0.0}},
      {5.0, {4.0, 2.0}, {0.0, 1.0}},   {6.5, {3.5, 3.0}, {-1.0, 0.0}},
      {10.0, {1.0, 2.0}, {0.0, -1.0}}, {12.0, {2.0, 1.0}, {1.0, 0.0}},  // looped
      {22.0, {2.0, 1.0}, {1.0, 0.0}},  {26.5, {3.5, 3.0}, {-1.0, 0.0}},
  };
  for (const Expect& e : expected) {
    while (agents.time() < e.t - 1e-9) agents.step(0.1);
    const AgentState& st = agents.states()[0];
    EXPECT_NEAR(st.position.x, e.position.x, 1e-9) << "t = " << e.t;
    EXPECT_NEAR(st.position.y, e.position.y, 1e-9) << "t = " << e.t;
    EXPECT_NEAR(st.velocity.x, e.velocity.x, 1e-9) << "t = " << e.t;
    EXPECT_NEAR(st.velocity.y, e.velocity.y, 1e-9) << "t = " << e.t;
  }
}

TEST(AgentSystemPatrol, RejectsARouteThroughAWall) {
  auto grid = freeGrid(6, 5, 0.1);
  fill(*grid, 2.5, 0.0, 2.7, 2.0);
  AgentSpec s;
  s.kind = AgentKind::Patrol;
  s.position = {1.0, 1.0};
  s.waypoints = {{4.0, 1.0}, {4.0, 3.0}};
  EXPECT_THROW(AgentSystem({s}, grid), core::InputError);
  s.waypoints = {{1.0, 3.5}, {4.0, 3.5}, {4.0, 2.5}};
  EXPECT_NO_THROW(AgentSystem({s}, grid));
}

TEST(AgentSystemPedestrian, ReachesRandomGoalsWithClearance) {
  auto grid = freeGrid(10, 10, 0.1);
  border(*grid);
  fill(*grid, 4.0, 3.0, 6.0, 7.0);  // a block in the middle
  AgentSystemConfig config;
  AgentSystem agents({pedestrian({1.5, 1.5})}, grid, {}, config);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    agents.reset(seed);
    std::vector<Vec2> goals{*agents.goal(0)};
    for (int k = 0; k < 2000; ++k) {
      const Vec2 before = *agents.goal(0);
      const Vec2 p = agents.states()[0].position;
      agents.step(0.1);
      if (!(*agents.goal(0) == before)) {
        goals.push_back(*agents.goal(0));
        // A goal is left only when reached (the timeout is far longer than any walk here).
        EXPECT_LT(distance(p, before), config.goal_tolerance + 1.3 * 0.1 + 1e-9);
      }
    }
    EXPECT_GE(agents.arrivals(0), 8) << "seed " << seed;
    EXPECT_EQ(agents.arrivals(0) + 1, static_cast<int>(goals.size()));
    for (Vec2 g : goals)
      EXPECT_GE(gapToObstacles(*grid, g, 0.25), config.goal_clearance - grid->resolution())
          << "goal (" << g.x << ", " << g.y << ")";
  }
}

TEST(AgentSystemPedestrian, GoalsStayReachableFromTheStart) {
  auto grid = freeGrid(12, 6, 0.1);
  border(*grid);
  fill(*grid, 5.9, 0.0, 6.1, 6.0);  // two rooms with no door
  AgentSystem agents({pedestrian({2.0, 3.0}), pedestrian({10.0, 3.0})}, grid);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    agents.reset(seed);
    for (int k = 0; k < 600; ++k) {
      agents.step(0.1);
      EXPECT_LT(agents.goal(0)->x, 5.9);
      EXPECT_GT(agents.goal(1)->x, 6.1);
    }
    EXPECT_GE(agents.arrivals(0), 1);
    EXPECT_GE(agents.arrivals(1), 1);
  }
}

TEST(AgentSystemPedestrian, HeadOnInACorridorKeepApartAndPass) {
  // Free corridor 2 m wide (y in [0.2, 2.2]) and 22 m long; both walk the centre line.
  auto grid = freeGrid(22, 2.4, 0.1);
  border(*grid);
  fill(*grid, 0.0, 0.0, 22.0, 0.2);
  fill(*grid, 0.0, 2.2, 22.0, 2.4);
  const Vec2 west{1.5, 1.2}, east{20.5, 1.2};
  AgentSystem agents({pedestrian(west, {east, west}), pedestrian(east, {west, east})}, grid);
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    agents.reset(seed);
    double closest = 1e9;
    for (int k = 0; k < 300; ++k) {
      agents.step(0.1);
      const auto& s = agents.states();
      closest = std::min(closest, distance(s[0].position, s[1].position));
      for (const AgentState& a : s) ASSERT_GE(gapToObstacles(*grid, a.position, a.radius), -1e-9);
    }
    EXPECT_GT(closest, 0.5 + 0.01);    // bodies (radius 0.25) kept apart before touching
    EXPECT_GE(agents.arrivals(0), 1);  // each reached the far end: they passed each other
    EXPECT_GE(agents.arrivals(1), 1);
  }
}

TEST(AgentSystem, NeverOverlapsObstaclesOverManySeeds) {
  core::Rng layout(42);
  auto grid = freeGrid(12, 12, 0.1);
  border(*grid);
  for (int b = 0; b < 14; ++b) {
    const double x = layout.uniform(1.0, 10.0), y = layout.uniform(1.0, 10.0);
    fill(*grid, x, y, x + layout.uniform(0.3, 1.2), y + layout.uniform(0.3, 1.2));
  }
  const Circle column{{6.0, 6.0}, 0.4};
  auto clear = [&](Vec2 p, double r) {
    return gapToObstacles(*grid, p, r) > 0.2 && distance(p, column.center) > column.radius + r;
  };
  std::vector<AgentSpec> specs;
  while (specs.size() < 9) {
    const Vec2 p{layout.uniform(0.5, 11.5), layout.uniform(0.5, 11.5)};
    if (!clear(p, 0.25)) continue;
    if (specs.size() < 6) {
      specs.push_back(pedestrian(p, {}, layout.uniform(0.6, 1.4)));
    } else {
      const double a = layout.uniform(-kPi, kPi), v = layout.uniform(0.5, 2.0);
      specs.push_back(constantVelocity(p, {v * std::cos(a), v * std::sin(a)}));
    }
  }
  AgentSystem agents(specs, grid, {column});
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    agents.reset(seed);
    for (int k = 0; k < 300; ++k) {
      agents.step(0.1);
      for (const AgentState& a : agents.states()) {
        ASSERT_GE(gapToObstacles(*grid, a.position, a.radius), -1e-9) << "seed " << seed;
        ASSERT_GE(distance(a.position, column.center) - column.radius - a.radius, -1e-9);
      }
    }
    int arrivals = 0;
    for (std::size_t i = 0; i < 6; ++i) arrivals += agents.arrivals(i);
    EXPECT_GE(arrivals, 6) << "seed " << seed;  // the pedestrians keep reaching goals
  }
}

TEST(AgentSystemPedestrian, CrowdNeverOverlapsAndKeepsWalking) {
  auto grid = freeGrid(8, 8, 0.1);
  border(*grid);
  std::vector<AgentSpec> crowd;
  for (int k = 0; k < 10; ++k)
    crowd.push_back(pedestrian({1.0 + 1.5 * (k % 5), k < 5 ? 2.0 : 6.0}));
  AgentSystem agents(crowd, grid);
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    agents.reset(seed);
    for (int k = 0; k < 600; ++k) {
      agents.step(0.1);
      const auto& s = agents.states();
      for (std::size_t a = 0; a < s.size(); ++a)
        for (std::size_t b = a + 1; b < s.size(); ++b)
          ASSERT_GE(distance(s[a].position, s[b].position), s[a].radius + s[b].radius - 1e-9)
              << "seed " << seed << " t = " << agents.time();
    }
    int arrivals = 0;
    for (std::size_t a = 0; a < crowd.size(); ++a) arrivals += agents.arrivals(a);
    EXPECT_GE(arrivals, 3 * static_cast<int>(crowd.size()));  // 60 s in an 8 m room
  }
}

TEST(AgentSystem, DeterministicUnderSeed) {
  auto grid = freeGrid(10, 10, 0.1);
  border(*grid);
  fill(*grid, 4.0, 4.0, 6.0, 6.0);
  const std::vector<AgentSpec> specs = {pedestrian({1.5, 1.5}), pedestrian({8.5, 8.5}),
                                        pedestrian({1.5, 8.5}),
                                        constantVelocity({8.0, 2.0}, {-0.9, 0.6})};
  auto positions = [&](std::uint64_t seed) {
    AgentSystem agents(specs, grid);
    agents.reset(seed);
    run(agents, 20.0);
    std::vector<Vec2> out;
    for (const AgentState& a : agents.states()) out.push_back(a.position);
    return out;
  };
  EXPECT_EQ(positions(5), positions(5));
  EXPECT_NE(positions(5), positions(6));

  AgentSystem agents(specs, grid);
  agents.reset(5);
  run(agents, 20.0);
  const auto first = agents.states();
  agents.reset(5);
  run(agents, 20.0);
  for (std::size_t i = 0; i < first.size(); ++i)
    EXPECT_EQ(agents.states()[i].position, first[i].position);
}

TEST(AgentSystem, PedestriansKeepAwayFromExternalDiscs) {
  // A pedestrian walking at a standing disc (e.g. the robot) in open space goes around it.
  auto grid = freeGrid(12, 6, 0.1);
  const Vec2 start{1.0, 3.0}, goal{11.0, 3.0};
  AgentSystem agents({pedestrian(start, {goal, start})}, grid);
  const std::vector<AgentState> robot = {{{6.0, 3.0}, {}, 0.3}};
  double closest = 1e9;
  for (int k = 0; k < 150; ++k) {
    agents.step(0.1, robot);
    closest = std::min(closest, distance(agents.states()[0].position, robot[0].position));
  }
  EXPECT_GT(closest, 0.25 + 0.3);
  EXPECT_GE(agents.arrivals(0), 1);
}

TEST(AgentSystem, RejectsBadInput) {
  auto grid = freeGrid(5, 5, 0.1);
  EXPECT_THROW(AgentSystem({}, nullptr), core::InputError);
  AgentSpec bad = constantVelocity({2, 2}, {1, 0}, -0.1);
  EXPECT_THROW(AgentSystem({bad}, grid), core::InputError);
  EXPECT_THROW(AgentSystem({constantVelocity({7, 2}, {1, 0})}, grid), core::InputError);  // off map
  EXPECT_THROW(AgentSystem({pedestrian({2, 2}, {}, 0.0)}, grid), core::InputError);
  AgentSystemConfig config;
  config.relaxation_time = 0.0;
  EXPECT_THROW(AgentSystem({}, grid, {}, config), core::InputError);
  config = {};
  config.behind_weight = 2.0;
  EXPECT_THROW(config.validate(), core::InputError);
  AgentSystem ok({constantVelocity({2, 2}, {1, 0})}, grid);
  EXPECT_THROW(ok.step(-0.1), core::InputError);
  EXPECT_THROW(ok.step(std::nan("")), core::InputError);
  auto walled = freeGrid(5, 5, 0.1);
  fill(*walled, 0.0, 0.0, 5.0, 5.0);
  walled->set(25, 25, CellState::Free);
  EXPECT_THROW(AgentSystem({constantVelocity({2.55, 2.55}, {1, 0})}, walled), core::InputError);
}
