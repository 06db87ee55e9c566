#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/nn/recurrent.hpp"

using namespace hybridnav::nn;
using hybridnav::core::InputError;
using hybridnav::core::Rng;

namespace {

using RecurrentD = BasicRecurrent<double>;
using MatrixD = Eigen::MatrixXd;
using StateD = RecurrentD::State;

MatrixD randomMatrix(Eigen::Index rows, Eigen::Index cols, Rng& rng, double scale = 1.0) {
  MatrixD m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = scale * rng.normal();
  return m;
}

StateD randomState(const RecurrentD& net, int batch, Rng& rng) {
  StateD s = net.zeroState(batch);
  s.h = randomMatrix(s.h.rows(), s.h.cols(), rng, 0.5);
  if (s.c.size() > 0) s.c = randomMatrix(s.c.rows(), s.c.cols(), rng, 0.5);
  return s;
}

/// p_j = 0.05 ((j mod 7) - 3): small fixed parameters that differ between gates.
void setPatternParams(RecurrentD& net) {
  for (Eigen::Index j = 0; j < net.numParams(); ++j) net.params()[j] = 0.05 * ((j % 7) - 3);
}

bool nearlyEqual(double analytic, double numeric) {
  return std::abs(analytic - numeric) <=
         1e-8 + 1e-6 * std::max(std::abs(analytic), std::abs(numeric));
}

/// Central difference of f with respect to *v.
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

/// A loss over a forward pass: L = sum(C .* h_t over steps >= burn_in) + sum(Ch .* h_T)
/// + sum(Cc .* c_T), so that dL/dh_t = C and dL/d(final state) = (Ch, Cc).
struct SequenceLoss {
  int batch = 1;
  int burn_in = 0;
  MatrixD c;     // H x ((steps - burn_in) * batch)
  StateD final;  // coefficients of the final state

  double operator()(const RecurrentD& net, const MatrixD& x, const StateD* initial,
                    const RecurrentD::RowVector* observed) const {
    RecurrentD::Workspace ws;
    const MatrixD h = net.forward(x, batch, ws, initial, observed);
    const StateD s = net.finalState(ws);
    double loss = h.rightCols(c.cols()).cwiseProduct(c).sum() + s.h.cwiseProduct(final.h).sum();
    if (s.c.size() > 0) loss += s.c.cwiseProduct(final.c).sum();
    return loss;
  }
};

/// Compares backward() with central differences for parameters, inputs and the initial state.
void expectGradientsMatch(RecurrentD net, int steps, int batch, Rng& rng,
                          const RecurrentD::RowVector* observed = nullptr) {
  const MatrixD x = randomMatrix(net.inputDim(), Eigen::Index(steps) * batch, rng);
  StateD initial = randomState(net, batch, rng);
  SequenceLoss loss{batch, 0, randomMatrix(net.hiddenDim(), x.cols(), rng),
                    randomState(net, batch, rng)};
  RecurrentD::Workspace ws;
  net.forward(x, batch, ws, &initial, observed);
  Eigen::VectorXd grads;
  const RecurrentD::InputGradients g = net.backward(loss.c, 0, ws, grads, &loss.final);

  MatrixD xp = x;
  const auto l = [&] { return loss(net, xp, &initial, observed); };
  for (Eigen::Index j = 0; j < net.numParams(); ++j)
    EXPECT_PRED2(nearlyEqual, grads[j], centralDifference(&net.params()[j], l))
        << "parameter " << j;
  for (Eigen::Index j = 0; j < x.size(); ++j)
    EXPECT_PRED2(nearlyEqual, g.dx.data()[j], centralDifference(&xp.data()[j], l)) << "input " << j;
  for (Eigen::Index j = 0; j < initial.h.size(); ++j)
    EXPECT_PRED2(nearlyEqual, g.d_start.h.data()[j], centralDifference(&initial.h.data()[j], l))
        << "h0 " << j;
  for (Eigen::Index j = 0; j < initial.c.size(); ++j)
    EXPECT_PRED2(nearlyEqual, g.d_start.c.data()[j], centralDifference(&initial.c.data()[j], l))
        << "c0 " << j;
}

const char* cellName(RecurrentCell cell) {
  return cell == RecurrentCell::Lstm ? "LSTM" : "GRU";
}

}  // namespace

