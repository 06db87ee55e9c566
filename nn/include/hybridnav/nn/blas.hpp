#pragma once

#include <string>
#include <vector>

namespace hybridnav::nn {

/// \brief The float matrix-product kernels compiled into this build, fastest first on the
/// CPUs measured (docs/learning.md, "Learning: TD3 in Eigen"): "onednn" (oneDNN's sgemm, which
/// picks its own ISA at run time, AVX-512 down to SSE4.1) when the build found oneDNN, then
/// "openblas" (cblas_sgemm, whose kernel OPENBLAS_CORETYPE can force). The double-precision
/// products of gradient checks always use OpenBLAS.
std::vector<std::string> gemmKernels();

/// \brief The kernel the networks' float products use now.
///
/// On first use it is the environment variable HYBRIDNAV_GEMM if set (a name of
/// gemmKernels(), or "auto"), otherwise "auto": the build's default, the first of
/// gemmKernels(). An unknown name in the environment falls back to "auto".
std::string gemmKernel();

/// \brief Selects the float kernel for every thread: "auto" or a name of gemmKernels();
/// throws core::InputError listing the available ones otherwise. Results differ between
/// kernels in the last bits, so a bit-exact rerun needs the same kernel (and CPU).
void setGemmKernel(const std::string& name);

/// \brief The kernel in use with its version and the code path it chose on this CPU, e.g.
/// "onednn 2.6.3 (avx512_core_bf16)" or "openblas 0.3.21 (Haswell)".
std::string gemmKernelDescription();

/// \brief Sets the number of threads each matrix product may use (OpenBLAS's pool and
/// oneDNN's OpenMP team of the calling thread).
///
/// The learning module runs one thread per calling thread by default: parallel work (rollout
/// workers, benchmark runners) already keeps the cores busy. OpenBLAS keeps the count of
/// OPENBLAS_NUM_THREADS when that variable is set.
void setBlasThreads(int threads);

/// \brief The number of threads OpenBLAS currently uses.
int blasThreads();

/// \brief The CPU kernel OpenBLAS selected at run time, e.g. "Haswell" or "Cooperlake".
///
/// OpenBLAS honours OPENBLAS_CORETYPE; on AVX-512 machines forcing "Haswell" roughly halves
/// the single-thread GEMM throughput, so benchmark reports should name the core.
std::string blasCoreName();

}  // namespace hybridnav::nn
