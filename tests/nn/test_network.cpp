#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/nn/network.hpp"
#include "hybridnav/nn/network_io.hpp"

using namespace hybridnav::nn;
using hybridnav::core::InputError;
using hybridnav::core::Rng;

namespace {

using MlpD = BasicMlp<double>;

Eigen::MatrixXd randomMatrix(int rows, int cols, Rng& rng, double scale = 1.0) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = scale * rng.normal();
  return m;
}

/// Loss L = sum(c .* net(x)) so that dL/dy = c.
double loss(MlpD& net, const Eigen::MatrixXd& x, const Eigen::MatrixXd& c) {
  return net.forward(x).cwiseProduct(c).sum();
}

/// Central differences of L against every parameter and every input, in double precision.
void expectGradientsMatchFiniteDifferences(MlpD net, const Eigen::MatrixXd& x, Rng& rng) {
  const Eigen::MatrixXd c = randomMatrix(net.outputDim(), static_cast<int>(x.cols()), rng);
  net.forward(x);
  net.backward(c);
  const Eigen::VectorXd grads = net.grads();
  const Eigen::MatrixXd dx = net.inputGradient(c);
  constexpr double h = 1e-6;
  const auto close = [](double analytic, double numeric) {
    return std::abs(analytic - numeric) <=
           1e-7 + 1e-5 * std::max(std::abs(analytic), std::abs(numeric));
  };
  for (Eigen::Index j = 0; j < net.numParams(); ++j) {
    const double p = net.params()[j];
    net.params()[j] = p + h;
    const double up = loss(net, x, c);
    net.params()[j] = p - h;
    const double down = loss(net, x, c);
    net.params()[j] = p;
    const double numeric = (up - down) / (2 * h);
    EXPECT_PRED2(close, grads[j], numeric) << "parameter " << j;
  }
  Eigen::MatrixXd xp = x;
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double v = x.data()[j];
    xp.data()[j] = v + h;
    const double up = loss(net, xp, c);
    xp.data()[j] = v - h;
    const double down = loss(net, xp, c);
    xp.data()[j] = v;
    const double numeric = (up - down) / (2 * h);
    EXPECT_PRED2(close, dx.data()[j], numeric) << "input " << j;
  }
}

}  // namespace

TEST(Network, LinearComputesWxPlusBWithPyTorchLayout) {
  Mlp net(3, {Linear{2}});
  ASSERT_EQ(net.numParams(), 8);
  net.params() << 1, 2, 3, 4, 5, 6, 0.5f, -1;  // weight (2, 3) row-major, then bias
  const Eigen::MatrixXf y = net.forward(Eigen::Vector3f(1, 0, -1));
  EXPECT_FLOAT_EQ(y(0, 0), 1 - 3 + 0.5f);
  EXPECT_FLOAT_EQ(y(1, 0), 4 - 6 - 1.0f);
}

TEST(Network, ActivationsMatchTheirDefinitions) {
  const Eigen::Vector4f x(-2.0f, -0.5f, 0.25f, 3.0f);
  Mlp relu(4, {Relu{}}), leaky(4, {LeakyRelu{0.1f}}), tanh_net(4, {Tanh{}});
  const Eigen::MatrixXf r = relu.forward(x), l = leaky.forward(x), t = tanh_net.forward(x);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(r(i, 0), std::max(x[i], 0.0f));
    EXPECT_FLOAT_EQ(l(i, 0), x[i] > 0 ? x[i] : 0.1f * x[i]);
    EXPECT_NEAR(t(i, 0), std::tanh(x[i]), 1e-6f);
  }
}

