#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/nn/recurrent_mlp.hpp"

using namespace hybridnav::nn;
using hybridnav::core::InputError;
using hybridnav::core::Rng;

namespace {

using NetD = BasicRecurrentMlp<double>;
using MatrixD = Eigen::MatrixXd;

MatrixD randomMatrix(Eigen::Index rows, Eigen::Index cols, Rng& rng, double scale = 1.0) {
  MatrixD m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = scale * rng.normal();
  return m;
}

bool nearlyEqual(double analytic, double numeric) {
  return std::abs(analytic - numeric) <=
         1e-8 + 1e-6 * std::max(std::abs(analytic), std::abs(numeric));
}

double centralDifference(double* v, const std::function<double()>& f) {
  constexpr double h = 1e-6;
  const double saved = *v;
  *v = saved + h;
  const double up = f();
  *v = saved - h;
  const double down = f();
  *v = saved;
  return (up - down) / (2 * h);
}

/// An LSTM or GRU over the first 4 of 6 input rows, a tanh head over [h; 2 passthrough rows].
NetD smallNet(RecurrentCell cell, Rng& rng) {
  return NetD(6, RecurrentEncoder{cell, 5, 4}, {Linear{7}, Tanh{}, Linear{3}}, rng);
}

const char* cellName(RecurrentCell cell) {
  return cell == RecurrentCell::Lstm ? "LSTM" : "GRU";
}

}  // namespace

TEST(RecurrentMlp, ShapesAndParameterBlocks) {
  const RecurrentMlp net(10, RecurrentEncoder{RecurrentCell::Gru, 8, 7}, mlpLayers({16}, 2));
  EXPECT_EQ(net.inputDim(), 10);
  EXPECT_EQ(net.passthroughRows(), 3);
  EXPECT_EQ(net.outputDim(), 2);
  EXPECT_EQ(net.recurrent().inputDim(), 7);
  EXPECT_EQ(net.head().inputDim(), 8 + 3);
  EXPECT_EQ(net.numParams(), net.recurrent().numParams() + net.head().numParams());
  EXPECT_THROW(RecurrentMlp(6, RecurrentEncoder{RecurrentCell::Lstm, 8, 7}, mlpLayers({}, 1)),
               InputError);
  EXPECT_THROW(RecurrentMlp(6, RecurrentEncoder{RecurrentCell::Lstm, 0, 3}, mlpLayers({}, 1)),
               InputError);
}

TEST(RecurrentMlpGradients, WholeNetworkAgainstFiniteDifferences) {
  // Parameters of both blocks, every input row (recurrent and passthrough) and the initial
  // state, with padding at the start of sequence 1.
  Rng rng(11);
  const int steps = 4, batch = 2;
  for (RecurrentCell cell : {RecurrentCell::Lstm, RecurrentCell::Gru}) {
    SCOPED_TRACE(cellName(cell));
    NetD net = smallNet(cell, rng);
    MatrixD x = randomMatrix(6, steps * batch, rng);
    NetD::State initial = net.zeroState(batch);
    initial.h = randomMatrix(5, batch, rng, 0.5);
    if (cell == RecurrentCell::Lstm) initial.c = randomMatrix(5, batch, rng, 0.5);
    NetD::RowVector observed = NetD::RowVector::Ones(steps * batch);
    observed[1] = 0;
    const MatrixD c = randomMatrix(3, steps * batch, rng);
    const auto loss = [&] {
      NetD::Workspace ws;
      return net.forward(x, batch, 0, ws, &initial, &observed).cwiseProduct(c).sum();
    };
    NetD::Workspace ws;
    net.forward(x, batch, 0, ws, &initial, &observed);
    NetD::Gradients grads;
    const MatrixD dx = net.backward(c, ws, grads);
    for (Eigen::Index j = 0; j < net.recurrent().numParams(); ++j)
      EXPECT_PRED2(nearlyEqual, grads.recurrent[j],
                   centralDifference(&net.recurrent().params()[j], loss))
          << "recurrent parameter " << j;
    for (Eigen::Index j = 0; j < net.head().numParams(); ++j)
      EXPECT_PRED2(nearlyEqual, grads.head[j], centralDifference(&net.head().params()[j], loss))
          << "head parameter " << j;
    for (Eigen::Index j = 0; j < x.size(); ++j)
      EXPECT_PRED2(nearlyEqual, dx.data()[j], centralDifference(&x.data()[j], loss))
          << "input " << j;
    for (Eigen::Index j = 0; j < initial.h.size(); ++j)
      EXPECT_PRED2(nearlyEqual, net.startGradient(ws).h.data()[j],
                   centralDifference(&initial.h.data()[j], loss));
    for (Eigen::Index j = 0; j < initial.c.size(); ++j)
      EXPECT_PRED2(nearlyEqual, net.startGradient(ws).c.data()[j],
                   centralDifference(&initial.c.data()[j], loss));
  }
}

