// Planning benchmark shards on MPI ranks: each rank runs its scenarios, rank 0 gathers.
#include "hybridnav/bench/plan_mpi.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"

#ifdef HYBRIDNAV_HAVE_MPI
#include <mpi.h>
#endif

namespace hybridnav::bench {

using core::InputError;

int mpiLaunchSize() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    const char* v = std::getenv(name);
    if (!v || !*v) continue;
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    if (*end == '\0' && n >= 1 && n <= 1'000'000) return static_cast<int>(n);
  }
  return 1;
}

#ifndef HYBRIDNAV_HAVE_MPI

std::optional<PlanBenchResult> runPlanBenchmarkMpi(const ScenarioSet&, const PlanBenchConfig&,
                                                   const PlanProgress&) {
  throw InputError("this hybridnav was built without MPI (install libopenmpi-dev and rebuild)");
}

#else

namespace {

constexpr int kRunsTag = 41;
constexpr std::size_t kFields = 9;  // doubles per packed run
constexpr double kAbsent = std::numeric_limits<double>::quiet_NaN();

/// A message: 'k' then packed runs, or 'e' then an error message.
std::vector<char> pack(const std::vector<PlanRun>& runs) {
  std::vector<double> v;
  v.reserve(runs.size() * kFields);
  for (const PlanRun& r : runs) {
    v.insert(v.end(), {static_cast<double>(r.planner), static_cast<double>(r.scenario),
                       static_cast<double>(static_cast<int>(r.status)), r.valid ? 1.0 : 0.0,
                       r.success ? 1.0 : 0.0, r.time_s, r.length ? *r.length : kAbsent,
                       r.ratio ? *r.ratio : kAbsent, static_cast<double>(r.waypoints)});
  }
  std::vector<char> bytes(1 + v.size() * sizeof(double));
  bytes[0] = 'k';
  if (!v.empty()) std::memcpy(bytes.data() + 1, v.data(), v.size() * sizeof(double));
  return bytes;
}

std::vector<PlanRun> unpack(const std::vector<char>& bytes, int rank) {
  if (bytes.empty() || bytes[0] != 'k' || (bytes.size() - 1) % (kFields * sizeof(double)) != 0)
    throw InputError("plan-bench under MPI: a malformed message from rank " + std::to_string(rank));
  std::vector<double> v((bytes.size() - 1) / sizeof(double));
  if (!v.empty()) std::memcpy(v.data(), bytes.data() + 1, v.size() * sizeof(double));
  std::vector<PlanRun> runs;
  for (std::size_t i = 0; i < v.size(); i += kFields) {
    PlanRun r;
    r.planner = static_cast<std::size_t>(v[i]);
    r.scenario = static_cast<std::size_t>(v[i + 1]);
    const int status = static_cast<int>(v[i + 2]);
    if (status < 0 || status >= static_cast<int>(allPlanStatuses().size()))
      throw InputError("plan-bench under MPI: rank " + std::to_string(rank) +
                       " sent an unknown status");
    r.status = static_cast<planning::PlanStatus>(status);
    r.valid = v[i + 3] != 0.0;
    r.success = v[i + 4] != 0.0;
    r.time_s = v[i + 5];
    if (!std::isnan(v[i + 6])) r.length = v[i + 6];
    if (!std::isnan(v[i + 7])) r.ratio = v[i + 7];
    r.waypoints = static_cast<std::size_t>(v[i + 8]);
    runs.push_back(r);
  }
  return runs;
}

std::vector<char> receiveFrom(int rank) {
  MPI_Status status;
  MPI_Probe(rank, kRunsTag, MPI_COMM_WORLD, &status);
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::vector<char> bytes(static_cast<std::size_t>(count));
  MPI_Recv(bytes.data(), count, MPI_BYTE, rank, kRunsTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return bytes;
}

}  // namespace

std::optional<PlanBenchResult> runPlanBenchmarkMpi(const ScenarioSet& set,
                                                   const PlanBenchConfig& config,
                                                   const PlanProgress& progress) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) throw InputError("plan-bench under MPI: MPI is not initialised");
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::size_t> mine;
  for (std::size_t s = static_cast<std::size_t>(rank); s < set.scenarios.size();
       s += static_cast<std::size_t>(ranks))
    mine.push_back(s);

  std::vector<PlanRun> runs;
  std::string error;
  try {
    runs = runPlanQueries(set, config, mine, rank == 0 ? progress : PlanProgress{});
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (rank != 0) {
    std::vector<char> bytes = error.empty() ? pack(runs) : std::vector<char>{'e'};
    if (!error.empty()) bytes.insert(bytes.end(), error.begin(), error.end());
    MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kRunsTag, MPI_COMM_WORLD);
    return std::nullopt;
  }
  // Rank 0 takes every rank's message before reporting any error, so no rank stays blocked.
  std::string first_error = error.empty() ? "" : "rank 0: " + error;
  for (int r = 1; r < ranks; ++r) {
    const std::vector<char> bytes = receiveFrom(r);
    if (!bytes.empty() && bytes[0] == 'e') {
      if (first_error.empty())
        first_error =
            "rank " + std::to_string(r) + ": " + std::string(bytes.begin() + 1, bytes.end());
      continue;
    }
    if (!first_error.empty()) continue;
    std::vector<PlanRun> theirs = unpack(bytes, r);
    runs.insert(runs.end(), theirs.begin(), theirs.end());
  }
  if (!first_error.empty()) throw InputError(first_error);
  return assemblePlanBenchmark(
      set, config, std::move(runs),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

#endif

}  // namespace hybridnav::bench