TEST(Recurrent, TensorsFollowPyTorchStateDict) {
  const Recurrent lstm(RecurrentCell::Lstm, 3, 5), gru(RecurrentCell::Gru, 3, 5);
  EXPECT_EQ(lstm.numParams(), 4 * 5 * (3 + 5 + 2));
  EXPECT_EQ(gru.numParams(), 3 * 5 * (3 + 5 + 2));
  const auto t = gru.tensors();
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0].name, "weight_ih_l0");
  EXPECT_EQ(t[0].shape, (std::vector<int>{15, 3}));
  EXPECT_EQ(t[1].name, "weight_hh_l0");
  EXPECT_EQ(t[1].offset, 45);
  EXPECT_EQ(t[1].shape, (std::vector<int>{15, 5}));
  EXPECT_EQ(t[2].name, "bias_ih_l0");
  EXPECT_EQ(t[2].offset, 45 + 75);
  EXPECT_EQ(t[3].name, "bias_hh_l0");
  EXPECT_EQ(t[3].offset, 45 + 75 + 15);
  EXPECT_EQ(t[3].offset + t[3].size(), gru.numParams());
}

TEST(Recurrent, InitialisationIsPyTorchsUniformBound) {
  Rng rng(3);
  const Recurrent lstm(RecurrentCell::Lstm, 4, 16, rng);
  const float bound = 1.0f / 4.0f;  // 1 / sqrt(16)
  EXPECT_LE(lstm.params().cwiseAbs().maxCoeff(), bound);
  EXPECT_GT(lstm.params().cwiseAbs().maxCoeff(), 0.9f * bound);
  EXPECT_NEAR(lstm.params().mean(), 0.0f, 0.02f);
}

TEST(Recurrent, LstmStepMatchesPyTorchByHand) {
  // I = 2, H = 2, p_j = 0.05 ((j mod 7) - 3); x = (0.5, -1), h0 = (0.1, -0.2), c0 = (0.3, 0.4).
  // Rows of W_ih (8 x 2) and W_hh (8 x 2) row-major, then b_ih, b_hh. Pre-activations
  // W_ih x + b_ih + W_hh h0 + b_hh, in the order i1 i2 f1 f2 g1 g2 o1 o2:
  //   0.17, 0.21, -0.03, -0.025, -0.16, -0.12, -0.045, 0.17
  // i = sigma(.) = (0.5423979, 0.5523079), f = (0.4925006, 0.4937503),
  // g = tanh(.) = (-0.1586485, -0.1194273), o = (0.4887519, 0.5423979);
  // c = f c0 + i g = (0.061699547, 0.131539489); h = o tanh(c) = (0.030117563, 0.070938080).
  RecurrentD lstm(RecurrentCell::Lstm, 2, 2);
  setPatternParams(lstm);
  StateD s0{Eigen::Vector2d(0.1, -0.2), Eigen::Vector2d(0.3, 0.4)};
  RecurrentD::Workspace ws;
  const MatrixD h = lstm.forward(Eigen::Vector2d(0.5, -1.0), 1, ws, &s0);
  const StateD s = lstm.finalState(ws);
  EXPECT_NEAR(s.c(0, 0), 0.061699547, 1e-9);
  EXPECT_NEAR(s.c(1, 0), 0.131539489, 1e-9);
  EXPECT_NEAR(h(0, 0), 0.030117563, 1e-9);
  EXPECT_NEAR(h(1, 0), 0.070938080, 1e-9);
  EXPECT_EQ(s.h, h);
}

TEST(Recurrent, GruStepMatchesPyTorchByHand) {
  // I = 2, H = 2, p_j = 0.05 ((j mod 7) - 3); x = (0.5, -1), h0 = (0.1, -0.2).
  // Gate order r1 r2 z1 z2 n1 n2. W_ih x + b_ih = (0.025, 0.025, 0.025, 0.375, -0.15, -0.15);
  // W_hh h0 + b_hh = (-0.07, 0.005, 0.045, 0.085, 0.195, -0.15).
  // r = sigma(0.025 - 0.07, 0.025 + 0.005) = (0.4887519, 0.5074994),
  // z = sigma(0.025 + 0.045, 0.375 + 0.085) = (0.5174929, 0.6130142),
  // n = tanh(-0.15 + r1 * 0.195, -0.15 + r2 * -0.15) = (-0.0546389, -0.2223480) (b_hn inside
  // the reset product, as PyTorch; outside it h1 would be 0.0623598);
  // h = (1 - z) n + z h0 = (0.025385622, -0.208648373).
  RecurrentD gru(RecurrentCell::Gru, 2, 2);
  setPatternParams(gru);
  StateD s0{Eigen::Vector2d(0.1, -0.2), MatrixD()};
  RecurrentD::Workspace ws;
  const MatrixD h = gru.forward(Eigen::Vector2d(0.5, -1.0), 1, ws, &s0);
  EXPECT_NEAR(h(0, 0), 0.025385622, 1e-9);
  EXPECT_NEAR(h(1, 0), -0.208648373, 1e-9);
  EXPECT_EQ(gru.finalState(ws).c.size(), 0);
}

