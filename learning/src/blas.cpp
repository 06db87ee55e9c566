// OpenBLAS glue: thread policy and the two GEMM entry points the networks use.
#include <cblas.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "gemm.hpp"
#include "hybridnav/learning/blas.hpp"

namespace hybridnav::learning {
namespace {

void configureOnce() {
  static const bool configured = [] {
    if (std::getenv("OPENBLAS_NUM_THREADS") == nullptr) openblas_set_num_threads(1);
    return true;
  }();
  (void)configured;
}

CBLAS_TRANSPOSE op(bool trans) {
  return trans ? CblasTrans : CblasNoTrans;
}

}  // namespace

void setBlasThreads(int threads) {
  configureOnce();
  openblas_set_num_threads(std::max(1, threads));
}

int blasThreads() {
  configureOnce();
  return openblas_get_num_threads();
}

std::string blasCoreName() {
  return openblas_get_corename();
}

namespace detail {

void gemm(bool trans_a, bool trans_b, int m, int n, int k, float alpha, const float* a, int lda,
          const float* b, int ldb, float beta, float* c, int ldc) {
  configureOnce();
  cblas_sgemm(CblasColMajor, op(trans_a), op(trans_b), m, n, k, alpha, a, lda, b, ldb, beta, c,
              ldc);
}

void gemm(bool trans_a, bool trans_b, int m, int n, int k, double alpha, const double* a, int lda,
          const double* b, int ldb, double beta, double* c, int ldc) {
  configureOnce();
  cblas_dgemm(CblasColMajor, op(trans_a), op(trans_b), m, n, k, alpha, a, lda, b, ldb, beta, c,
              ldc);
}

}  // namespace detail
}  // namespace hybridnav::learning
