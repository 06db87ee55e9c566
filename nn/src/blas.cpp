// The float GEMM kernel in use: selection by name, the environment default, and dispatch.
#include "hybridnav/nn/blas.hpp"

#include <atomic>
#include <cstdlib>
#include <mutex>

#include "gemm.hpp"
#include "hybridnav/core/error.hpp"

namespace hybridnav::nn {
namespace {

struct Kernel {
  const char* name;
  detail::SgemmFn sgemm;
  std::string (*describe)();
  bool (*available)();  ///< false when its library cannot be loaded on this machine
};

bool always() {
  return true;
}

// Fastest first (docs/learning.md, "Learning: TD3 in Eigen"): the first entry is the build's
// "auto".
constexpr Kernel kKernels[] = {
#ifdef HYBRIDNAV_HAVE_ONEDNN
    {"onednn", detail::onednnSgemm, detail::onednnDescription, always},
#endif
#ifdef HYBRIDNAV_HAVE_LIBXSMM
    {"libxsmm", detail::libxsmmSgemm, detail::libxsmmDescription, always},
#endif
    {"openblas", detail::openblasSgemm, detail::openblasDescription, always},
#ifdef HYBRIDNAV_HAVE_BLIS
    {"blis", detail::blisSgemm, detail::blisDescription, detail::blisAvailable},
#endif
};

const Kernel* find(const std::string& name) {
  if (name == "auto") return &kKernels[0];  // never BLIS, the one that may fail to load
  for (const Kernel& k : kKernels)
    if (name == k.name && k.available()) return &k;
  return nullptr;
}

std::atomic<const Kernel*> g_kernel{nullptr};

const Kernel& current() {
  const Kernel* k = g_kernel.load(std::memory_order_acquire);
  if (k) return *k;
  static std::once_flag once;
  std::call_once(once, [] {
    const char* env = std::getenv("HYBRIDNAV_GEMM");
    const Kernel* chosen = env ? find(env) : nullptr;
    const Kernel* expected = nullptr;
    g_kernel.compare_exchange_strong(expected, chosen ? chosen : &kKernels[0]);
  });
  return *g_kernel.load(std::memory_order_acquire);
}

}  // namespace

std::vector<std::string> gemmKernels() {
  std::vector<std::string> names;
  for (const Kernel& k : kKernels)
    if (k.available()) names.emplace_back(k.name);
  return names;
}

std::string gemmKernel() {
  return current().name;
}

void setGemmKernel(const std::string& name) {
  const Kernel* k = find(name);
  if (!k) {
    std::string list = "auto";
    for (const std::string& known : gemmKernels()) list += ", " + known;
    throw core::InputError("gemm kernel: unknown or not built '" + name + "' (available: " + list +
                           ")");
  }
  current();  // the environment default is settled first, so it cannot override this choice
  g_kernel.store(k, std::memory_order_release);
}

std::string gemmKernelDescription() {
  return current().describe();
}

void setBlasThreads(int threads) {
  detail::openblasSetThreads(threads);
#ifdef HYBRIDNAV_HAVE_ONEDNN
  detail::onednnSetThreads(threads);
#endif
#ifdef HYBRIDNAV_HAVE_BLIS
  detail::blisSetThreads(threads);
#endif
#ifdef HYBRIDNAV_HAVE_LIBXSMM
  detail::libxsmmSetThreads(threads);
#endif
}

int blasThreads() {
  return detail::openblasThreads();
}

std::string blasCoreName() {
  return detail::openblasCoreName();
}

namespace detail {

void gemm(bool trans_a, bool trans_b, int m, int n, int k, float alpha, const float* a, int lda,
          const float* b, int ldb, float beta, float* c, int ldc) {
  current().sgemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}

void gemm(bool trans_a, bool trans_b, int m, int n, int k, double alpha, const double* a, int lda,
          const double* b, int ldb, double beta, double* c, int ldc) {
  openblasDgemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}

}  // namespace detail
}  // namespace hybridnav::nn
