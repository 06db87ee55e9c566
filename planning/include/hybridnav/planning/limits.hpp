#pragma once

#include <cstdint>

#include "hybridnav/world/limits.hpp"

/// Upper bounds on what a planning request may ask for; PlanRequest::validate and the
/// navigator's config check them, so a planner never converts an absurd value.
namespace hybridnav::planning {

/// \brief Wall-clock budget of one planning query (s): far beyond any real use, and small
/// enough that the deadline in steady_clock nanoseconds cannot overflow.
inline constexpr double kMaxPlanTimeLimit = 1e6;
/// \brief Largest work budget a request may ask for.
inline constexpr std::uint64_t kMaxPlanIterations = 1000000000ull;
/// \brief Robot radius a query may inflate by (m).
inline constexpr double kMaxPlanRadius = world::kMaxRobotRadius;
/// \brief Clearance margin beyond the radius (m).
inline constexpr double kMaxClearanceMargin = world::kMaxRobotRadius;

}  // namespace hybridnav::planning
