// Adam as torch.optim.Adam's single-tensor path, and Polyak averaging.
#include "hybridnav/nn/adam.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hybridnav/core/error.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define HYBRIDNAV_ADAM_AVX2 1
#endif

namespace hybridnav::nn {

using core::InputError;

namespace {

struct AdamScalars {
  float step_size, bc2_sqrt, w1, b2, w2, eps;
};

/// The update in Eigen (SSE2 at the default flags); blocks stay in L1 so that the four
/// vectors are streamed from memory once.
void adamEigen(float* p, const float* g, float* m, float* v, Eigen::Index size,
               const AdamScalars& k) {
  constexpr Eigen::Index kBlock = 2048;
  for (Eigen::Index start = 0; start < size; start += kBlock) {
    const Eigen::Index n = std::min(kBlock, size - start);
    Eigen::Map<const Eigen::ArrayXf> gb(g + start, n);
    Eigen::Map<Eigen::ArrayXf> mb(m + start, n), vb(v + start, n), pb(p + start, n);
    mb += k.w1 * (gb - mb);
    vb = k.b2 * vb + k.w2 * gb * gb;
    pb -= k.step_size * mb / (vb.sqrt() / k.bc2_sqrt + k.eps);
  }
}

#ifdef HYBRIDNAV_ADAM_AVX2
/// The same operations in the same order, eight lanes wide; chosen at run time on CPUs with
/// AVX2, so results are bit-identical to adamEigen. No Eigen code is compiled for AVX here.
__attribute__((target("avx2"))) void adamAvx2(float* p, const float* g, float* m, float* v,
                                              Eigen::Index size, const AdamScalars& k) {
  const __m256 w1 = _mm256_set1_ps(k.w1), b2 = _mm256_set1_ps(k.b2), w2 = _mm256_set1_ps(k.w2);
  const __m256 eps = _mm256_set1_ps(k.eps), step = _mm256_set1_ps(k.step_size);
  const __m256 bc2 = _mm256_set1_ps(k.bc2_sqrt);
  Eigen::Index i = 0;
  for (; i + 8 <= size; i += 8) {
    const __m256 gi = _mm256_loadu_ps(g + i);
    __m256 mi = _mm256_loadu_ps(m + i);
    __m256 vi = _mm256_loadu_ps(v + i);
    mi = _mm256_add_ps(mi, _mm256_mul_ps(w1, _mm256_sub_ps(gi, mi)));
    vi = _mm256_add_ps(_mm256_mul_ps(b2, vi), _mm256_mul_ps(_mm256_mul_ps(w2, gi), gi));
    const __m256 denom = _mm256_add_ps(_mm256_div_ps(_mm256_sqrt_ps(vi), bc2), eps);
    const __m256 pi =
        _mm256_sub_ps(_mm256_loadu_ps(p + i), _mm256_div_ps(_mm256_mul_ps(step, mi), denom));
    _mm256_storeu_ps(m + i, mi);
    _mm256_storeu_ps(v + i, vi);
    _mm256_storeu_ps(p + i, pi);
  }
  if (i < size) adamEigen(p + i, g + i, m + i, v + i, size - i, k);
}
#endif

void adamUpdate(float* p, const float* g, float* m, float* v, Eigen::Index size,
                const AdamScalars& k) {
#ifdef HYBRIDNAV_ADAM_AVX2
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return adamAvx2(p, g, m, v, size, k);
#endif
  adamEigen(p, g, m, v, size, k);
}

/// Calls fn(lo, len) over `size` elements: one call without a pool (or for small vectors),
/// else one range per thread, every range but the last a whole number of 8-float blocks, so
/// each element takes the same code path (vector body or scalar tail) as in one call.
template <class Fn>
void splitElementwise(WorkerPool* pool, Eigen::Index size, const Fn& fn) {
  constexpr Eigen::Index kMinPerThread = 8192;  // below this a hand-off costs more than it saves
  const int parts = pool ? static_cast<int>(std::min<Eigen::Index>(
                               pool->threads(), std::max<Eigen::Index>(1, size / kMinPerThread)))
                         : 1;
  if (parts <= 1) return fn(Eigen::Index(0), size);
  const Eigen::Index block = ((size / parts) / 8 + 1) * 8;
  parallelFor(pool, parts, [&](int c) {
    const Eigen::Index lo = std::min<Eigen::Index>(size, c * block);
    const Eigen::Index hi = c == parts - 1 ? size : std::min<Eigen::Index>(size, lo + block);
    if (hi > lo) fn(lo, hi - lo);
  });
}

}  // namespace

void AdamConfig::validate() const {
  if (!(lr >= 0.0) || !std::isfinite(lr))
    throw InputError("adam.lr must be finite and >= 0, got " + std::to_string(lr));
  if (!(beta1 >= 0.0 && beta1 < 1.0))
    throw InputError("adam.beta1 must be in [0, 1), got " + std::to_string(beta1));
  if (!(beta2 >= 0.0 && beta2 < 1.0))
    throw InputError("adam.beta2 must be in [0, 1), got " + std::to_string(beta2));
  if (!(eps > 0.0) || !std::isfinite(eps))
    throw InputError("adam.eps must be finite and > 0, got " + std::to_string(eps));
}

Adam::Adam(Eigen::Index num_params, const AdamConfig& config)
    : config_(config),
      m_(Eigen::VectorXf::Zero(num_params)),
      v_(Eigen::VectorXf::Zero(num_params)) {
  config_.validate();
}

void Adam::step(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grads,
                WorkerPool* pool) {
  if (params.size() != m_.size() || grads.size() != m_.size())
    throw InputError("adam: state has " + std::to_string(m_.size()) + " parameters, got " +
                     std::to_string(params.size()) + " parameters and " +
                     std::to_string(grads.size()) + " gradients");
  ++steps_;
  // Scalars in double as PyTorch forms them in Python, rounded to float for the elementwise math.
  const double t = static_cast<double>(steps_);
  const double bias_correction1 = 1.0 - std::pow(config_.beta1, t);
  const double bias_correction2 = 1.0 - std::pow(config_.beta2, t);
  AdamScalars k;
  k.step_size = static_cast<float>(config_.lr / bias_correction1);
  k.bc2_sqrt = static_cast<float>(std::sqrt(bias_correction2));
  k.w1 = static_cast<float>(1.0 - config_.beta1);
  k.b2 = static_cast<float>(config_.beta2);
  k.w2 = static_cast<float>(1.0 - config_.beta2);
  k.eps = static_cast<float>(config_.eps);
  float* p = params.data();
  const float* g = grads.data();
  float* m = m_.data();
  float* v = v_.data();
  splitElementwise(pool, m_.size(), [&](Eigen::Index lo, Eigen::Index len) {
    adamUpdate(p + lo, g + lo, m + lo, v + lo, len, k);
  });
}

void Adam::setState(Eigen::VectorXf first_moment, Eigen::VectorXf second_moment,
                    std::int64_t steps) {
  if (first_moment.size() != m_.size() || second_moment.size() != m_.size() || steps < 0)
    throw InputError("adam state: expected " + std::to_string(m_.size()) +
                     " moments and steps >= 0, got " + std::to_string(first_moment.size()) + ", " +
                     std::to_string(second_moment.size()) + " and " + std::to_string(steps));
  m_ = std::move(first_moment);
  v_ = std::move(second_moment);
  steps_ = steps;
}

void polyak(Eigen::Ref<Eigen::VectorXf> target, const Eigen::Ref<const Eigen::VectorXf>& source,
            float tau, WorkerPool* pool) {
  if (target.size() != source.size())
    throw InputError("polyak: target has " + std::to_string(target.size()) +
                     " parameters, source " + std::to_string(source.size()));
  splitElementwise(pool, target.size(), [&](Eigen::Index lo, Eigen::Index len) {
    target.segment(lo, len) =
        tau * source.segment(lo, len) + (1.0f - tau) * target.segment(lo, len);
  });
}

void polyak(Mlp& target, const Mlp& source, float tau, WorkerPool* pool) {
  polyak(target.params(), source.params(), tau, pool);
}

}  // namespace hybridnav::nn
