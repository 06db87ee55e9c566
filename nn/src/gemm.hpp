// Private: the column-major GEMM entry points of the networks and the kernels behind them.
// Keeps cblas.h, dnnl.h, blis.h and libxsmm.h out of the public headers.
#pragma once

#include <string>

namespace hybridnav::nn::detail {

/// \brief C = alpha op(A) op(B) + beta C, all column-major; op(A) is m x k, op(B) k x n.
/// Float products go to the kernel selected by setGemmKernel(); double ones to OpenBLAS.
void gemm(bool trans_a, bool trans_b, int m, int n, int k, float alpha, const float* a, int lda,
          const float* b, int ldb, float beta, float* c, int ldc);
void gemm(bool trans_a, bool trans_b, int m, int n, int k, double alpha, const double* a, int lda,
          const double* b, int ldb, double beta, double* c, int ldc);

/// \brief A float GEMM kernel with the signature of gemm().
using SgemmFn = void (*)(bool, bool, int, int, int, float, const float*, int, const float*, int,
                         float, float*, int);

// OpenBLAS (gemm_openblas.cpp).
void openblasSgemm(bool trans_a, bool trans_b, int m, int n, int k, float alpha, const float* a,
                   int lda, const float* b, int ldb, float beta, float* c, int ldc);
void openblasDgemm(bool trans_a, bool trans_b, int m, int n, int k, double alpha, const double* a,
                   int lda, const double* b, int ldb, double beta, double* c, int ldc);
void openblasSetThreads(int threads);
int openblasThreads();
std::string openblasDescription();
std::string openblasCoreName();

#ifdef HYBRIDNAV_HAVE_ONEDNN
// oneDNN (gemm_onednn.cpp).
void onednnSgemm(bool trans_a, bool trans_b, int m, int n, int k, float alpha, const float* a,
                 int lda, const float* b, int ldb, float beta, float* c, int ldc);
void onednnSetThreads(int threads);
std::string onednnDescription();
#endif

#ifdef HYBRIDNAV_HAVE_BLIS
// BLIS, opened at run time (gemm_blis.cpp); blisAvailable() is false when it cannot be opened.
bool blisAvailable();
void blisSgemm(bool trans_a, bool trans_b, int m, int n, int k, float alpha, const float* a,
               int lda, const float* b, int ldb, float beta, float* c, int ldc);
void blisSetThreads(int threads);
std::string blisDescription();
#endif

#ifdef HYBRIDNAV_HAVE_LIBXSMM
// libxsmm's tiled JIT sgemm (gemm_libxsmm.cpp).
void libxsmmSgemm(bool trans_a, bool trans_b, int m, int n, int k, float alpha, const float* a,
                  int lda, const float* b, int ldb, float beta, float* c, int ldc);
void libxsmmSetThreads(int threads);
std::string libxsmmDescription();
#endif

}  // namespace hybridnav::nn::detail
