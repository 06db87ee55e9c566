// BasicRecurrentMlp: a recurrent layer over the leading input rows, an MLP head over its output
// and the passthrough rows; Adam and Polyak averaging over its two parameter blocks.
#include "hybridnav/nn/recurrent_mlp.hpp"

#include <string>
#include <utility>

#include "hybridnav/core/error.hpp"
#include "hybridnav/nn/limits.hpp"

namespace hybridnav::nn {

using core::InputError;

void RecurrentEncoder::validate() const {
  if (hidden < 1 || hidden > kMaxLayerWidth)
    throw InputError("recurrent encoder.hidden must be in [1, " + std::to_string(kMaxLayerWidth) +
                     "], got " + std::to_string(hidden));
  if (input_rows < 1)
    throw InputError("recurrent encoder.input_rows must be >= 1, got " +
                     std::to_string(input_rows));
}

template <class Scalar>
BasicRecurrentMlp<Scalar>::BasicRecurrentMlp(int input_dim, const RecurrentEncoder& encoder,
                                             std::vector<Layer> head)
    : input_dim_(input_dim), encoder_(encoder) {
  encoder_.validate();
  if (encoder_.input_rows > input_dim)
    throw InputError("recurrent encoder.input_rows (" + std::to_string(encoder_.input_rows) +
                     ") exceeds the input's " + std::to_string(input_dim) + " rows");
  recurrent_ = Recurrent(encoder_.cell, encoder_.input_rows, encoder_.hidden);
  head_ = Head(encoder_.hidden + passthroughRows(), std::move(head));
}

template <class Scalar>
BasicRecurrentMlp<Scalar>::BasicRecurrentMlp(int input_dim, const RecurrentEncoder& encoder,
                                             std::vector<Layer> head, core::Rng& rng)
    : BasicRecurrentMlp(input_dim, encoder, std::move(head)) {
  initialize(rng);
}

template <class Scalar>
void BasicRecurrentMlp<Scalar>::initialize(core::Rng& rng) {
  recurrent_.initialize(rng);
  head_.initialize(rng);
}

template <class Scalar>
const typename BasicRecurrentMlp<Scalar>::Matrix& BasicRecurrentMlp<Scalar>::forward(
    const Eigen::Ref<const Matrix>& x, int batch, int burn_in, Workspace& ws, const State* initial,
    const RowVector* observed) const {
  if (x.rows() != input_dim_)
    throw InputError("recurrent network forward: input must have " + std::to_string(input_dim_) +
                     " rows, got " + std::to_string(x.rows()));
  const Eigen::Ref<const Matrix> h =
      recurrent_.forward(x.topRows(encoder_.input_rows), batch, ws.recurrent, initial, observed);
  const int steps = ws.recurrent.steps;
  if (burn_in < 0 || burn_in >= steps)
    throw InputError("recurrent network forward: burn-in must be in [0, " +
                     std::to_string(steps - 1) + "] for " + std::to_string(steps) + " steps, got " +
                     std::to_string(burn_in));
  ws.burn_in = burn_in;
  const Eigen::Index trained = Eigen::Index(steps - burn_in) * batch;
  ws.head_input.resize(encoder_.hidden + passthroughRows(), trained);
  ws.head_input.topRows(encoder_.hidden) = h.rightCols(trained);
  ws.head_input.bottomRows(passthroughRows()) = x.bottomRows(passthroughRows()).rightCols(trained);
  return head_.forward(ws.head_input, ws.head);
}

template <class Scalar>
const typename BasicRecurrentMlp<Scalar>::Matrix& BasicRecurrentMlp<Scalar>::backward(
    const Eigen::Ref<const Matrix>& dy, Workspace& ws, Gradients& grads) const {
  const Matrix& d_head_input = head_.backwardWithInputGradient(dy, ws.head, grads.head);
  const auto& g = recurrent_.backward(d_head_input.topRows(encoder_.hidden), ws.burn_in,
                                      ws.recurrent, grads.recurrent);
  const Eigen::Index trained = d_head_input.cols();
  ws.dx.resize(input_dim_, g.dx.cols());
  ws.dx.topRows(encoder_.input_rows) = g.dx;
  auto pass = ws.dx.bottomRows(passthroughRows());
  pass.leftCols(g.dx.cols() - trained).setZero();
  pass.rightCols(trained) = d_head_input.bottomRows(passthroughRows());
  return ws.dx;
}

template <class Scalar>
Eigen::Ref<const typename BasicRecurrentMlp<Scalar>::Matrix>
BasicRecurrentMlp<Scalar>::passthroughGradient(const Eigen::Ref<const Matrix>& dy,
                                               Workspace& ws) const {
  return head_.inputGradient(dy, ws.head).bottomRows(passthroughRows());
}

template <class Scalar>
const typename BasicRecurrentMlp<Scalar>::Matrix& BasicRecurrentMlp<Scalar>::act(
    const Eigen::Ref<const Matrix>& obs, State& state) {
  const Matrix& y = forward(obs, static_cast<int>(obs.cols()), 0, ws_, &state);
  state = finalState(ws_);
  return y;
}

template class BasicRecurrentMlp<float>;
template class BasicRecurrentMlp<double>;

RecurrentMlpAdam::RecurrentMlpAdam(const RecurrentMlp& net, const AdamConfig& config)
    : recurrent_(net.recurrent().numParams(), config), head_(net.head().numParams(), config) {}

void RecurrentMlpAdam::step(RecurrentMlp& net, const RecurrentMlp::Gradients& grads) {
  recurrent_.step(net.recurrent().params(), grads.recurrent);
  head_.step(net.head().params(), grads.head);
}

void polyak(RecurrentMlp& target, const RecurrentMlp& source, float tau) {
  polyak(target.recurrent().params(), source.recurrent().params(), tau);
  polyak(target.head().params(), source.head().params(), tau);
}

}  // namespace hybridnav::nn
