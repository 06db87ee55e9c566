#pragma once

#include <Eigen/Core>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/nn/adam.hpp"
#include "hybridnav/nn/network.hpp"
#include "hybridnav/nn/recurrent.hpp"

namespace hybridnav::nn {

/// \brief A recurrent layer over the leading rows of each input (the MLP + LSTM architecture of
/// the imperfect-sensor study: an LSTM over the scan, goal and last action passed beside it).
struct RecurrentEncoder {
  RecurrentCell cell = RecurrentCell::Lstm;
  int hidden = 64;     ///< hidden units H (for LSTM also the cell size)
  int input_rows = 1;  ///< leading input rows the layer reads; the rest pass to the head

  /// \brief Throws InputError naming the field when a value is out of range.
  void validate() const;
};

/// \brief A recurrent encoder followed by an MLP head, over batches of sequences: the network
/// of a recurrent policy or critic.
///
/// Input rows [0, R) (R = encoder.input_rows: the scan, or the whole observation) feed the
/// recurrent layer; rows [R, inputDim()) are the passthrough part (goal and last action; for a
/// critic also the action) and are appended to the layer's output, so the head sees
/// [h_t; passthrough_t] at every step. A critic that puts the action last thus has dQ/da_t
/// from the head alone (passthroughGradient()), without backpropagation through time.
///
/// Sequences use BasicRecurrent's step-major layout: inputs inputDim() x (steps * batch),
/// column t * batch + b for step t of sequence b. Burn-in is fixed at forward(): the first
/// `burn_in` steps only warm up the recurrent state, the head runs on the later (trained)
/// steps only, and backward() sends no gradient into or through the burn-in steps. Outputs and
/// their gradients are outputDim() x ((steps - burn_in) * batch).
///
/// Parameters form two flat blocks, the recurrent layer's (PyTorch nn.LSTM / nn.GRU layout)
/// and the head's (BasicMlp's layout); Adam and Polyak averaging run per block
/// (RecurrentMlpAdam, polyak()), which for these elementwise updates is the same as running
/// them on the concatenation.
template <class Scalar>
class BasicRecurrentMlp {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using RowVector = Eigen::Matrix<Scalar, 1, Eigen::Dynamic>;
  using Recurrent = BasicRecurrent<Scalar>;
  using Head = BasicMlp<Scalar>;
  using State = typename Recurrent::State;

  /// \brief Parameter gradients per block, each in the layout of that block's params().
  struct Gradients {
    Vector recurrent;
    Vector head;
  };

  /// \brief Caches of one forward/backward pass (caller-owned).
  struct Workspace {
    typename Recurrent::Workspace recurrent;
    typename Head::Workspace head;
    Matrix head_input;  // (H + passthrough) x (trained steps * batch)
    Matrix dx;          // dL/dx of the last backward(), inputDim() x (steps * batch)
    int burn_in = 0;
  };

  BasicRecurrentMlp() = default;
  /// \brief Checks the shapes (InputError on a mismatch); parameters start at zero. The head's
  /// input is encoder.hidden + passthroughRows().
  BasicRecurrentMlp(int input_dim, const RecurrentEncoder& encoder, std::vector<Layer> head);
  /// \brief As above, then initialise both blocks as PyTorch does (recurrent layer first).
  BasicRecurrentMlp(int input_dim, const RecurrentEncoder& encoder, std::vector<Layer> head,
                    core::Rng& rng);

  void initialize(core::Rng& rng);

  int inputDim() const { return input_dim_; }
  int outputDim() const { return head_.outputDim(); }
  int passthroughRows() const { return input_dim_ - encoder_.input_rows; }
  const RecurrentEncoder& encoder() const { return encoder_; }
  Eigen::Index numParams() const { return recurrent_.numParams() + head_.numParams(); }

  Recurrent& recurrent() { return recurrent_; }
  const Recurrent& recurrent() const { return recurrent_; }
  Head& head() { return head_; }
  const Head& head() const { return head_; }

  /// \brief The zero state of `batch` sequences (the state at an episode start).
  State zeroState(int batch) const { return recurrent_.zeroState(batch); }

  /// \brief Outputs of the trained steps, outputDim() x ((steps - burn_in) * batch), for inputs
  /// x (inputDim() x (steps * batch)), 0 <= burn_in < steps. `initial` (null: zeros) and
  /// `observed` (null: every step real; else 1 x (steps * batch) with 0 for padding) as in
  /// BasicRecurrent::forward. The result lives in `ws`.
  const Matrix& forward(const Eigen::Ref<const Matrix>& x, int batch, int burn_in, Workspace& ws,
                        const State* initial = nullptr, const RowVector* observed = nullptr) const;
  /// \brief The recurrent state after the last step of the forward() that filled `ws`.
  State finalState(const Workspace& ws) const { return recurrent_.finalState(ws.recurrent); }

  /// \brief Backward through head and recurrent layer for dL/doutput = dy (as forward's
  /// result): parameter gradients into `grads` (overwritten); returns dL/dx (inputDim() x
  /// (steps * batch), zero on burn-in steps; lives in `ws`).
  const Matrix& backward(const Eigen::Ref<const Matrix>& dy, Workspace& ws, Gradients& grads) const;
  /// \brief dL/d(state entering the first trained step) of the last backward() on `ws`.
  const State& startGradient(const Workspace& ws) const { return ws.recurrent.grad.d_start; }
  /// \brief dL/d(passthrough rows) of the trained steps, passthroughRows() x ((steps - burn_in)
  /// * batch), through the head only; no parameter gradients. This is how a recurrent TD3
  /// actor gets dQ/da from a critic whose action rows come last.
  Eigen::Ref<const Matrix> passthroughGradient(const Eigen::Ref<const Matrix>& dy,
                                               Workspace& ws) const;

  /// \brief One step for deployment: obs (inputDim() x batch), `state` advanced in place (start
  /// an episode with zeroState(batch)). The result refers to an internal buffer.
  const Matrix& act(const Eigen::Ref<const Matrix>& obs, State& state);

  /// \brief The same network with parameters converted to another scalar type.
  template <class Other>
  BasicRecurrentMlp<Other> cast() const {
    BasicRecurrentMlp<Other> out(input_dim_, encoder_, head_.layers());
    out.recurrent().params() = recurrent_.params().template cast<Other>();
    out.head().params() = head_.params().template cast<Other>();
    return out;
  }

 private:
  int input_dim_ = 0;
  RecurrentEncoder encoder_;
  Recurrent recurrent_;
  Head head_;
  Workspace ws_;  // for act()
};

extern template class BasicRecurrentMlp<float>;
extern template class BasicRecurrentMlp<double>;

using RecurrentMlp = BasicRecurrentMlp<float>;

/// \brief Adam for a RecurrentMlp: one torch.optim.Adam state per parameter block. Both blocks
/// step together, so this is one Adam over the network's parameters.
class RecurrentMlpAdam {
 public:
  RecurrentMlpAdam() = default;
  /// \brief State for the blocks of `net`; throws InputError on a bad config.
  RecurrentMlpAdam(const RecurrentMlp& net, const AdamConfig& config);

  /// \brief One update of `net` with gradients from its backward().
  void step(RecurrentMlp& net, const RecurrentMlp::Gradients& grads);

  const Adam& recurrent() const { return recurrent_; }
  const Adam& head() const { return head_; }

 private:
  Adam recurrent_;
  Adam head_;
};

/// \brief Polyak averaging target <- tau * source + (1 - tau) * target of both blocks.
void polyak(RecurrentMlp& target, const RecurrentMlp& source, float tau);

}  // namespace hybridnav::nn