TEST(Network, Conv1dMatchesTheDirectDefinitionAndPassesTailThrough) {
  // y[o][l] = b[o] + sum_c sum_k w[o][c][k] x[c][l * stride + k], PyTorch's Conv1d.
  const int c_in = 2, len = 9, c_out = 3, kernel = 3, stride = 2, pass = 2;
  const int len_out = (len - kernel) / stride + 1;
  Rng rng(7);
  MlpD net(c_in * len + pass, {Conv1d{c_in, c_out, kernel, stride, pass, Activation::Identity}},
           rng);
  ASSERT_EQ(net.outputDim(), c_out * len_out + pass);
  const Eigen::MatrixXd x = randomMatrix(c_in * len + pass, 3, rng);
  const Eigen::MatrixXd y = net.forward(x);
  const double* w = net.params().data();
  const double* bias = w + c_out * c_in * kernel;
  for (int b = 0; b < 3; ++b) {
    for (int o = 0; o < c_out; ++o)
      for (int l = 0; l < len_out; ++l) {
        double expected = bias[o];
        for (int c = 0; c < c_in; ++c)
          for (int k = 0; k < kernel; ++k)
            expected += w[(o * c_in + c) * kernel + k] * x(c * len + l * stride + k, b);
        EXPECT_NEAR(y(o * len_out + l, b), expected, 1e-12);
      }
    for (int p = 0; p < pass; ++p) EXPECT_EQ(y(c_out * len_out + p, b), x(c_in * len + p, b));
  }
}

TEST(NetworkGradients, LinearLayer) {
  Rng rng(1);
  expectGradientsMatchFiniteDifferences(MlpD(5, {Linear{4}}, rng), randomMatrix(5, 3, rng), rng);
}

TEST(NetworkGradients, ReluLayer) {
  Rng rng(2);
  expectGradientsMatchFiniteDifferences(MlpD(6, {Relu{}}), randomMatrix(6, 4, rng), rng);
}

TEST(NetworkGradients, LeakyReluLayer) {
  Rng rng(3);
  expectGradientsMatchFiniteDifferences(MlpD(6, {LeakyRelu{0.2f}}), randomMatrix(6, 4, rng), rng);
}

TEST(NetworkGradients, TanhLayer) {
  Rng rng(4);
  expectGradientsMatchFiniteDifferences(MlpD(6, {Tanh{}}), randomMatrix(6, 4, rng), rng);
}

TEST(NetworkGradients, Conv1dLayerWithStrideActivationAndPassthrough) {
  Rng rng(5);
  for (Activation act :
       {Activation::Identity, Activation::Relu, Activation::LeakyRelu, Activation::Tanh}) {
    MlpD net(2 * 11 + 3, {Conv1d{2, 4, 3, 2, 3, act, 0.1f}}, rng);
    expectGradientsMatchFiniteDifferences(net, randomMatrix(2 * 11 + 3, 3, rng), rng);
  }
}

TEST(NetworkGradients, WholeMlp) {
  Rng rng(6);
  MlpD net(7,
           {Linear{9}, Tanh{}, Linear{8}, LeakyRelu{0.05f}, Linear{6}, Relu{}, Linear{3}, Tanh{}},
           rng);
  expectGradientsMatchFiniteDifferences(net, randomMatrix(7, 5, rng), rng);
}

TEST(NetworkGradients, WholeConvEncoderPlusMlpOnStackedFrames) {
  Rng rng(8);
  ConvEncoder encoder;
  encoder.channels = 3;  // three stacked scans
  encoder.bins = 16;
  encoder.stages = {{4, 4, 2}, {5, 3, 1}};
  const int extra = 4;  // goal and last action after the scans
  std::vector<Layer> layers = convEncoderLayers(encoder, extra);
  for (const Layer& l : mlpLayers({10}, 2, Relu{}, Tanh{})) layers.push_back(l);
  MlpD net(encoder.inputRows() + extra, layers, rng);
  expectGradientsMatchFiniteDifferences(net, randomMatrix(net.inputDim(), 3, rng), rng);
}

