// oneDNN glue: its sgemm (row-major) for the column-major products of the networks.
//
// oneDNN chooses its code path from the CPU at run time (AVX-512, AVX2, SSE4.1) and threads
// with OpenMP; every calling thread keeps its own OpenMP team size, set here on first use.
#include <dnnl.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <string>

#include "gemm.hpp"

namespace hybridnav::nn::detail {
namespace {

std::atomic<int> g_threads{1};

void configureThread() {
  thread_local int configured = 0;
  const int wanted = g_threads.load(std::memory_order_relaxed);
  if (configured != wanted) {
    omp_set_num_threads(wanted);
    configured = wanted;
  }
}

const char* isaName(dnnl_cpu_isa_t isa) {
  switch (isa) {
    case dnnl_cpu_isa_sse41:
      return "sse41";
    case dnnl_cpu_isa_avx:
      return "avx";
    case dnnl_cpu_isa_avx2:
      return "avx2";
    case dnnl_cpu_isa_avx512_mic:
      return "avx512_mic";
    case dnnl_cpu_isa_avx512_mic_4ops:
      return "avx512_mic_4ops";
    case dnnl_cpu_isa_avx512_core:
      return "avx512_core";
    case dnnl_cpu_isa_avx512_core_vnni:
      return "avx512_core_vnni";
    case dnnl_cpu_isa_avx512_core_bf16:
      return "avx512_core_bf16";
    case dnnl_cpu_isa_avx512_core_amx:
      return "avx512_core_amx";
    case dnnl_cpu_isa_avx2_vnni:
      return "avx2_vnni";
    default:
      return "reference";
  }
}

}  // namespace

void onednnSgemm(bool trans_a, bool trans_b, int m, int n, int k, float alpha, const float* a,
                 int lda, const float* b, int ldb, float beta, float* c, int ldc) {
  configureThread();
  // Column-major C = op(A) op(B) is row-major C^T = op(B)^T op(A)^T over the same memory.
  dnnl_sgemm(trans_b ? 'T' : 'N', trans_a ? 'T' : 'N', n, m, k, alpha, b, ldb, a, lda, beta, c,
             ldc);
}

void onednnSetThreads(int threads) {
  g_threads.store(std::max(1, threads), std::memory_order_relaxed);
}

std::string onednnDescription() {
  const dnnl_version_t* v = dnnl_version();
  return "onednn " + std::to_string(v->major) + "." + std::to_string(v->minor) + "." +
         std::to_string(v->patch) + " (" + isaName(dnnl_get_effective_cpu_isa()) + ")";
}

}  // namespace hybridnav::nn::detail
