#include <gtest/gtest.h>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/algorithms/td3_bench.hpp"
#include "hybridnav/nn/blas.hpp"
#include "hybridnav/nn/network.hpp"

using namespace hybridnav::learning;
namespace nn = hybridnav::nn;

TEST(Td3Bench, CountsTimedUpdatesAndNamesTheBlasCore) {
  const Td3BenchResult r = td3Bench(6, {16, 16}, 8, 0.02);
  EXPECT_GE(r.updates, 4);
  EXPECT_GE(r.seconds, 0.02);
  EXPECT_DOUBLE_EQ(r.updates_per_second, static_cast<double>(r.updates) / r.seconds);
  EXPECT_GT(r.gflops, 0.0);
  EXPECT_FALSE(r.blas_core.empty());
}

TEST(Blas, ThreadCountCanBeSet) {
  const int before = nn::blasThreads();
  nn::setBlasThreads(1);
  EXPECT_EQ(nn::blasThreads(), 1);
  nn::setBlasThreads(before);
}

TEST(Blas, EveryKernelComputesTheSameProductsAsDoublePrecision) {
  // A network's forward and backward under each float kernel against the double network.
  hybridnav::core::Rng rng(4);
  nn::Mlp net(7, nn::mlpLayers({33, 17}, 3, nn::Relu{}, nn::Tanh{}), rng);
  const nn::BasicMlp<double> reference = net.cast<double>();
  Eigen::MatrixXf x(7, 29);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.normal());
  nn::BasicMlp<double> ref = reference;
  const Eigen::MatrixXd want = ref.forward(x.cast<double>());
  const Eigen::MatrixXd dy = Eigen::MatrixXd::Constant(3, 29, 0.25);
  ref.backward(dy);
  ASSERT_FALSE(nn::gemmKernels().empty());
  for (const std::string& name : nn::gemmKernels()) {
    nn::setGemmKernel(name);
    EXPECT_EQ(nn::gemmKernel(), name);
    EXPECT_EQ(nn::gemmKernelDescription().rfind(name + " ", 0), 0u) << nn::gemmKernelDescription();
    const Eigen::MatrixXf got = net.forward(x);
    EXPECT_LT((got.cast<double>() - want).cwiseAbs().maxCoeff(), 1e-5) << name;
    net.backward(dy.cast<float>());
    EXPECT_LT((net.grads().cast<double>() - ref.grads()).cwiseAbs().maxCoeff(), 1e-4) << name;
  }
  nn::setGemmKernel("auto");
  EXPECT_EQ(nn::gemmKernel(), nn::gemmKernels().front());
  EXPECT_THROW(nn::setGemmKernel("reference-blas"), hybridnav::core::InputError);
}

TEST(Blas, EveryKernelAgreesOnProductsTooLargeForSmallMatrixCode) {
  // An 800 -> 600 layer at batch 40: the update's largest products (libxsmm tiles them, the
  // others block them), forward and both gradients, against the double network.
  hybridnav::core::Rng rng(5);
  nn::Mlp net(800, nn::mlpLayers({}, 600), rng);
  nn::BasicMlp<double> ref = net.cast<double>();
  Eigen::MatrixXf x(800, 40);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.normal());
  const Eigen::MatrixXd want = ref.forward(x.cast<double>());
  Eigen::MatrixXd dy(600, 40);
  for (Eigen::Index i = 0; i < dy.size(); ++i) dy.data()[i] = rng.normal();
  ref.backward(dy);
  const Eigen::MatrixXd want_dx = ref.inputGradient(dy);
  for (const std::string& name : nn::gemmKernels()) {
    nn::setGemmKernel(name);
    const Eigen::MatrixXf got = net.forward(x);
    EXPECT_LT((got.cast<double>() - want).cwiseAbs().maxCoeff(), 1e-3) << name;
    net.backward(dy.cast<float>());
    EXPECT_LT((net.grads().cast<double>() - ref.grads()).cwiseAbs().maxCoeff(), 1e-3) << name;
    const Eigen::MatrixXf dx = net.inputGradient(dy.cast<float>());
    EXPECT_LT((dx.cast<double>() - want_dx).cwiseAbs().maxCoeff(), 1e-3) << name;
  }
  nn::setGemmKernel("auto");
}
