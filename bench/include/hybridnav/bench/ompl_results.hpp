#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "hybridnav/bench/plan_benchmark.hpp"

namespace hybridnav::bench {

/// Planning benchmark results in OMPL's two benchmark formats, so that OMPL's tools read them:
/// the text log of ompl::tools::Benchmark::saveResultsToStream (OMPL 1.5) that
/// scripts/ompl_benchmark_statistics.py parses, and the SQLite database that script builds from
/// it, which Planner Arena (plannerarena.org) opens.
///
/// One experiment per benchmark run; each planner is one plannerConfigs row; every
/// (planner, scenario) query is one row of `runs`, so a planner's "runs" are its scenarios.
/// Per-run properties (log "<name> <TYPE>", database column with spaces as underscores):
///   approximate solution BOOLEAN   status Approximate
///   bucket INTEGER                 MovingAI bucket (NULL when the source has none)
///   correct solution BOOLEAN       the path is collision-free from start to goal
///   length ratio REAL              solution length / reference length (NULL unless solved)
///   reference length REAL          the scenario's reference length (m)
///   scenario INTEGER               scenario index in the .scen file (0-based) or BARN world
///   solution length REAL           length of the returned path (m; NULL without a path)
///   solution segments INTEGER      waypoints - 1 (NULL without a path)
///   solved BOOLEAN                 success: exact or approximate status and a correct path
///   status ENUM                    planning::PlanStatus value; names in table `enums`
///   time REAL                      solve time (s)
/// Experiment properties (extra `experiments` columns): robot_radius REAL, clearance_margin
/// REAL. The `progress` table exists but stays empty (no planner reports progress).

/// \brief A per-run property: OMPL's log name and SQL type.
struct OmplRunProperty {
  std::string name;  ///< e.g. "solution length"
  std::string type;  ///< REAL, INTEGER, BOOLEAN or ENUM
};

/// \brief The per-run properties, sorted as OMPL writes them.
const std::vector<OmplRunProperty>& omplRunProperties();

/// \brief The benchmark log text.
std::string formatOmplLog(const PlanBenchResult& result);

/// \brief Writes formatOmplLog(result) atomically. Throws InputError naming the file.
void writeOmplLog(const PlanBenchResult& result, const std::filesystem::path& file);

/// \brief Writes the results as a new OMPL benchmark database, replacing `file` atomically (the
/// database is built in a temporary file in the same folder, then renamed over it). Throws
/// InputError naming the file when it cannot be written.
void writeOmplDatabase(const PlanBenchResult& result, const std::filesystem::path& file);

}  // namespace hybridnav::bench
