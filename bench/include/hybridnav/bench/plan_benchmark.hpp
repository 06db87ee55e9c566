#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hybridnav/planning/global_planner.hpp"
#include "hybridnav/world/barn.hpp"
#include "hybridnav/world/collision.hpp"
#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/occupancy_grid.hpp"
#include "hybridnav/world/shapes.hpp"

namespace hybridnav::bench {

/// \brief Decides whether a returned path is collision-free in the true world (positions in
/// metres, consecutive points joined by straight segments).
using PathCheck = std::function<bool(const std::vector<world::Pose2D>& path)>;

/// \brief Exact check for a point robot on a grid: no segment may cross the open interior of a
/// blocked cell (occupied, unknown, or outside the grid). Touching a blocked cell's edge or
/// corner is not a collision; overlaps shallower than 1e-9 cells are ignored (round-off).
PathCheck pointOnGridCheck(std::shared_ptr<const world::OccupancyGrid> grid);

/// \brief Continuous check of the footprint against a CollisionWorld: every segment is swept
/// (conservative advancement, CollisionWorld::sweep), so no contact between samples is missed.
PathCheck sweptFootprintCheck(std::shared_ptr<const world::CollisionWorld> truth);

/// \brief The true world paths are swept against: `grid`'s blocked cells (unless
/// `shapes_only`, for a grid that only rasterises the shapes) and `shapes`, for a circle of
/// `radius` (m). A path touching an obstacle is collision-free; one that overlaps it by more
/// than 1e-6 m is not (the disc is 2e-6 m smaller than the robot, contact at a clearance of
/// 1e-6 m; a point robot is a 1e-6 m disc). Throws InputError on a negative radius.
std::shared_ptr<const world::CollisionWorld> truthWorld(const world::OccupancyGrid& grid,
                                                        std::vector<world::Shape> shapes,
                                                        double radius, bool shapes_only);

/// \brief One map of a scenario set: what the planners see and how their paths are judged.
struct BenchMap {
  std::string name;
  std::shared_ptr<const world::OccupancyGrid> grid;  ///< the planners' map
  PathCheck collision_free;                          ///< the truth paths are checked against
};

/// \brief One planning query with its reference (optimal or published) length.
struct PlanScenario {
  std::size_t map = 0;            ///< index into ScenarioSet::maps
  int id = 0;                     ///< scenario index in the .scen file (0-based) or BARN world
  int bucket = -1;                ///< MovingAI bucket; -1 when the source has none
  world::Pose2D start{};          ///< (m)
  world::Pose2D goal{};           ///< (m)
  double reference_length = 0.0;  ///< (m)
};

/// \brief A named set of queries on one or more maps, for one robot radius.
struct ScenarioSet {
  std::string name;           ///< experiment name, no spaces ("movingai_maze512-1-0")
  std::string description;    ///< how the set was built (one or more lines)
  double robot_radius = 0.0;  ///< radius asked of the planners (m)
  std::vector<BenchMap> maps;
  std::vector<PlanScenario> scenarios;
};

/// \brief Inclusive bucket range; an absent bound is open.
struct BucketRange {
  std::optional<int> min;
  std::optional<int> max;
  bool contains(int bucket) const { return (!min || bucket >= *min) && (!max || bucket <= *max); }
};

/// \brief Parses "A-B", "A-", "-B" or "A" (bucket numbers >= 0). Throws InputError naming
/// `field` on anything else.
BucketRange parseBucketRange(std::string_view spec, std::string_view field = "buckets");

/// \brief Which scenarios a limited MovingAI run keeps.
enum class Sampling {
  Spread,  ///< evenly spaced through the (bucket-filtered) file order, so every bucket
           ///< keeps its share: indices floor(k * n / limit), k = 0 .. limit - 1
  Top,     ///< the last `limit` of the file order: the highest buckets, the longest paths
};

/// \brief Selection of MovingAI scenarios: bucket filter first, then the deterministic sample.
struct MovingAiSelection {
  BucketRange buckets{};
  std::optional<std::size_t> limit;  ///< at most this many scenarios
  Sampling sampling = Sampling::Spread;
};

/// \brief A MovingAI map and scenario file as a point robot in cell units: resolution 1,
/// radius 0, scenario (x, y) at the centre of cell (x, H - 1 - y), reference = the file's
/// optimal_length; paths checked with pointOnGridCheck. Throws InputError when a scenario's
/// map size differs from the map file's, or when the selection keeps nothing.
ScenarioSet loadMovingAiScenarios(const std::filesystem::path& map_file,
                                  const std::filesystem::path& scen_file,
                                  const MovingAiSelection& selection = {});

/// \brief BARN world indices (world::parseBarnWorlds).
using world::parseBarnWorlds;

/// \brief BARN worlds (world::loadBarnScene with its default 0.05 m grid): the planners get the
/// rasterised grid, paths are swept against the exact cylinders and walls (a free grid of the
/// same extent plus the scene's shapes, outside blocked; truthWorld) for a circle of
/// `robot_radius`;
/// start and goal from the challenge, reference = the world's L.
ScenarioSet loadBarnScenarios(const std::filesystem::path& barn_dir, const std::vector<int>& worlds,
                              double robot_radius = 0.25);

/// \brief Most threads a benchmark runs queries on.
inline constexpr std::size_t kMaxPlanBenchJobs = 256;

/// \brief Settings of a planning benchmark run.
struct PlanBenchConfig {
  std::vector<std::string> planners{"astar", "thetastar"};  ///< names for planning::makePlanner
  double time_limit = 1.0;                                  ///< wall-clock cap of each query (s)
  std::uint64_t iterations = 0;      ///< work budget of each query (0: kDefaultPlanIterations)
  double clearance_margin = 0.0;     ///< extra clearance asked beyond the radius (m)
  double endpoint_tolerance = 1e-3;  ///< a path must start and end this close to start and goal (m)
  std::uint32_t seed = 1;            ///< base seed; query s gets planQuerySeed(seed, s)
  std::size_t jobs = 1;              ///< threads running queries; the runs do not depend on it
  /// \brief Throws InputError naming the field: no planners, an unknown or repeated name
  /// (listing the valid ones), a non-positive time limit, a negative margin or tolerance, jobs
  /// outside [1, kMaxPlanBenchJobs].
  void validate() const;
};

/// \brief The outcome of one (planner, scenario) query.
struct PlanRun {
  std::size_t planner = 0;   ///< index into PlanBenchConfig::planners
  std::size_t scenario = 0;  ///< index into the scenario list
  planning::PlanStatus status = planning::PlanStatus::NoPath;
  bool valid = false;            ///< the path goes from start to goal and is collision-free
  bool success = false;          ///< status Exact or Approximate, and valid
  double time_s = 0.0;           ///< the planner's solve time (s)
  std::optional<double> length;  ///< path length when a path was returned (m)
  /// \brief length / reference length, on success; for a zero reference 1 when the path has
  /// zero length too, else +infinity.
  std::optional<double> ratio;
  std::size_t waypoints = 0;  ///< points of the returned path
};

/// \brief Every PlanStatus value, in enum order (Exact first).
const std::vector<planning::PlanStatus>& allPlanStatuses();

/// \brief Summary of one planner over all its runs.
///
/// Times are over every run, length ratios over the successful runs only; statistics of an
/// empty set are NaN. Medians and p95 are quantile() values.
struct PlannerSummary {
  std::string planner;
  std::size_t runs = 0;
  std::size_t successes = 0;
  double success_rate = 0.0;  ///< successes / runs
  double median_time_s = 0.0;
  double p95_time_s = 0.0;
  double median_ratio = 0.0;
  double worst_ratio = 0.0;                ///< the largest ratio
  double below_one = 0.0;                  ///< fraction of successes with ratio < 1 - 1e-6
  double at_most_one = 0.0;                ///< fraction of successes with ratio <= 1 + 1e-6
  std::vector<std::size_t> status_counts;  ///< runs per PlanStatus value, in enum order
};

/// \brief Everything a benchmark run produced, with the metadata of OMPL's benchmark format.
struct PlanBenchResult {
  std::string experiment;  ///< ScenarioSet::name
  std::string setup;       ///< ScenarioSet::description plus the run settings
  PlanBenchConfig config;
  double robot_radius = 0.0;
  std::vector<std::string> map_names;
  std::vector<PlanScenario> scenarios;
  std::vector<PlanRun> runs;  ///< planner-major: runs[p * scenarios.size() + s]
  std::vector<PlannerSummary> summaries;
  double total_time_s = 0.0;  ///< wall-clock time of the whole run (s)
  std::string host;           ///< machine name
  std::string cpu;            ///< CPU model
  std::string date;           ///< start, local time "YYYY-MM-DD HH:MM:SS"
};

/// \brief Called after each query with (done, total).
using PlanProgress = std::function<void(std::size_t done, std::size_t total)>;

/// \brief The seed of every planner's query on scenario `scenario` (index into the scenario
/// list) of a run with base seed `seed`: splitmix64 of the pair, non-zero, below 2^31. A query
/// depends on nothing else, so the runs are the same for any number of threads or ranks and
/// any order.
std::uint32_t planQuerySeed(std::uint32_t seed, std::size_t scenario);

/// \brief Runs every planner once on each of `scenarios` (indices into set.scenarios), on
/// config.jobs threads. Each query gets a fresh planner (planning::makePlanner with
/// planQuerySeed), and its path is checked against the map's truth. Returns the runs in
/// scenario-major order (runs[i * planners + p] for scenarios[i]); `progress` is called under a
/// lock, from the worker threads. The first exception of a query stops the run and is
/// rethrown.
std::vector<PlanRun> runPlanQueries(const ScenarioSet& set, const PlanBenchConfig& config,
                                    const std::vector<std::size_t>& scenarios,
                                    const PlanProgress& progress = {});

/// \brief A result from every (planner, scenario) run, in any order (e.g. gathered from MPI
/// ranks): runs placed planner-major, summaries, metadata. InputError when a run is missing,
/// repeated or out of range.
PlanBenchResult assemblePlanBenchmark(const ScenarioSet& set, const PlanBenchConfig& config,
                                      std::vector<PlanRun> runs, double total_time_s);

/// \brief Runs every planner on every scenario (runPlanQueries over the whole set, on
/// config.jobs threads) and summarises per planner. Throws InputError on a bad config or an
/// empty set.
PlanBenchResult runPlanBenchmark(const ScenarioSet& set, const PlanBenchConfig& config,
                                 const PlanProgress& progress = {});

/// \brief Per-planner summaries of a result's runs.
std::vector<PlannerSummary> summarizeRuns(const std::vector<std::string>& planners,
                                          const std::vector<PlanRun>& runs);

/// \brief Quantile q in [0, 1] by linear interpolation between order statistics (Hyndman and
/// Fan 1996 type 7, numpy's default): with x sorted and h = (n - 1) q, x[floor h] + (h -
/// floor h)(x[floor h + 1] - x[floor h]). q = 0.5 is the usual median (mean of the two middle
/// values for even n). NaN for an empty sample.
double quantile(std::vector<double> values, double q);

/// \brief quantile(values, 0.5).
double median(std::vector<double> values);

}  // namespace hybridnav::bench
