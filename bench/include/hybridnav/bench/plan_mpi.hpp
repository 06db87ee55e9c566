#pragma once

#include <optional>

#include "hybridnav/bench/plan_benchmark.hpp"

namespace hybridnav::bench {

/// \brief The number of ranks mpirun started this process among, from the launcher's
/// environment (OpenMPI's OMPI_COMM_WORLD_SIZE, else PMI_SIZE); 1 outside mpirun.
int mpiLaunchSize();

/// \brief A planning benchmark sharded over the ranks of MPI_COMM_WORLD (MPI initialised, e.g.
/// by learning::MpiSession): rank r of K runs every planner on the scenarios s with
/// s % K == r (runPlanQueries, config.jobs threads per rank) and sends its runs to rank 0,
/// which assembles the result of the whole set: the same runs as runPlanBenchmark, since each
/// query's seed depends only on the base seed and the scenario. Returns the result on rank 0,
/// nullopt on the others. An error on any rank reaches rank 0, which rethrows it as
/// InputError naming the rank. InputError when this build has no MPI.
std::optional<PlanBenchResult> runPlanBenchmarkMpi(const ScenarioSet& set,
                                                   const PlanBenchConfig& config,
                                                   const PlanProgress& progress = {});

}  // namespace hybridnav::bench