TEST(Recurrent, SequencesInABatchAreIndependentAndStepMajor) {
  Rng rng(4);
  for (RecurrentCell cell : {RecurrentCell::Lstm, RecurrentCell::Gru}) {
    const RecurrentD net(cell, 3, 4, rng);
    const int steps = 5, batch = 3;
    const MatrixD x = randomMatrix(3, steps * batch, rng);
    RecurrentD::Workspace ws, one;
    const MatrixD h = net.forward(x, batch, ws);
    for (int b = 0; b < batch; ++b) {
      MatrixD xb(3, steps);
      for (int t = 0; t < steps; ++t) xb.col(t) = x.col(t * batch + b);
      const MatrixD hb = net.forward(xb, 1, one);
      for (int t = 0; t < steps; ++t)
        EXPECT_LT((hb.col(t) - h.col(t * batch + b)).norm(), 1e-14) << cellName(cell);
    }
  }
}

TEST(RecurrentGradients, LstmAndGruAgainstFiniteDifferences) {
  Rng rng(5);
  for (RecurrentCell cell : {RecurrentCell::Lstm, RecurrentCell::Gru})
    for (auto [steps, batch] :
         {std::pair{1, 1}, std::pair{2, 3}, std::pair{5, 2}, std::pair{9, 1}}) {
      SCOPED_TRACE(std::string(cellName(cell)) + " steps " + std::to_string(steps) + " batch " +
                   std::to_string(batch));
      RecurrentD net(cell, 3, 4, rng);
      net.params() *= 2.0;  // beyond the initial bound, so that the gates saturate unevenly
      expectGradientsMatch(net, steps, batch, rng);
    }
}

TEST(RecurrentGradients, PaddingStepsAgainstFiniteDifferences) {
  // Sequence 0 starts with two padding steps, sequence 1 ends with two, sequence 2 is real.
  Rng rng(6);
  const int steps = 6, batch = 3;
  RecurrentD::RowVector observed = RecurrentD::RowVector::Ones(steps * batch);
  observed[0 * batch + 0] = observed[1 * batch + 0] = 0;
  observed[4 * batch + 1] = observed[5 * batch + 1] = 0;
  for (RecurrentCell cell : {RecurrentCell::Lstm, RecurrentCell::Gru}) {
    SCOPED_TRACE(cellName(cell));
    expectGradientsMatch(RecurrentD(cell, 2, 3, rng), steps, batch, rng, &observed);
  }
}

TEST(Recurrent, PaddingHoldsTheStateSoFrontPaddingEqualsAFreshStart) {
  Rng rng(7);
  for (RecurrentCell cell : {RecurrentCell::Lstm, RecurrentCell::Gru}) {
    const RecurrentD net(cell, 2, 3, rng);
    const MatrixD x = randomMatrix(2, 4, rng);
    MatrixD padded(2, 7);
    padded << randomMatrix(2, 2, rng), x, randomMatrix(2, 1, rng);  // 2 front, 1 tail
    RecurrentD::RowVector observed(7);
    observed << 0, 0, 1, 1, 1, 1, 0;
    RecurrentD::Workspace a, b;
    const MatrixD h = net.forward(x, 1, a);
    const MatrixD hp = net.forward(padded, 1, b, nullptr, &observed);
    EXPECT_EQ(hp.leftCols(2), MatrixD::Zero(3, 2)) << cellName(cell);
    EXPECT_LT((hp.middleCols(2, 4) - h).norm(), 1e-14) << cellName(cell);
    EXPECT_EQ(hp.col(6), hp.col(5)) << cellName(cell);
    EXPECT_EQ(net.finalState(b).h, net.finalState(a).h) << cellName(cell);
  }
}