TEST(NetworkGradients, FloatNetworkAgreesWithDoubleOnTd3Sizes) {
  // The float path (sgemm) against the double path (dgemm) on a 24-800-600-2 actor at batch 40.
  Rng rng(9);
  MlpD net_d(24, mlpLayers({800, 600}, 2, Relu{}, Tanh{}), rng);
  Mlp net_f = net_d.cast<float>();
  const Eigen::MatrixXd x = randomMatrix(24, 40, rng);
  const Eigen::MatrixXd c = randomMatrix(2, 40, rng);
  const Eigen::MatrixXd y_d = net_d.forward(x);
  const Eigen::MatrixXd y_f = net_f.forward(x.cast<float>()).cast<double>();
  EXPECT_LT((y_f - y_d).norm(), 1e-5 * y_d.norm());
  net_d.backward(c);
  net_f.backward(c.cast<float>());
  EXPECT_LT((net_f.grads().cast<double>() - net_d.grads()).norm(), 1e-4 * net_d.grads().norm());
  const Eigen::MatrixXd dx_d = net_d.inputGradient(c);
  const Eigen::MatrixXd dx_f = net_f.inputGradient(c.cast<float>()).cast<double>();
  EXPECT_LT((dx_f - dx_d).norm(), 1e-4 * dx_d.norm());
}

TEST(NetworkGradients, FloatFiniteDifferencesOnSmoothNetwork) {
  Rng rng(10);
  Mlp net(4, {Linear{6}, Tanh{}, Linear{2}}, rng);
  Eigen::MatrixXf x(4, 3);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.normal());
  const Eigen::MatrixXf c = Eigen::MatrixXf::Ones(2, 3);
  net.forward(x);
  net.backward(c);
  const Eigen::VectorXf grads = net.grads();
  const float h = 1e-2f;
  for (Eigen::Index j = 0; j < net.numParams(); ++j) {
    const float p = net.params()[j];
    net.params()[j] = p + h;
    const double up = net.forward(x).sum();
    net.params()[j] = p - h;
    const double down = net.forward(x).sum();
    net.params()[j] = p;
    EXPECT_NEAR(grads[j], (up - down) / (2 * h), 2e-3 + 1e-2 * std::abs(grads[j])) << j;
  }
}

TEST(Network, PyTorchDefaultInitialisationBoundsAndVariance) {
  Rng rng(11);
  Mlp net(400, {Linear{300}, Relu{}, Conv1d{3, 8, 5, 1, 0, Activation::Relu}}, rng);
  const auto tensors = net.tensors();
  ASSERT_EQ(tensors.size(), 4u);
  const std::vector<double> bounds = {1 / std::sqrt(400.0), 1 / std::sqrt(400.0),
                                      1 / std::sqrt(15.0), 1 / std::sqrt(15.0)};
  for (std::size_t t = 0; t < tensors.size(); ++t) {
    const auto values = net.params().segment(tensors[t].offset, tensors[t].size());
    EXPECT_LE(values.cwiseAbs().maxCoeff(), bounds[t]) << tensors[t].name;
  }
  // U(-a, a) has variance a^2 / 3: 120000 draws give the variance within well under 3 %.
  const auto w = net.params().segment(tensors[0].offset, tensors[0].size()).cast<double>();
  const double mean = w.mean();
  const double var = (w.array() - mean).square().mean();
  EXPECT_NEAR(mean, 0.0, 0.05 * bounds[0]);
  EXPECT_NEAR(var, bounds[0] * bounds[0] / 3, 0.03 * bounds[0] * bounds[0] / 3);
}

TEST(Network, TensorsFollowPyTorchStateDictNamesAndCoverTheFlatVector) {
  Mlp net(2 * 10 + 3, {Conv1d{2, 4, 3, 1, 3, Activation::Relu}, Linear{5}, Relu{}, Linear{1}});
  const auto tensors = net.tensors();
  ASSERT_EQ(tensors.size(), 6u);
  EXPECT_EQ(tensors[0].name, "0.weight");
  EXPECT_EQ(tensors[0].shape, (std::vector<int>{4, 2, 3}));
  EXPECT_EQ(tensors[1].name, "0.bias");
  EXPECT_EQ(tensors[2].name, "1.weight");
  EXPECT_EQ(tensors[2].shape, (std::vector<int>{5, 4 * 8 + 3}));
  EXPECT_EQ(tensors[4].name, "3.weight");
  EXPECT_EQ(tensors[5].shape, (std::vector<int>{1}));
  Eigen::Index next = 0;
  for (const auto& t : tensors) {
    EXPECT_EQ(t.offset, next) << t.name;
    next += t.size();
  }
  EXPECT_EQ(next, net.numParams());
}

