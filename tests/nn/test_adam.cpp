#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/nn/adam.hpp"

using namespace hybridnav::nn;
using hybridnav::core::InputError;

TEST(Adam, TwoStepsMatchTheHandComputedPyTorchUpdate) {
  // lr 0.1, PyTorch betas and eps. Step 1: m = 0.1 g, v = 0.001 g^2, both bias corrections
  // cancel: p -= 0.1 * g / (|g| + eps), so 1 -> 0.9. Step 2 (g = -1): m = -0.055,
  // v = 0.00124975, p -= 0.1 / 0.19 * m / (sqrt(v) / sqrt(0.001999) + eps) = 0.93661035.
  // The second parameter sees -0.04 times the same gradients: Adam is scale invariant.
  Adam adam(2, {0.1, 0.9, 0.999, 1e-8});
  Eigen::VectorXf p(2);
  p << 1.0f, -2.0f;
  adam.step(p, Eigen::Vector2f(0.5f, -0.02f));
  EXPECT_NEAR(p[0], 0.9f, 1e-6f);
  EXPECT_NEAR(p[1], -1.9f, 1e-6f);
  adam.step(p, Eigen::Vector2f(-1.0f, 0.04f));
  EXPECT_NEAR(p[0], 0.93661035f, 1e-6f);
  EXPECT_NEAR(p[1], -1.93661039f, 1e-6f);
  EXPECT_EQ(adam.steps(), 2);
  EXPECT_NEAR(adam.firstMoment()[0], -0.055f, 1e-7f);
  EXPECT_NEAR(adam.secondMoment()[0], 0.00124975f, 1e-9f);
}

TEST(Adam, EpsilonIsAddedAfterTheBiasCorrectedRoot) {
  // With g = 1e-8, sqrt(v_hat) = 1e-8 = eps, so the first step is lr * g / (g + eps) = lr / 2.
  Adam adam(1, {1.0, 0.9, 0.999, 1e-8});
  Eigen::VectorXf p = Eigen::VectorXf::Zero(1);
  adam.step(p, Eigen::VectorXf::Constant(1, 1e-8f));
  EXPECT_NEAR(p[0], -0.5f, 1e-4f);
}

TEST(Adam, MinimisesAQuadratic) {
  Adam adam(3, {0.05});
  Eigen::VectorXf p = Eigen::VectorXf::Zero(3);
  const Eigen::Vector3f target(1.0f, -2.0f, 0.5f);
  for (int i = 0; i < 2000; ++i) adam.step(p, 2.0f * (p - target));
  EXPECT_LT((p - target).norm(), 1e-3f);
}

TEST(Adam, RejectsBadConfigAndSizes) {
  EXPECT_THROW(Adam(3, {0.1, 1.0}), InputError);
  EXPECT_THROW(Adam(3, {0.1, 0.9, 0.999, 0.0}), InputError);
  Adam adam(3);
  Eigen::VectorXf p = Eigen::VectorXf::Zero(4);
  EXPECT_THROW(adam.step(p, Eigen::VectorXf::Zero(4)), InputError);
  EXPECT_THROW(adam.setState(Eigen::VectorXf::Zero(2), Eigen::VectorXf::Zero(3), 1), InputError);
}

TEST(Polyak, MovesTargetTauOfTheWayToSource) {
  Eigen::VectorXf target(3), source(3);
  target << 1.0f, 2.0f, -4.0f;
  source << 3.0f, 2.0f, 6.0f;
  polyak(target, source, 0.25f);
  EXPECT_FLOAT_EQ(target[0], 1.5f);
  EXPECT_FLOAT_EQ(target[1], 2.0f);
  EXPECT_FLOAT_EQ(target[2], -1.5f);
  polyak(target, source, 1.0f);
  EXPECT_EQ(target, source);
}

TEST(Polyak, AveragesNetworksAndRejectsShapeMismatch) {
  hybridnav::core::Rng rng(3);
  Mlp source(4, mlpLayers({8}, 2), rng);
  Mlp target(4, mlpLayers({8}, 2), rng);
  const Eigen::VectorXf expected = 0.1f * source.params() + 0.9f * target.params();
  polyak(target, source, 0.1f);
  EXPECT_LT((target.params() - expected).cwiseAbs().maxCoeff(), 1e-7f);
  Mlp other(4, mlpLayers({9}, 2));
  EXPECT_THROW(polyak(other, source, 0.1f), InputError);
}

TEST(Adam, EveryElementFollowsTheScalarFormula) {
  // 1003 elements: vector lanes and the scalar tail must agree with a plain float loop.
  const int n = 1003;
  hybridnav::core::Rng rng(5);
  Eigen::VectorXf p(n), g(n);
  for (int i = 0; i < n; ++i) p[i] = static_cast<float>(rng.normal());
  std::vector<float> ref(p.data(), p.data() + n), m(n, 0.0f), v(n, 0.0f);
  Adam adam(n, {0.01});
  for (int t = 1; t <= 3; ++t) {
    for (int i = 0; i < n; ++i) g[i] = static_cast<float>(rng.normal());
    adam.step(p, g);
    const float step_size = static_cast<float>(0.01 / (1.0 - std::pow(0.9, t)));
    const float bc2_sqrt = static_cast<float>(std::sqrt(1.0 - std::pow(0.999, t)));
    for (int i = 0; i < n; ++i) {
      m[i] += 0.1f * (g[i] - m[i]);
      v[i] = 0.999f * v[i] + 0.001f * g[i] * g[i];
      ref[i] -= step_size * m[i] / (std::sqrt(v[i]) / bc2_sqrt + 1e-8f);
    }
  }
  for (int i = 0; i < n; ++i) EXPECT_FLOAT_EQ(p[i], ref[i]) << i;
}

// Split over a pool, the elementwise updates give the same bits as in one call, for sizes
// around the split's block edges and a tail that is not a whole 8-float block.
TEST(Adam, APoolGivesTheSameBitsAsOneCall) {
  WorkerPool pool(3);
  for (const Eigen::Index n :
       {Eigen::Index(100), Eigen::Index(8192 * 3 + 5), Eigen::Index(70001)}) {
    Eigen::VectorXf p0 = Eigen::VectorXf::LinSpaced(n, -1.0f, 1.0f);
    Eigen::VectorXf p1 = p0;
    Eigen::VectorXf g = Eigen::VectorXf::LinSpaced(n, 0.5f, -0.25f).array().sin().matrix();
    Adam a(n), b(n);
    for (int s = 0; s < 3; ++s) {
      a.step(p0, g);
      b.step(p1, g, &pool);
    }
    ASSERT_EQ(0, std::memcmp(p0.data(), p1.data(), sizeof(float) * n)) << n;
    ASSERT_EQ(0, std::memcmp(a.secondMoment().data(), b.secondMoment().data(), sizeof(float) * n));
    Eigen::VectorXf t0 = g, t1 = g;
    polyak(t0, p0, 0.005f);
    polyak(t1, p0, 0.005f, &pool);
    ASSERT_EQ(0, std::memcmp(t0.data(), t1.data(), sizeof(float) * n)) << n;
    EXPECT_NE(t0, g);  // the averaging moved the target
  }
}
