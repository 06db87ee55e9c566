#pragma once

#include <string>

namespace hybridnav::learning {

/// \brief Sets the number of OpenBLAS threads used by the network matrix products.
///
/// The learning module runs one BLAS thread per calling thread by default: on first use it
/// calls openblas_set_num_threads(1) unless the environment variable OPENBLAS_NUM_THREADS is
/// set, in which case OpenBLAS keeps the count it read from there. Parallel work (several
/// training workers, benchmark runners) should stay at one BLAS thread each.
void setBlasThreads(int threads);

/// \brief The number of threads OpenBLAS currently uses.
int blasThreads();

/// \brief The CPU kernel OpenBLAS selected at run time, e.g. "Haswell" or "Cooperlake".
///
/// OpenBLAS honours OPENBLAS_CORETYPE; on AVX-512 machines forcing "Haswell" roughly halves
/// the single-thread GEMM throughput, so benchmark reports should name the core.
std::string blasCoreName();

}  // namespace hybridnav::learning