TEST(Network, SameSeedSameParametersOtherSeedOthers) {
  Rng a(42), b(42), c(43);
  const auto layers = mlpLayers({16, 16}, 2);
  const Mlp na(5, layers, a), nb(5, layers, b), nc(5, layers, c);
  EXPECT_EQ(na.params(), nb.params());
  EXPECT_NE(na.params(), nc.params());
}

TEST(Network, RejectsInconsistentShapes) {
  EXPECT_THROW(Mlp(0, {Linear{2}}), InputError);
  EXPECT_THROW(Mlp(3, {}), InputError);
  EXPECT_THROW(Mlp(3, {Linear{0}}), InputError);
  EXPECT_THROW(Mlp(21, {Conv1d{2, 4, 3, 1, 0}}), InputError);  // 21 rows, 2 channels
  EXPECT_THROW(Mlp(8, {Conv1d{2, 4, 5, 1, 0}}), InputError);   // kernel 5 > length 4
  EXPECT_THROW(Mlp(3, {LeakyRelu{-1.0f}}), InputError);
  Mlp net(3, {Linear{2}});
  EXPECT_THROW(net.forward(Eigen::MatrixXf::Zero(4, 2)), InputError);
  net.forward(Eigen::MatrixXf::Zero(3, 2));
  EXPECT_THROW(net.backward(Eigen::MatrixXf::Zero(2, 3)), InputError);
  ConvEncoder encoder;
  encoder.bins = 8;
  encoder.stages = {{4, 5, 2}, {4, 3, 1}};  // lengths 8 -> 2, then kernel 3 does not fit
  EXPECT_THROW(encoder.validate(), InputError);
}

TEST(NetworkGradients, BackwardWithInputGradientEqualsBothPasses) {
  Rng rng(12);
  const MlpD net(2 * 9 + 2, {Conv1d{2, 3, 3, 2, 2}, Linear{5}, Tanh{}, Linear{2}}, rng);
  const Eigen::MatrixXd x = randomMatrix(2 * 9 + 2, 4, rng), dy = randomMatrix(2, 4, rng);
  MlpD::Workspace a, b;
  Eigen::VectorXd grads_a, grads_b;
  net.forward(x, a);
  net.backward(dy, a, grads_a);
  const Eigen::MatrixXd dx_a = net.inputGradient(dy, a);
  net.forward(x, b);
  const Eigen::MatrixXd dx_b = net.backwardWithInputGradient(dy, b, grads_b);
  EXPECT_EQ(grads_a, grads_b);
  EXPECT_EQ(dx_a, dx_b);
}

TEST(NetworkLimits, ArchitecturesBeyondTheSizeLimitsAreRefusedBeforeAnythingIsAllocated) {
  // As a policy file's metadata could declare them: a layer of 10^9 outputs, a convolution
  // of 10^6 channels, two 16,384-wide layers (2^28 weights, above 2^26), an input of 2^21 rows.
  const auto refused = [](const std::string& json, const std::string& says) {
    try {
      networkFromArchitecture(json, "p.safetensors");
      ADD_FAILURE() << "accepted " << json;
    } catch (const hybridnav::core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused(R"({"input_dim":4,"layers":[{"type":"Linear","out_features":1000000000}]})",
          "out_features must be in [1, 16384], got 1000000000");
  refused(
      R"({"input_dim":64,"layers":[{"type":"Conv1d","in_channels":1,"out_channels":1000000,)"
      R"("kernel_size":3,"stride":1,"passthrough":0,"activation":"ReLU","negative_slope":0.01}]})",
      "in_channels and out_channels must be at most 16384");
  refused(R"({"input_dim":16384,"layers":[{"type":"Linear","out_features":16384}]})",
          "parameters so far exceed the limit of 67108864");
  refused(R"({"input_dim":2097152,"layers":[{"type":"Linear","out_features":1}]})",
          "network input dimension must be in [1, 1048576]");
  // At the width limit itself a layer is built.
  EXPECT_EQ(networkFromArchitecture(
                R"({"input_dim":4,"layers":[{"type":"Linear","out_features":16384}]})", "ok")
                .outputDim(),
            16384);
}
