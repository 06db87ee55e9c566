// BasicRecurrent: PyTorch's LSTM and GRU over step-major batches of sequences, and
// backpropagation through time with burn-in and padding steps.
#include "hybridnav/nn/recurrent.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "gemm.hpp"
#include "hybridnav/core/error.hpp"

namespace hybridnav::nn {
namespace {

using core::InputError;

std::string dims(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + " x " + std::to_string(cols);
}

/// Calls fn(column, b) for every padding column b of step t.
template <class Workspace, class Fn>
void forEachPadded(const Workspace& ws, int t, Fn&& fn) {
  if (ws.observed.size() == 0) return;
  const Eigen::Index first = Eigen::Index(t) * ws.batch;
  for (int b = 0; b < ws.batch; ++b)
    if (ws.observed[first + b] == 0) fn(first + b, b);
}

}  // namespace

template <class Scalar>
BasicRecurrent<Scalar>::BasicRecurrent(RecurrentCell cell, int input_dim, int hidden_dim)
    : cell_(cell), input_dim_(input_dim), hidden_dim_(hidden_dim) {
  if (input_dim < 1 || hidden_dim < 1)
    throw InputError("recurrent layer: input and hidden dimensions must be >= 1, got " +
                     std::to_string(input_dim) + " and " + std::to_string(hidden_dim));
  params_ = Vector::Zero(bHh() + Eigen::Index(gates()) * hidden_dim_);
}

template <class Scalar>
BasicRecurrent<Scalar>::BasicRecurrent(RecurrentCell cell, int input_dim, int hidden_dim,
                                       core::Rng& rng)
    : BasicRecurrent(cell, input_dim, hidden_dim) {
  initialize(rng);
}

template <class Scalar>
void BasicRecurrent<Scalar>::initialize(core::Rng& rng) {
  const double bound = 1.0 / std::sqrt(static_cast<double>(hidden_dim_));
  for (Eigen::Index j = 0; j < params_.size(); ++j)
    params_[j] = static_cast<Scalar>(rng.uniform(-bound, bound));
}

template <class Scalar>
std::vector<typename BasicRecurrent<Scalar>::Tensor> BasicRecurrent<Scalar>::tensors() const {
  const int gh = gates() * hidden_dim_;
  return {{"weight_ih_l0", wIh(), {gh, input_dim_}},
          {"weight_hh_l0", wHh(), {gh, hidden_dim_}},
          {"bias_ih_l0", bIh(), {gh}},
          {"bias_hh_l0", bHh(), {gh}}};
}

template <class Scalar>
typename BasicRecurrent<Scalar>::State BasicRecurrent<Scalar>::zeroState(int batch) const {
  State s;
  s.h = Matrix::Zero(hidden_dim_, batch);
  if (cell_ == RecurrentCell::Lstm) s.c = Matrix::Zero(hidden_dim_, batch);
  return s;
}

template <class Scalar>
void BasicRecurrent<Scalar>::checkState(const State& s, int batch, const char* what) const {
  const bool lstm = cell_ == RecurrentCell::Lstm;
  const bool ok = s.h.rows() == hidden_dim_ && s.h.cols() == batch &&
                  (!lstm || (s.c.rows() == hidden_dim_ && s.c.cols() == batch));
  if (!ok)
    throw InputError(std::string("recurrent layer: ") + what + " must be " +
                     dims(hidden_dim_, batch) + (lstm ? " for h and c" : " for h") + ", got h " +
                     dims(s.h.rows(), s.h.cols()) +
                     (lstm ? ", c " + dims(s.c.rows(), s.c.cols()) : std::string()));
}

template <class Scalar>
Eigen::Ref<const typename BasicRecurrent<Scalar>::Matrix> BasicRecurrent<Scalar>::forward(
    const Eigen::Ref<const Matrix>& x, int batch, Workspace& ws, const State* initial,
    const RowVector* observed) const {
  if (x.rows() != input_dim_ || batch < 1 || x.cols() < batch || x.cols() % batch != 0)
    throw InputError("recurrent forward: input must be " + std::to_string(input_dim_) +
                     " x (steps * batch) with steps >= 1 and batch " + std::to_string(batch) +
                     " >= 1, got " + dims(x.rows(), x.cols()));
  const Eigen::Index n = x.cols();
  if (observed && observed->size() != n)
    throw InputError("recurrent forward: the padding mask has " + std::to_string(observed->size()) +
                     " entries for " + std::to_string(n) + " columns");
  if (initial) checkState(*initial, batch, "initial state");
  const int gh = gates() * hidden_dim_;
  ws.steps = static_cast<int>(n / batch);
  ws.batch = batch;
  ws.x = x;
  if (observed)
    ws.observed = *observed;
  else
    ws.observed.resize(0);
  ws.hs.resize(hidden_dim_, n + batch);
  ws.hs.leftCols(batch) = initial ? initial->h : Matrix::Zero(hidden_dim_, batch);
  if (cell_ == RecurrentCell::Lstm) {
    ws.cs.resize(hidden_dim_, n + batch);
    ws.cs.leftCols(batch) = initial ? initial->c : Matrix::Zero(hidden_dim_, batch);
    ws.tanh_c.resize(hidden_dim_, n);
  } else {
    ws.hn.resize(hidden_dim_, n);
  }
  // The input projections of all steps in one product: W_ih x + b_ih.
  ws.gates.resize(gh, n);
  ws.gates.colwise() = params_.segment(bIh(), gh);
  detail::gemm(true, false, gh, static_cast<int>(n), input_dim_, Scalar(1), params_.data() + wIh(),
               input_dim_, ws.x.data(), input_dim_, Scalar(1), ws.gates.data(), gh);
  for (int t = 0; t < ws.steps; ++t) {
    if (cell_ == RecurrentCell::Lstm)
      lstmStep(t, ws);
    else
      gruStep(t, ws);
    holdPaddedColumns(t, ws);
  }
  return ws.hs.rightCols(n);
}

template <class Scalar>
typename BasicRecurrent<Scalar>::State BasicRecurrent<Scalar>::finalState(
    const Workspace& ws) const {
  if (ws.steps < 1) throw InputError("recurrent layer: no forward pass to take a state from");
  State s;
  s.h = ws.hs.rightCols(ws.batch);
  if (cell_ == RecurrentCell::Lstm) s.c = ws.cs.rightCols(ws.batch);
  return s;
}

/// ws.hp = W_hh h_{t-1} + b_hh for step t.
template <class Scalar>
void BasicRecurrent<Scalar>::hiddenProjection(int t, Workspace& ws) const {
  const int gh = gates() * hidden_dim_;
  ws.hp.resize(gh, ws.batch);
  ws.hp.colwise() = params_.segment(bHh(), gh);
  detail::gemm(true, false, gh, ws.batch, hidden_dim_, Scalar(1), params_.data() + wHh(),
               hidden_dim_, ws.hs.data() + Eigen::Index(t) * ws.batch * hidden_dim_, hidden_dim_,
               Scalar(1), ws.hp.data(), gh);
}

template <class Scalar>
void BasicRecurrent<Scalar>::lstmStep(int t, Workspace& ws) const {
  const int h = hidden_dim_;
  const Eigen::Index col = Eigen::Index(t) * ws.batch, next = col + ws.batch;
  hiddenProjection(t, ws);
  auto g = ws.gates.middleCols(col, ws.batch);
  g += ws.hp;
  g.topRows(2 * h) = g.topRows(2 * h).array().logistic().matrix();  // i, f
  g.middleRows(2 * h, h) = g.middleRows(2 * h, h).array().tanh().matrix();
  g.bottomRows(h) = g.bottomRows(h).array().logistic().matrix();  // o
  const auto i = g.topRows(h).array();
  const auto f = g.middleRows(h, h).array();
  const auto gg = g.middleRows(2 * h, h).array();
  const auto o = g.bottomRows(h).array();
  auto c = ws.cs.middleCols(next, ws.batch);
  c = (f * ws.cs.middleCols(col, ws.batch).array() + i * gg).matrix();
  auto tanh_c = ws.tanh_c.middleCols(col, ws.batch);
  tanh_c = c.array().tanh().matrix();
  ws.hs.middleCols(next, ws.batch) = (o * tanh_c.array()).matrix();
}

template <class Scalar>
void BasicRecurrent<Scalar>::gruStep(int t, Workspace& ws) const {
  const int h = hidden_dim_;
  const Eigen::Index col = Eigen::Index(t) * ws.batch, next = col + ws.batch;
  hiddenProjection(t, ws);
  auto g = ws.gates.middleCols(col, ws.batch);
  g.topRows(2 * h) = (g.topRows(2 * h) + ws.hp.topRows(2 * h)).array().logistic().matrix();
  auto hn = ws.hn.middleCols(col, ws.batch);
  hn = ws.hp.bottomRows(h);
  g.bottomRows(h) = (g.bottomRows(h).array() + g.topRows(h).array() * hn.array()).tanh().matrix();
  const auto z = g.middleRows(h, h).array();
  const auto n = g.bottomRows(h).array();
  ws.hs.middleCols(next, ws.batch) =
      ((Scalar(1) - z) * n + z * ws.hs.middleCols(col, ws.batch).array()).matrix();
}

/// Padding columns of step t carry the previous state unchanged.
template <class Scalar>
void BasicRecurrent<Scalar>::holdPaddedColumns(int t, Workspace& ws) const {
  const bool lstm = cell_ == RecurrentCell::Lstm;
  forEachPadded(ws, t, [&](Eigen::Index col, int) {
    ws.hs.col(col + ws.batch) = ws.hs.col(col);
    if (lstm) ws.cs.col(col + ws.batch) = ws.cs.col(col);
  });
}

template <class Scalar>
const typename BasicRecurrent<Scalar>::InputGradients& BasicRecurrent<Scalar>::backward(
    const Eigen::Ref<const Matrix>& dh, int burn_in, Workspace& ws, Vector& grads,
    const State* d_final) const {
  const int steps = ws.steps, batch = ws.batch;
  if (steps < 1) throw InputError("recurrent backward: no forward pass to differentiate");
  if (burn_in < 0 || burn_in >= steps)
    throw InputError("recurrent backward: burn-in must be in [0, " + std::to_string(steps - 1) +
                     "] for " + std::to_string(steps) + " steps, got " + std::to_string(burn_in));
  const Eigen::Index m = Eigen::Index(steps - burn_in) * batch;
  const Eigen::Index off = Eigen::Index(burn_in) * batch;
  if (dh.rows() != hidden_dim_ || dh.cols() != m)
    throw InputError("recurrent backward: dL/dh must be " + dims(hidden_dim_, m) +
                     " (the steps after burn-in), got " + dims(dh.rows(), dh.cols()));
  if (d_final) checkState(*d_final, batch, "final-state gradient");
  const bool lstm = cell_ == RecurrentCell::Lstm;
  const int gh = gates() * hidden_dim_;
  const Eigen::Index n = Eigen::Index(steps) * batch;
  if (grads.size() != numParams()) grads.resize(numParams());
  ws.dxp.resize(gh, n);
  if (!lstm) ws.dhp.resize(gh, n);
  ws.dh = d_final ? d_final->h : Matrix::Zero(hidden_dim_, batch);
  if (lstm) ws.dc = d_final ? d_final->c : Matrix::Zero(hidden_dim_, batch);
  for (int t = steps - 1; t >= burn_in; --t) {
    ws.dh += dh.middleCols(Eigen::Index(t - burn_in) * batch, batch);
    if (lstm)
      lstmStepBackward(t, ws);
    else
      gruStepBackward(t, ws);
  }
  // Parameter and input gradients of all trained steps in one product each.
  const Matrix& dhp = lstm ? ws.dxp : ws.dhp;  // LSTM: the same pre-activations
  const int mi = static_cast<int>(m);
  Scalar* g = grads.data();
  detail::gemm(false, true, input_dim_, gh, mi, Scalar(1), ws.x.data() + off * input_dim_,
               input_dim_, ws.dxp.data() + off * gh, gh, Scalar(0), g + wIh(), input_dim_);
  detail::gemm(false, true, hidden_dim_, gh, mi, Scalar(1), ws.hs.data() + off * hidden_dim_,
               hidden_dim_, dhp.data() + off * gh, gh, Scalar(0), g + wHh(), hidden_dim_);
  grads.segment(bIh(), gh) = ws.dxp.rightCols(m).rowwise().sum();
  grads.segment(bHh(), gh) = dhp.rightCols(m).rowwise().sum();
  ws.grad.dx.resize(input_dim_, n);
  ws.grad.dx.leftCols(off).setZero();
  detail::gemm(false, false, input_dim_, mi, gh, Scalar(1), params_.data() + wIh(), input_dim_,
               ws.dxp.data() + off * gh, gh, Scalar(0), ws.grad.dx.data() + off * input_dim_,
               input_dim_);
  ws.grad.d_start.h = ws.dh;
  ws.grad.d_start.c = lstm ? ws.dc : Matrix();
  return ws.grad;
}

/// On entry ws.dh = dL/dh_t and ws.dc = dL/dc_t from later steps; on exit the same for t - 1,
/// with the pre-activation gradients of step t in ws.dxp.
template <class Scalar>
void BasicRecurrent<Scalar>::lstmStepBackward(int t, Workspace& ws) const {
  const int h = hidden_dim_;
  const Eigen::Index col = Eigen::Index(t) * ws.batch;
  const auto g = ws.gates.middleCols(col, ws.batch);
  const auto i = g.topRows(h).array();
  const auto f = g.middleRows(h, h).array();
  const auto gg = g.middleRows(2 * h, h).array();
  const auto o = g.bottomRows(h).array();
  const auto tanh_c = ws.tanh_c.middleCols(col, ws.batch).array();
  const auto c_prev = ws.cs.middleCols(col, ws.batch).array();
  const auto dh = ws.dh.array();
  ws.dc_total = (ws.dc.array() + dh * o * (Scalar(1) - tanh_c.square())).matrix();
  const auto dc = ws.dc_total.array();
  auto d = ws.dxp.middleCols(col, ws.batch);
  d.topRows(h) = (dc * gg * i * (Scalar(1) - i)).matrix();
  d.middleRows(h, h) = (dc * c_prev * f * (Scalar(1) - f)).matrix();
  d.middleRows(2 * h, h) = (dc * i * (Scalar(1) - gg.square())).matrix();
  d.bottomRows(h) = (dh * tanh_c * o * (Scalar(1) - o)).matrix();
  forEachPadded(ws, t, [&](Eigen::Index c, int) { ws.dxp.col(c).setZero(); });
  ws.dh_prev.resize(h, ws.batch);
  detail::gemm(false, false, h, ws.batch, gates() * h, Scalar(1), params_.data() + wHh(), h,
               ws.dxp.data() + col * gates() * h, gates() * h, Scalar(0), ws.dh_prev.data(), h);
  ws.dc_total.array() *= f;
  forEachPadded(ws, t, [&](Eigen::Index, int b) {
    ws.dh_prev.col(b) = ws.dh.col(b);
    ws.dc_total.col(b) = ws.dc.col(b);
  });
  std::swap(ws.dh, ws.dh_prev);
  std::swap(ws.dc, ws.dc_total);
}

/// As lstmStepBackward; the hidden-side pre-activation gradients differ from the input-side
/// ones in the n rows (r * dL/dn'), so they go to ws.dhp.
template <class Scalar>
void BasicRecurrent<Scalar>::gruStepBackward(int t, Workspace& ws) const {
  const int h = hidden_dim_;
  const Eigen::Index col = Eigen::Index(t) * ws.batch;
  const auto g = ws.gates.middleCols(col, ws.batch);
  const auto r = g.topRows(h).array();
  const auto z = g.middleRows(h, h).array();
  const auto n = g.bottomRows(h).array();
  const auto h_prev = ws.hs.middleCols(col, ws.batch).array();
  const auto hn = ws.hn.middleCols(col, ws.batch).array();
  const auto dh = ws.dh.array();
  auto dx = ws.dxp.middleCols(col, ws.batch);
  auto dhh = ws.dhp.middleCols(col, ws.batch);
  dx.bottomRows(h) = (dh * (Scalar(1) - z) * (Scalar(1) - n.square())).matrix();
  const auto dn = dx.bottomRows(h).array();  // dL/d(pre-activation of n)
  dx.topRows(h) = (dn * hn * r * (Scalar(1) - r)).matrix();
  dx.middleRows(h, h) = (dh * (h_prev - n) * z * (Scalar(1) - z)).matrix();
  dhh.topRows(2 * h) = dx.topRows(2 * h);
  dhh.bottomRows(h) = (dn * r).matrix();
  forEachPadded(ws, t, [&](Eigen::Index c, int) {
    ws.dxp.col(c).setZero();
    ws.dhp.col(c).setZero();
  });
  ws.dh_prev.resize(h, ws.batch);
  detail::gemm(false, false, h, ws.batch, gates() * h, Scalar(1), params_.data() + wHh(), h,
               ws.dhp.data() + col * gates() * h, gates() * h, Scalar(0), ws.dh_prev.data(), h);
  ws.dh_prev.array() += dh * z;
  forEachPadded(ws, t, [&](Eigen::Index, int b) { ws.dh_prev.col(b) = ws.dh.col(b); });
  std::swap(ws.dh, ws.dh_prev);
}

template class BasicRecurrent<float>;
template class BasicRecurrent<double>;

}  // namespace hybridnav::nn
