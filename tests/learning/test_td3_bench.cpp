#include <gtest/gtest.h>

#include "hybridnav/learning/blas.hpp"
#include "hybridnav/learning/network.hpp"
#include "hybridnav/learning/td3_bench.hpp"
#include "hybridnav/world/error.hpp"
#include "hybridnav/world/random.hpp"

using namespace hybridnav::learning;

TEST(Td3Bench, CountsTimedUpdatesAndNamesTheBlasCore) {
  const Td3BenchResult r = td3Bench(6, {16, 16}, 8, 0.02);
  EXPECT_GE(r.updates, 4);
  EXPECT_GE(r.seconds, 0.02);
  EXPECT_DOUBLE_EQ(r.updates_per_second, static_cast<double>(r.updates) / r.seconds);
  EXPECT_GT(r.gflops, 0.0);
  EXPECT_FALSE(r.blas_core.empty());
}

TEST(Blas, ThreadCountCanBeSet) {
  const int before = blasThreads();
  setBlasThreads(1);
  EXPECT_EQ(blasThreads(), 1);
  setBlasThreads(before);
}

TEST(Blas, EveryKernelComputesTheSameProductsAsDoublePrecision) {
  // A network's forward and backward under each float kernel against the double network.
  hybridnav::world::Rng rng(4);
  Mlp net(7, mlpLayers({33, 17}, 3, Relu{}, Tanh{}), rng);
  const BasicMlp<double> reference = net.cast<double>();
  Eigen::MatrixXf x(7, 29);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.normal());
  BasicMlp<double> ref = reference;
  const Eigen::MatrixXd want = ref.forward(x.cast<double>());
  const Eigen::MatrixXd dy = Eigen::MatrixXd::Constant(3, 29, 0.25);
  ref.backward(dy);
  ASSERT_FALSE(gemmKernels().empty());
  for (const std::string& name : gemmKernels()) {
    setGemmKernel(name);
    EXPECT_EQ(gemmKernel(), name);
    EXPECT_EQ(gemmKernelDescription().rfind(name + " ", 0), 0u) << gemmKernelDescription();
    const Eigen::MatrixXf got = net.forward(x);
    EXPECT_LT((got.cast<double>() - want).cwiseAbs().maxCoeff(), 1e-5) << name;
    net.backward(dy.cast<float>());
    EXPECT_LT((net.grads().cast<double>() - ref.grads()).cwiseAbs().maxCoeff(), 1e-4) << name;
  }
  setGemmKernel("auto");
  EXPECT_EQ(gemmKernel(), gemmKernels().front());
  EXPECT_THROW(setGemmKernel("reference-blas"), hybridnav::world::InputError);
}

TEST(Blas, EveryKernelAgreesOnProductsTooLargeForSmallMatrixCode) {
  // An 800 -> 600 layer at batch 40: the update's largest products (libxsmm tiles them, the
  // others block them), forward and both gradients, against the double network.
  hybridnav::world::Rng rng(5);
  Mlp net(800, mlpLayers({}, 600), rng);
  BasicMlp<double> ref = net.cast<double>();
  Eigen::MatrixXf x(800, 40);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.normal());
  const Eigen::MatrixXd want = ref.forward(x.cast<double>());
  Eigen::MatrixXd dy(600, 40);
  for (Eigen::Index i = 0; i < dy.size(); ++i) dy.data()[i] = rng.normal();
  ref.backward(dy);
  const Eigen::MatrixXd want_dx = ref.inputGradient(dy);
  for (const std::string& name : gemmKernels()) {
    setGemmKernel(name);
    const Eigen::MatrixXf got = net.forward(x);
    EXPECT_LT((got.cast<double>() - want).cwiseAbs().maxCoeff(), 1e-3) << name;
    net.backward(dy.cast<float>());
    EXPECT_LT((net.grads().cast<double>() - ref.grads()).cwiseAbs().maxCoeff(), 1e-3) << name;
    const Eigen::MatrixXf dx = net.inputGradient(dy.cast<float>());
    EXPECT_LT((dx.cast<double>() - want_dx).cwiseAbs().maxCoeff(), 1e-3) << name;
  }
  setGemmKernel("auto");
}
