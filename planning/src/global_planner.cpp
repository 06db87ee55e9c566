#include "hybridnav/planning/global_planner.hpp"

#include <cmath>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/planning/limits.hpp"

namespace hybridnav::planning {

std::string_view toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::Exact:
      return "exact";
    case PlanStatus::Approximate:
      return "approximate";
    case PlanStatus::StartOccupied:
      return "start_occupied";
    case PlanStatus::GoalOccupied:
      return "goal_occupied";
    case PlanStatus::OutOfBounds:
      return "out_of_bounds";
    case PlanStatus::NoPath:
      return "no_path";
    case PlanStatus::Timeout:
      return "timeout";
    case PlanStatus::Cancelled:
      return "cancelled";
    case PlanStatus::TimeCap:
      return "time_cap";
  }
  return "unknown";
}

void PlanRequest::validate() const {
  auto check = [](double v, const char* field, bool allow_zero, double limit) {
    if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0))
      throw core::InputError(std::string("plan request: ") + field + " must be " +
                             (allow_zero ? "non-negative" : "positive") + ", got " +
                             std::to_string(v));
    if (v > limit)
      throw core::InputError(std::string("plan request: ") + field + " must be at most " +
                             std::to_string(limit) + " (the limit), got " + std::to_string(v));
  };
  check(time_limit, "time_limit", false, kMaxPlanTimeLimit);
  check(robot_radius, "robot_radius", true, kMaxPlanRadius);
  check(clearance_margin, "clearance_margin", true, kMaxClearanceMargin);
  if (iterations > kMaxPlanIterations)
    throw core::InputError("plan request: iterations must be at most " +
                           std::to_string(kMaxPlanIterations) + " (the limit), got " +
                           std::to_string(iterations));
}

double pathLength(const std::vector<world::Pose2D>& path) {
  double length = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k)
    length += world::distance(path[k - 1].position(), path[k].position());
  return length;
}

}  // namespace hybridnav::planning
