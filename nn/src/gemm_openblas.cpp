// OpenBLAS glue: its thread policy and the single and double precision products.
#include <cblas.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "gemm.hpp"

namespace hybridnav::nn::detail {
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

void openblasSgemm(bool trans_a, bool trans_b, int m, int n, int k, float alpha, const float* a,
                   int lda, const float* b, int ldb, float beta, float* c, int ldc) {
  configureOnce();
  cblas_sgemm(CblasColMajor, op(trans_a), op(trans_b), m, n, k, alpha, a, lda, b, ldb, beta, c,
              ldc);
}

void openblasDgemm(bool trans_a, bool trans_b, int m, int n, int k, double alpha, const double* a,
                   int lda, const double* b, int ldb, double beta, double* c, int ldc) {
  configureOnce();
  cblas_dgemm(CblasColMajor, op(trans_a), op(trans_b), m, n, k, alpha, a, lda, b, ldb, beta, c,
              ldc);
}

void openblasSetThreads(int threads) {
  configureOnce();
  openblas_set_num_threads(std::max(1, threads));
}

int openblasThreads() {
  configureOnce();
  return openblas_get_num_threads();
}

std::string openblasDescription() {
  const char* config = openblas_get_config();  // "OpenBLAS 0.3.21 DYNAMIC_ARCH ..."
  std::string version = config ? config : "";
  const std::string prefix = "OpenBLAS ";
  if (version.rfind(prefix, 0) == 0) version = version.substr(prefix.size());
  version = version.substr(0, version.find(' '));
  return "openblas " + version + " (" + openblasCoreName() + ")";
}

std::string openblasCoreName() {
  return openblas_get_corename();
}

}  // namespace hybridnav::nn::detail
