// An outside planner and controller, registered before the installed command set runs:
// `consumer_cli plan-bench ...`, `plan`, `navigate` list and run them like built-in ones.
#include <algorithm>
#include <cmath>
#include <memory>

#include "hybridnav/cli/run_cli.hpp"
#include "hybridnav/compose/navigation_method.hpp"
#include "hybridnav/planning/planner_registry.hpp"

namespace {

using namespace hybridnav;

/// The straight segment from start to goal when no blocked cell meets it (sampled every
/// hundredth of a cell), otherwise NoPath.
class StraightLine final : public planning::GlobalPlanner {
 public:
  explicit StraightLine(std::shared_ptr<const world::OccupancyGrid> grid)
      : grid_(std::move(grid)) {}
  planning::PlanResult plan(const world::Pose2D& start, const world::Pose2D& goal,
                            const planning::PlanRequest&) override {
    planning::PlanResult r;
    const world::Vec2 a = start.position(), b = goal.position();
    const double d = world::distance(a, b);
    const int steps = std::max(1, static_cast<int>(std::ceil(d / (0.01 * grid_->resolution()))));
    for (int k = 0; k <= steps; ++k) {
      const world::CellIndex c = grid_->cellAtUnchecked(a + (double(k) / steps) * (b - a));
      if (!grid_->isFree(c.i, c.j)) return r;
    }
    r.status = planning::PlanStatus::Exact;
    r.path = {start, goal};
    r.cost = d;
    return r;
  }
  std::string name() const override { return "straight"; }

 private:
  std::shared_ptr<const world::OccupancyGrid> grid_;
};

/// Turns toward the waypoint, drives when roughly facing it.
class TurnAndGo final : public planning::LocalController {
 public:
  explicit TurnAndGo(world::DiffDriveLimits limits) : limits_(limits) {}
  world::Twist command(const planning::Observation& o) override {
    const world::Vec2 d = o.waypoint.position() - o.pose.position();
    const double error = world::wrapAngle(std::atan2(d.y, d.x) - o.pose.theta);
    const double w = std::clamp(2.0 * error, -limits_.w_max, limits_.w_max);
    const double v = std::abs(error) < 0.5 ? 0.5 * limits_.v_max : 0.0;
    return {v, w};
  }
  std::string name() const override { return "turn-and-go"; }

 private:
  world::DiffDriveLimits limits_;
};

}  // namespace

int main(int argc, char** argv) {
  planning::registerPlanner(
      "straight",
      [](std::shared_ptr<const world::OccupancyGrid> grid, const planning::PlannerOptions&) {
        return std::make_unique<StraightLine>(std::move(grid));
      },
      {true, "straight line or nothing"});
  compose::registerController(
      "turn-and-go", [](const world::Scene& scene, const compose::MethodSpec&) {
        return compose::ControllerChoice{
            std::make_unique<TurnAndGo>(scene.robot.limits), {0.5, 0.4}, true};
      });
  return cli::runCli(argc, argv);
}