TEST(RecurrentMlpGradients, BurnInEqualsAPassStartedFromTheWarmState) {
  Rng rng(12);
  const int steps = 6, burn_in = 2, batch = 3, trained = (steps - burn_in) * batch;
  for (RecurrentCell cell : {RecurrentCell::Lstm, RecurrentCell::Gru}) {
    SCOPED_TRACE(cellName(cell));
    const NetD net = smallNet(cell, rng);
    const MatrixD x = randomMatrix(6, steps * batch, rng);
    const MatrixD dy = randomMatrix(3, trained, rng);
    NetD::Workspace ws, warm, rest;
    NetD::Gradients g, g_rest;
    const MatrixD y = net.forward(x, batch, burn_in, ws);
    ASSERT_EQ(y.cols(), trained);
    const MatrixD dx = net.backward(dy, ws, g);
    net.forward(x.leftCols(burn_in * batch), batch, 0, warm);
    const NetD::State start = net.finalState(warm);
    const MatrixD y_rest = net.forward(x.rightCols(trained), batch, 0, rest, &start);
    const MatrixD dx_rest = net.backward(dy, rest, g_rest);
    EXPECT_LT((y - y_rest).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((g.recurrent - g_rest.recurrent).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((g.head - g_rest.head).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((dx.rightCols(trained) - dx_rest).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_EQ(dx.leftCols(burn_in * batch), MatrixD::Zero(6, burn_in * batch));
    EXPECT_LT((net.startGradient(ws).h - net.startGradient(rest).h).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(RecurrentMlp, PassthroughGradientIsTheHeadPartOfTheInputGradient) {
  Rng rng(13);
  const NetD net = smallNet(RecurrentCell::Lstm, rng);
  const MatrixD x = randomMatrix(6, 5 * 2, rng), dy = randomMatrix(3, 3 * 2, rng);
  NetD::Workspace ws;
  NetD::Gradients g;
  net.forward(x, 2, 2, ws);
  const MatrixD dpass = net.passthroughGradient(dy, ws);
  const MatrixD dx = net.backward(dy, ws, g);
  ASSERT_EQ(dpass.rows(), 2);
  EXPECT_LT((dpass - dx.bottomRows(2).rightCols(6)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(RecurrentMlp, ActCarriesTheStateStepByStep) {
  Rng rng(14);
  for (RecurrentCell cell : {RecurrentCell::Lstm, RecurrentCell::Gru}) {
    RecurrentMlp net(6, RecurrentEncoder{cell, 5, 4}, mlpLayers({8}, 2, Relu{}, Tanh{}), rng);
    const int steps = 6, batch = 2;
    Eigen::MatrixXf x(6, steps * batch);
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.normal());
    RecurrentMlp::Workspace ws;
    const Eigen::MatrixXf y = net.forward(x, batch, 0, ws);
    RecurrentMlp::State state = net.zeroState(batch);
    for (int t = 0; t < steps; ++t) {
      const Eigen::MatrixXf a = net.act(x.middleCols(t * batch, batch), state);
      EXPECT_LT((a - y.middleCols(t * batch, batch)).cwiseAbs().maxCoeff(), 1e-6f)
          << cellName(cell) << " step " << t;
    }
    RecurrentMlp::State fresh = net.zeroState(batch);
    const Eigen::MatrixXf first = net.act(x.leftCols(batch), fresh);
    EXPECT_LT((first - y.leftCols(batch)).cwiseAbs().maxCoeff(), 1e-6f);  // reset = zero state
  }
}

TEST(RecurrentMlp, AdamAndPolyakCoverBothBlocks) {
  Rng rng(15);
  RecurrentMlp net(3, RecurrentEncoder{RecurrentCell::Gru, 4, 2}, mlpLayers({5}, 1), rng);
  RecurrentMlp target = net;
  const Eigen::VectorXf before = net.head().params();
  RecurrentMlp::Gradients g{Eigen::VectorXf::Ones(net.recurrent().numParams()),
                            Eigen::VectorXf::Ones(net.head().numParams())};
  // One Adam over the concatenated parameters moves every parameter by the same first step.
  Eigen::VectorXf flat(net.numParams()), flat_grads = Eigen::VectorXf::Ones(net.numParams());
  flat << net.recurrent().params(), net.head().params();
  Adam reference(net.numParams(), AdamConfig{0.01});
  reference.step(flat, flat_grads);
  RecurrentMlpAdam adam(net, AdamConfig{0.01});
  adam.step(net, g);
  EXPECT_LT((flat.head(net.recurrent().numParams()) - net.recurrent().params()).norm(), 1e-6f);
  EXPECT_LT((flat.tail(net.head().numParams()) - net.head().params()).norm(), 1e-6f);
  EXPECT_EQ(adam.head().steps(), 1);
  EXPECT_GT((net.head().params() - before).norm(), 0.0f);

  polyak(target, net, 1.0f);
  EXPECT_EQ(target.recurrent().params(), net.recurrent().params());
  EXPECT_EQ(target.head().params(), net.head().params());
}

TEST(RecurrentMlp, RejectsBadBurnInAndShapes) {
  const RecurrentMlp net(3, RecurrentEncoder{RecurrentCell::Lstm, 4, 2}, mlpLayers({}, 1));
  RecurrentMlp::Workspace ws;
  EXPECT_THROW(net.forward(Eigen::MatrixXf::Zero(3, 6), 2, 3, ws), InputError);  // K = T
  EXPECT_THROW(net.forward(Eigen::MatrixXf::Zero(3, 6), 2, -1, ws), InputError);
  EXPECT_THROW(net.forward(Eigen::MatrixXf::Zero(2, 6), 2, 0, ws), InputError);
  EXPECT_EQ(net.forward(Eigen::MatrixXf::Zero(3, 6), 2, 2, ws).cols(), 2);
}
