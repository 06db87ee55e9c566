#include "hybridnav/bench/plan_benchmark.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <fstream>
#include <limits>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "hybridnav/core/error.hpp"
#include "hybridnav/planning/limits.hpp"
#include "hybridnav/planning/planner_registry.hpp"

namespace hybridnav::bench {
namespace {

using core::InputError;
using Clock = std::chrono::steady_clock;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRatioTolerance = 1e-6;  // .scen lengths have 8 decimals
constexpr double kZeroLength = 1e-9;      // (m)

std::string hostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "unknown";
  return buf;
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model;
  int count = 0;
  while (std::getline(in, line)) {
    if (line.rfind("processor", 0) == 0) ++count;
    if (model.empty() && line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  }
  if (model.empty()) model = "unknown CPU";
  return count > 0 ? model + " (" + std::to_string(count) + " logical CPUs)" : model;
}

/// Local time `seconds_ago` seconds before now.
std::string localDate(double seconds_ago) {
  const std::time_t now = std::time(nullptr) - static_cast<std::time_t>(seconds_ago);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  return buf;
}

std::string validNames() {
  std::string out;
  for (const auto& n : planning::plannerNames()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

const std::vector<planning::PlanStatus>& allPlanStatuses() {
  using S = planning::PlanStatus;
  static const std::vector<S> kAll{S::Exact,        S::Approximate, S::StartOccupied,
                                   S::GoalOccupied, S::OutOfBounds, S::NoPath,
                                   S::Timeout,      S::Cancelled,   S::TimeCap};
  return kAll;
}

void PlanBenchConfig::validate() const {
  if (planners.empty()) throw InputError("planners: give at least one planner");
  std::set<std::string> seen;
  for (const auto& p : planners) {
    if (!planning::hasPlanner(p))
      throw InputError("planners: unknown planner " + core::quote(p) +
                       " (valid planners: " + validNames() + ")");
    if (!seen.insert(p).second)
      throw InputError("planners: " + core::quote(p) + " is listed twice");
  }
  if (!(time_limit > 0.0) || !(time_limit <= planning::kMaxPlanTimeLimit))
    throw InputError("time_limit: must be in (0, " + std::to_string(planning::kMaxPlanTimeLimit) +
                     "] s, got " + std::to_string(time_limit));
  if (!(clearance_margin >= 0.0) || !(clearance_margin <= planning::kMaxClearanceMargin))
    throw InputError("clearance_margin: must be in [0, " +
                     std::to_string(planning::kMaxClearanceMargin) + "] m, got " +
                     std::to_string(clearance_margin));
  if (jobs < 1 || jobs > kMaxPlanBenchJobs)
    throw InputError("jobs: must be in [1, " + std::to_string(kMaxPlanBenchJobs) + "], got " +
                     std::to_string(jobs));
  if (!(endpoint_tolerance >= 0.0) || !std::isfinite(endpoint_tolerance))
    throw InputError("endpoint_tolerance: must be >= 0 and finite, got " +
                     std::to_string(endpoint_tolerance));
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return kNaN;
  q = std::clamp(q, 0.0, 1.0);
  std::sort(values.begin(), values.end());
  const double h = static_cast<double>(values.size() - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

double median(std::vector<double> values) {
  return quantile(std::move(values), 0.5);
}

std::vector<PlannerSummary> summarizeRuns(const std::vector<std::string>& planners,
                                          const std::vector<PlanRun>& runs) {
  std::vector<PlannerSummary> out;
  for (std::size_t p = 0; p < planners.size(); ++p) {
    PlannerSummary s;
    s.planner = planners[p];
    s.status_counts.assign(allPlanStatuses().size(), 0);
    std::vector<double> times, ratios;
    for (const PlanRun& r : runs) {
      if (r.planner != p) continue;
      ++s.runs;
      times.push_back(r.time_s);
      ++s.status_counts.at(static_cast<std::size_t>(r.status));
      if (!r.success) continue;
      ++s.successes;
      if (r.ratio) ratios.push_back(*r.ratio);
    }
    s.success_rate = s.runs ? static_cast<double>(s.successes) / s.runs : kNaN;
    s.median_time_s = median(times);
    s.p95_time_s = quantile(times, 0.95);
    s.median_ratio = median(ratios);
    s.worst_ratio = ratios.empty() ? kNaN : *std::max_element(ratios.begin(), ratios.end());
    const auto frac = [&](auto pred) {
      return ratios.empty()
                 ? kNaN
                 : static_cast<double>(std::count_if(ratios.begin(), ratios.end(), pred)) /
                       ratios.size();
    };
    s.below_one = frac([](double x) { return x < 1.0 - kRatioTolerance; });
    s.at_most_one = frac([](double x) { return x <= 1.0 + kRatioTolerance; });
    out.push_back(std::move(s));
  }
  return out;
}

std::uint32_t planQuerySeed(std::uint32_t seed, std::size_t scenario) {
  // splitmix64 of (seed, scenario), folded to a non-zero 31-bit value.
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) ^ scenario;
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<std::uint32_t>(z % 2147483646ull) + 1u;
}

namespace {

void validateSet(const ScenarioSet& set) {
  if (set.scenarios.empty()) throw InputError("plan benchmark '" + set.name + "': no scenarios");
  for (const auto& m : set.maps)
    if (!m.grid || !m.collision_free)
      throw InputError("plan benchmark '" + set.name + "': map '" + m.name +
                       "' has no grid or no path check");
  for (const auto& s : set.scenarios)
    if (s.map >= set.maps.size())
      throw InputError("plan benchmark '" + set.name + "': scenario " + std::to_string(s.id) +
                       " refers to a missing map");
}

/// One query: a fresh planner seeded for the scenario, its path checked against the truth.
PlanRun runQuery(const ScenarioSet& set, const PlanBenchConfig& config, std::size_t p,
                 std::size_t s) {
  const PlanScenario& sc = set.scenarios[s];
  const BenchMap& map = set.maps[sc.map];
  planning::PlannerOptions options;
  options.seed = planQuerySeed(config.seed, s);
  planning::PlanRequest request;
  request.time_limit = config.time_limit;
  request.iterations = config.iterations;
  request.robot_radius = set.robot_radius;
  request.clearance_margin = config.clearance_margin;
  const auto planner = planning::makePlanner(config.planners[p], map.grid, options);
  const planning::PlanResult r = planner->plan(sc.start, sc.goal, request);
  PlanRun run;
  run.planner = p;
  run.scenario = s;
  run.status = r.status;
  run.time_s = r.solve_time_s;
  run.waypoints = r.path.size();
  if (!r.path.empty()) {
    run.length = planning::pathLength(r.path);
    run.valid = world::distance(r.path.front().position(), sc.start.position()) <=
                    config.endpoint_tolerance &&
                world::distance(r.path.back().position(), sc.goal.position()) <=
                    config.endpoint_tolerance &&
                map.collision_free(r.path);
  }
  run.success = r.solved() && run.valid;
  if (run.success)
    run.ratio = sc.reference_length > 0.0    ? *run.length / sc.reference_length
                : *run.length <= kZeroLength ? 1.0
                                             : std::numeric_limits<double>::infinity();
  return run;
}

}  // namespace

std::vector<PlanRun> runPlanQueries(const ScenarioSet& set, const PlanBenchConfig& config,
                                    const std::vector<std::size_t>& scenarios,
                                    const PlanProgress& progress) {
  config.validate();
  validateSet(set);
  for (const std::size_t s : scenarios)
    if (s >= set.scenarios.size())
      throw InputError("plan benchmark '" + set.name + "': no scenario " + std::to_string(s));
  const std::size_t planners = config.planners.size(), total = scenarios.size() * planners;
  std::vector<PlanRun> runs(total);
  std::atomic<std::size_t> next{0};
  std::mutex mutex;  // guards done, error and the progress callback
  std::size_t done = 0;
  std::exception_ptr error;
  const auto work = [&] {
    for (std::size_t k = next++; k < total; k = next++) {
      try {
        runs[k] = runQuery(set, config, k % planners, scenarios[k / planners]);
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
        next = total;
        return;
      }
      const std::lock_guard lock(mutex);
      ++done;
      if (progress && !error) progress(done, total);
    }
  };
  const std::size_t threads = std::min<std::size_t>(config.jobs, std::max<std::size_t>(total, 1));
  if (threads <= 1) {
    work();
  } else {
    std::vector<std::jthread> pool;
    for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(work);
  }
  if (error) std::rethrow_exception(error);
  return runs;
}

PlanBenchResult assemblePlanBenchmark(const ScenarioSet& set, const PlanBenchConfig& config,
                                      std::vector<PlanRun> runs, double total_time_s) {
  config.validate();
  validateSet(set);
  PlanBenchResult result;
  result.experiment = set.name;
  result.config = config;
  result.robot_radius = set.robot_radius;
  result.scenarios = set.scenarios;
  for (const auto& m : set.maps) result.map_names.push_back(m.name);
  result.host = hostName();
  result.cpu = cpuModel();
  result.date = localDate(total_time_s);
  std::string planners;
  for (const auto& p : config.planners) planners += (planners.empty() ? "" : ", ") + p;
  result.setup =
      set.description + "planners: " + planners + "; work budget " +
      (config.iterations ? std::to_string(config.iterations) + " iterations"
                         : std::string("each planner's default")) +
      " per sampling query, wall-clock cap " + formatNumber(config.time_limit) +
      " s; robot radius " + formatNumber(set.robot_radius) + " m, clearance margin " +
      formatNumber(config.clearance_margin) +
      " m; success = an exact, approximate or time_cap status with a collision-free path from "
      "start to goal (within " +
      formatNumber(config.endpoint_tolerance) + " m)\n";
  const std::size_t n = set.scenarios.size(), total = n * config.planners.size();
  result.runs.resize(total);
  std::vector<bool> seen(total, false);
  for (PlanRun& r : runs) {
    if (r.planner >= config.planners.size() || r.scenario >= n)
      throw InputError("plan benchmark: a run of planner " + std::to_string(r.planner) +
                       " on scenario " + std::to_string(r.scenario) + " is out of range");
    const std::size_t k = r.planner * n + r.scenario;
    if (seen[k])
      throw InputError("plan benchmark: planner " + config.planners[r.planner] +
                       " ran twice on scenario " + std::to_string(r.scenario));
    seen[k] = true;
    result.runs[k] = std::move(r);
  }
  if (std::find(seen.begin(), seen.end(), false) != seen.end())
    throw InputError("plan benchmark: some (planner, scenario) queries have no run");
  result.summaries = summarizeRuns(config.planners, result.runs);
  result.total_time_s = total_time_s;
  return result;
}

PlanBenchResult runPlanBenchmark(const ScenarioSet& set, const PlanBenchConfig& config,
                                 const PlanProgress& progress) {
  const auto t0 = Clock::now();
  std::vector<std::size_t> all(set.scenarios.size());
  for (std::size_t s = 0; s < all.size(); ++s) all[s] = s;
  std::vector<PlanRun> runs = runPlanQueries(set, config, all, progress);
  return assemblePlanBenchmark(set, config, std::move(runs),
                               std::chrono::duration<double>(Clock::now() - t0).count());
}

}  // namespace hybridnav::bench
