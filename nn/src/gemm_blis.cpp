// BLIS glue: its typed sgemm for the column-major products of the networks.
//
// BLIS is opened at run time with RTLD_LOCAL rather than linked: libblis also exports
// cblas_sgemm and sgemm_, which would otherwise shadow OpenBLAS's for the "openblas" kernel.
// Debian's BLIS is the "x86_64" configuration family, which picks its sub-configuration
// (haswell, zen, skx, ...) from the CPU at run time. When the library cannot be opened the
// kernel reports itself unavailable and the dispatcher never selects it.
#include <blis.h>
#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <string>

#include "gemm.hpp"
#include "hybridnav/core/error.hpp"

#ifndef HYBRIDNAV_BLIS_SONAME
#define HYBRIDNAV_BLIS_SONAME "libblis.so.4"
#endif

namespace hybridnav::nn::detail {
namespace {

using SgemmT = void (*)(trans_t, trans_t, dim_t, dim_t, dim_t, float*, float*, inc_t, inc_t, float*,
                        inc_t, inc_t, float*, float*, inc_t, inc_t);
using SetThreadsT = void (*)(dim_t);
using ArchIdT = arch_t (*)();
using ArchStringT = char* (*)(arch_t);
using VersionT = char* (*)();

struct Blis {
  void* handle = nullptr;
  SgemmT sgemm = nullptr;
  SetThreadsT set_threads = nullptr;
  ArchIdT arch_id = nullptr;
  ArchStringT arch_string = nullptr;
  VersionT version = nullptr;
};

template <typename Fn>
Fn symbol(void* handle, const char* name) {
  return reinterpret_cast<Fn>(dlsym(handle, name));
}

const Blis& blis() {
  static const Blis lib = [] {
    Blis b;
    b.handle = dlopen(HYBRIDNAV_BLIS_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!b.handle) return b;
    b.sgemm = symbol<SgemmT>(b.handle, "bli_sgemm");
    b.set_threads = symbol<SetThreadsT>(b.handle, "bli_thread_set_num_threads");
    b.arch_id = symbol<ArchIdT>(b.handle, "bli_arch_query_id");
    b.arch_string = symbol<ArchStringT>(b.handle, "bli_arch_string");
    b.version = symbol<VersionT>(b.handle, "bli_info_get_version_str");
    if (!b.sgemm || !b.set_threads) b.sgemm = nullptr;
    return b;
  }();
  return lib;
}

std::atomic<int> g_threads{1};

void configureThread() {
  thread_local int configured = 0;
  const int wanted = g_threads.load(std::memory_order_relaxed);
  if (configured != wanted) {
    blis().set_threads(wanted);
    configured = wanted;
  }
}

}  // namespace

bool blisAvailable() {
  return blis().sgemm != nullptr;
}

void blisSgemm(bool trans_a, bool trans_b, int m, int n, int k, float alpha, const float* a,
               int lda, const float* b, int ldb, float beta, float* c, int ldc) {
  if (!blisAvailable())
    throw core::InputError(std::string("gemm kernel blis: cannot open ") + HYBRIDNAV_BLIS_SONAME);
  configureThread();
  // bli_sgemm takes non-const pointers but reads A and B only; strides: rows 1, columns ld.
  blis().sgemm(trans_a ? BLIS_TRANSPOSE : BLIS_NO_TRANSPOSE,
               trans_b ? BLIS_TRANSPOSE : BLIS_NO_TRANSPOSE, m, n, k, &alpha, const_cast<float*>(a),
               1, lda, const_cast<float*>(b), 1, ldb, &beta, c, 1, ldc);
}

void blisSetThreads(int threads) {
  g_threads.store(std::max(1, threads), std::memory_order_relaxed);
}

std::string blisDescription() {
  const Blis& b = blis();
  if (!b.sgemm) return std::string("blis (not available: ") + HYBRIDNAV_BLIS_SONAME + ")";
  std::string text = "blis";
  if (b.version) text += std::string(" ") + b.version();
  if (b.arch_id && b.arch_string) text += std::string(" (") + b.arch_string(b.arch_id()) + ")";
  return text;
}

}  // namespace hybridnav::nn::detail
