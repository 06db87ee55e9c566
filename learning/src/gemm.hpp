// Private: column-major GEMM routed to OpenBLAS. Keeps cblas.h out of the public headers.
#pragma once

namespace hybridnav::learning::detail {

/// \brief C = alpha op(A) op(B) + beta C, all column-major; op(A) is m x k, op(B) k x n.
void gemm(bool trans_a, bool trans_b, int m, int n, int k, float alpha, const float* a, int lda,
          const float* b, int ldb, float beta, float* c, int ldc);
void gemm(bool trans_a, bool trans_b, int m, int n, int k, double alpha, const double* a, int lda,
          const double* b, int ldb, double beta, double* c, int ldc);

}  // namespace hybridnav::learning::detail
