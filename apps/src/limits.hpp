#pragma once

#include <cstdint>

#include "hybridnav/learning/limits.hpp"
#include "hybridnav/planning/limits.hpp"
#include "hybridnav/world/limits.hpp"

/// Ranges of the command line's numeric options, beside the library limits they follow.
/// Every option is checked against its range before any work (Args::getInt, getDouble,
/// getPositive, getSeed); out of range is one line on stderr and exit code 2.
namespace hybridnav::cli {

/// \brief Largest --seed of every command: seeds are 32-bit (OMPL's generator takes one).
inline constexpr std::uint64_t kMaxSeed = 0xffff'ffff;
/// \brief navigate: runs in total (scenes x --runs); each run's scene is held in memory.
inline constexpr long kMaxNavigationRuns = 1'000;
/// \brief sim-bench --steps and --scans.
inline constexpr long kMaxBenchIterations = 100'000'000;
/// \brief plan-bench --limit (scenarios kept).
inline constexpr long kMaxScenarios = 10'000'000;
/// \brief Length options of waypoints and references: --spacing, --switch-radius (m).
inline constexpr double kMaxWaypointSpacing = 100.0;
/// \brief score --reference (m) and sim-bench --range (m).
inline constexpr double kMaxDistance = 1e6;
/// \brief td3-bench --seconds and the --scale of pictures (pixels per metre).
inline constexpr double kMaxBenchSeconds = 3600.0;
inline constexpr double kMaxScale = 10'000.0;

}  // namespace hybridnav::cli
