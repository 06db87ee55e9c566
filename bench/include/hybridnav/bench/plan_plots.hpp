#pragma once

#include <filesystem>

#include "hybridnav/bench/plan_benchmark.hpp"

namespace hybridnav::bench {

/// \brief Width of a plan-benchmark picture (px): three 400 px panels.
inline constexpr int kPlanPictureWidth = 1200;
/// \brief Height of the panel row (px).
inline constexpr int kPlanPanelsHeight = 380;
/// \brief Height of the per-world strip under the panels (px), for `planners` rows.
inline constexpr int planStripHeight(std::size_t planners) {
  return 96 + 22 * static_cast<int>(planners);
}

/// \brief A picture of a planning benchmark (PNG, written atomically), one colour per planner:
/// box plots of the length ratio (successes with a finite ratio) and of the solve time (all
/// runs; log axis when the times span more than a factor 100), and success bars. Boxes span the
/// quartiles (quantile()), the line is the median, whiskers reach the most extreme value
/// within 1.5 interquartile ranges, dots beyond are outliers. With `world_strip` (the BARN
/// form) a strip follows with one cell per scenario and planner, in scenario-id order: red
/// for a failure, green for a success, lighter the longer the path against the shortest
/// success of any planner in that scenario (1 darkest, 1.1 times or more lightest). Size
/// kPlanPictureWidth x (kPlanPanelsHeight + planStripHeight(planners) with the strip). InputError
/// when the result has no runs.
void writePlanBenchPicture(const PlanBenchResult& result, const std::filesystem::path& path,
                           bool world_strip);

}  // namespace hybridnav::bench