TEST(RecurrentGradients, BurnInDropsTheFirstStepsAndDifferentiatesFromTheWarmState) {
  // With burn-in K, backward() must equal the gradient of the loss over steps K.. when the state
  // entering step K is a constant: finite differences of a second pass started from that state.
  Rng rng(8);
  const int steps = 7, burn_in = 3, batch = 2;
  for (RecurrentCell cell : {RecurrentCell::Lstm, RecurrentCell::Gru}) {
    SCOPED_TRACE(cellName(cell));
    RecurrentD net(cell, 3, 4, rng);
    const MatrixD x = randomMatrix(3, steps * batch, rng);
    const int trained = (steps - burn_in) * batch;
    SequenceLoss loss{batch, 0, randomMatrix(4, trained, rng), randomState(net, batch, rng)};
    RecurrentD::Workspace ws;
    net.forward(x, batch, ws);
    Eigen::VectorXd grads;
    const RecurrentD::InputGradients g = net.backward(loss.c, burn_in, ws, grads, &loss.final);
    EXPECT_EQ(g.dx.leftCols(burn_in * batch), MatrixD::Zero(3, burn_in * batch));

    RecurrentD::Workspace warm;
    net.forward(x.leftCols(burn_in * batch), batch, warm);
    StateD start = net.finalState(warm);
    MatrixD rest = x.rightCols(trained);
    const auto l = [&] { return loss(net, rest, &start, nullptr); };
    for (Eigen::Index j = 0; j < net.numParams(); ++j)
      EXPECT_PRED2(nearlyEqual, grads[j], centralDifference(&net.params()[j], l))
          << "parameter " << j;
    for (Eigen::Index j = 0; j < rest.size(); ++j)
      EXPECT_PRED2(nearlyEqual, g.dx.rightCols(trained).data()[j],
                   centralDifference(&rest.data()[j], l))
          << "input " << j;
    for (Eigen::Index j = 0; j < start.h.size(); ++j)
      EXPECT_PRED2(nearlyEqual, g.d_start.h.data()[j], centralDifference(&start.h.data()[j], l));
    for (Eigen::Index j = 0; j < start.c.size(); ++j)
      EXPECT_PRED2(nearlyEqual, g.d_start.c.data()[j], centralDifference(&start.c.data()[j], l));
  }
}

TEST(Recurrent, FloatAgreesWithDouble) {
  Rng rng(9);
  const Recurrent net(RecurrentCell::Lstm, 3, 8, rng);
  const RecurrentD netd = net.cast<double>();
  const MatrixD x = randomMatrix(3, 10 * 4, rng);
  Recurrent::Workspace ws;
  RecurrentD::Workspace wsd;
  const Eigen::MatrixXf h = net.forward(x.cast<float>(), 4, ws);
  const MatrixD hd = netd.forward(x, 4, wsd);
  EXPECT_LT((h.cast<double>() - hd).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(Recurrent, RejectsBadShapes) {
  const Recurrent net(RecurrentCell::Lstm, 3, 4);
  Recurrent::Workspace ws;
  EXPECT_THROW(Recurrent(RecurrentCell::Gru, 0, 4), InputError);
  EXPECT_THROW(net.forward(Eigen::MatrixXf::Zero(2, 4), 2, ws), InputError);  // rows
  EXPECT_THROW(net.forward(Eigen::MatrixXf::Zero(3, 5), 2, ws), InputError);  // not steps x batch
  Recurrent::State bad{Eigen::MatrixXf::Zero(4, 2), Eigen::MatrixXf()};       // LSTM without c
  EXPECT_THROW(net.forward(Eigen::MatrixXf::Zero(3, 4), 2, ws, &bad), InputError);
  const Recurrent::RowVector mask = Recurrent::RowVector::Ones(3);
  EXPECT_THROW(net.forward(Eigen::MatrixXf::Zero(3, 4), 2, ws, nullptr, &mask), InputError);
  Eigen::VectorXf grads;
  EXPECT_THROW(net.backward(Eigen::MatrixXf::Zero(4, 4), 0, ws, grads), InputError);  // no pass
  net.forward(Eigen::MatrixXf::Zero(3, 4), 2, ws);
  EXPECT_THROW(net.backward(Eigen::MatrixXf::Zero(4, 4), 1, ws, grads), InputError);  // K cols
  EXPECT_THROW(net.backward(Eigen::MatrixXf::Zero(4, 0), 2, ws, grads), InputError);  // K = T
  EXPECT_NO_THROW(net.backward(Eigen::MatrixXf::Zero(4, 2), 1, ws, grads));
}
