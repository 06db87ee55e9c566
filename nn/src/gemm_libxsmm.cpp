// libxsmm glue: its tiled sgemm for the column-major products of the networks.
//
// libxsmm generates its kernels at run time for the CPU it finds (JIT: AVX-512, AVX2, SSE).
// A direct libxsmm_sgemm only JIT-compiles products up to M*N*K = 64^3 and hands larger ones
// to the BLAS it is linked with (here OpenBLAS), so the update's 800 x 600 layers would not
// run on libxsmm code at all. libxsmm_sgemm_omp (libxsmmext) tiles a large product into JIT
// kernels; with an OpenMP team of one per calling thread it runs on that thread alone.
#include <libxsmm.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <string>

#include "gemm.hpp"

#ifndef HYBRIDNAV_LIBXSMM_VERSION
#define HYBRIDNAV_LIBXSMM_VERSION ""
#endif

namespace hybridnav::nn::detail {
namespace {

std::atomic<int> g_threads{1};

void configureThread() {
  static const bool initialised = [] {
    libxsmm_init();
    return true;
  }();
  (void)initialised;
  thread_local int configured = 0;
  const int wanted = g_threads.load(std::memory_order_relaxed);
  if (configured != wanted) {
    omp_set_num_threads(wanted);
    configured = wanted;
  }
}

}  // namespace

void libxsmmSgemm(bool trans_a, bool trans_b, int m, int n, int k, float alpha, const float* a,
                  int lda, const float* b, int ldb, float beta, float* c, int ldc) {
  configureThread();
  const char ta = trans_a ? 'T' : 'N';
  const char tb = trans_b ? 'T' : 'N';
  const libxsmm_blasint mm = m, nn = n, kk = k, la = lda, lb = ldb, lc = ldc;
  libxsmm_sgemm_omp(&ta, &tb, &mm, &nn, &kk, &alpha, a, &la, b, &lb, &beta, c, &lc);
}

void libxsmmSetThreads(int threads) {
  g_threads.store(std::max(1, threads), std::memory_order_relaxed);
}

std::string libxsmmDescription() {
  configureThread();
  const char* arch = libxsmm_get_target_arch();
  return std::string("libxsmm ") + HYBRIDNAV_LIBXSMM_VERSION + " (" + (arch ? arch : "?") + ")";
}

}  // namespace hybridnav::nn::detail
