#pragma once

#include <Eigen/Core>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/nn/network.hpp"

namespace hybridnav::nn {

/// \brief The cell of a recurrent layer.
enum class RecurrentCell {
  Lstm,  ///< long short-term memory (Hochreiter & Schmidhuber 1997), PyTorch nn.LSTM
  Gru,   ///< gated recurrent unit (Cho et al. 2014), PyTorch nn.GRU
};

/// \brief One recurrent layer over a batch of sequences, exactly PyTorch's single-layer
/// nn.LSTM / nn.GRU, with backpropagation through time.
///
/// LSTM, gates in the order i, f, g, o:
///   i = sigma(W_ii x + b_ii + W_hi h + b_hi), f = sigma(...), g = tanh(...), o = sigma(...),
///   c' = f * c + i * g, h' = o * tanh(c').
/// GRU, gates in the order r, z, n, with b_hn inside the reset product:
///   r = sigma(W_ir x + b_ir + W_hr h + b_hr), z = sigma(W_iz x + b_iz + W_hz h + b_hz),
///   n = tanh(W_in x + b_in + r * (W_hn h + b_hn)), h' = (1 - z) * n + z * h.
/// Parameters live in one flat vector in the order of PyTorch's state_dict: weight_ih_l0
/// (G*H x I), weight_hh_l0 (G*H x H), bias_ih_l0 (G*H), bias_hh_l0 (G*H), weights row-major
/// (G = 4 for LSTM, 3 for GRU; H hidden units, I inputs).
///
/// Sequence layout: `steps` blocks of `batch` columns, step-major, so column t * batch + b is
/// step t of sequence b; inputs are I x (steps * batch) and hidden outputs H x (steps * batch).
/// A state is h (and c for LSTM), H x batch each. Steps can be marked as padding: a padding step
/// does not change the state and outputs the state it carries. A sequence that starts with
/// padding from a zero state therefore reaches its first real step in the zero state, as a
/// fresh episode does.
///
/// Burn-in: backward() takes the number K of leading steps that only warm up the state. No
/// gradient enters or crosses them: the parameter gradients sum over steps K.. only, the input
/// gradients of steps < K are zero, and the state gradient is reported for the state entering
/// step K (the initial state when K = 0), which the caller treats as a constant (R2D2, Kapturowski
/// et al. 2019).
///
/// Scalar is float for training; the double instantiation exists for finite-difference checks.
template <class Scalar>
class BasicRecurrent {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using RowVector = Eigen::Matrix<Scalar, 1, Eigen::Dynamic>;
  using Tensor = typename BasicMlp<Scalar>::Tensor;

  /// \brief Recurrent state: h, and c for LSTM (empty for GRU); H x batch each.
  struct State {
    Matrix h;
    Matrix c;
  };

  /// \brief Gradients that backward() returns besides the parameter gradients.
  struct InputGradients {
    Matrix dx;      ///< dL/dx, I x (steps * batch); zero for burn-in steps
    State d_start;  ///< dL/d(state entering step burn_in); the initial state when burn_in = 0
  };

  /// \brief Caches of one forward/backward pass (caller-owned, like BasicMlp::Workspace).
  struct Workspace {
    int steps = 0, batch = 0;
    Matrix x;            // inputs of the pass
    RowVector observed;  // 1 real step, 0 padding; empty: every step real
    Matrix gates;        // G*H x (steps * batch): activated gates per step
    Matrix hs, cs;       // H x ((steps + 1) * batch): block 0 the initial state, block t + 1 step t
    Matrix tanh_c;       // LSTM: tanh(c_t), H x (steps * batch)
    Matrix hn;           // GRU: W_hn h_{t-1} + b_hn, H x (steps * batch)
    Matrix hp;           // G*H x batch: W_hh h_{t-1} + b_hh of the current step
    Matrix dxp, dhp;     // G*H x (steps * batch): dL/d(input and hidden pre-activations)
    Matrix dh, dc, dh_prev, dc_total;  // H x batch carried through time
    InputGradients grad;
  };

  BasicRecurrent() = default;
  /// \brief Checks the sizes (InputError when < 1); parameters start at zero.
  BasicRecurrent(RecurrentCell cell, int input_dim, int hidden_dim);
  /// \brief As above, then initialise as PyTorch does by default.
  BasicRecurrent(RecurrentCell cell, int input_dim, int hidden_dim, core::Rng& rng);

  /// \brief PyTorch's default initialisation: every parameter from U(-1/sqrt(H), 1/sqrt(H)).
  void initialize(core::Rng& rng);

  RecurrentCell cell() const { return cell_; }
  int inputDim() const { return input_dim_; }
  int hiddenDim() const { return hidden_dim_; }
  /// \brief Gates per hidden unit: 4 (LSTM) or 3 (GRU).
  int gates() const { return cell_ == RecurrentCell::Lstm ? 4 : 3; }
  Eigen::Index numParams() const { return params_.size(); }
  /// \brief weight_ih_l0, weight_hh_l0, bias_ih_l0, bias_hh_l0 with offsets and shapes.
  std::vector<Tensor> tensors() const;

  Vector& params() { return params_; }
  const Vector& params() const { return params_; }

  /// \brief The zero state for `batch` sequences.
  State zeroState(int batch) const;

  /// \brief Runs the layer over x (I x (steps * batch), step-major), starting from `initial`
  /// (null: zeros). `observed` (null: every step real) holds 1 for a real step and 0 for
  /// padding, 1 x (steps * batch). Returns every step's h, H x (steps * batch), living in `ws`.
  Eigen::Ref<const Matrix> forward(const Eigen::Ref<const Matrix>& x, int batch, Workspace& ws,
                                   const State* initial = nullptr,
                                   const RowVector* observed = nullptr) const;
  /// \brief The state after the last step of the forward() that filled `ws`.
  State finalState(const Workspace& ws) const;

  /// \brief Backpropagation through time for the forward() that filled `ws`: `dh` holds dL/dh_t
  /// for the trained steps t = burn_in .. steps - 1 (H x ((steps - burn_in) * batch)),
  /// `d_final` (null: zero) dL/d(final state). Writes the parameter gradients into `grads`
  /// (numParams() values, overwritten) and returns the input and state gradients (in `ws`).
  /// 0 <= burn_in < steps.
  const InputGradients& backward(const Eigen::Ref<const Matrix>& dh, int burn_in, Workspace& ws,
                                 Vector& grads, const State* d_final = nullptr) const;

  /// \brief The same layer with parameters converted to another scalar type.
  template <class Other>
  BasicRecurrent<Other> cast() const {
    BasicRecurrent<Other> out(cell_, input_dim_, hidden_dim_);
    out.params() = params_.template cast<Other>();
    return out;
  }

 private:
  Eigen::Index wIh() const { return 0; }
  Eigen::Index wHh() const { return Eigen::Index(gates()) * hidden_dim_ * input_dim_; }
  Eigen::Index bIh() const { return wHh() + Eigen::Index(gates()) * hidden_dim_ * hidden_dim_; }
  Eigen::Index bHh() const { return bIh() + Eigen::Index(gates()) * hidden_dim_; }
  void hiddenProjection(int t, Workspace& ws) const;
  void lstmStep(int t, Workspace& ws) const;
  void gruStep(int t, Workspace& ws) const;
  void lstmStepBackward(int t, Workspace& ws) const;
  void gruStepBackward(int t, Workspace& ws) const;
  void holdPaddedColumns(int t, Workspace& ws) const;
  void checkState(const State& s, int batch, const char* what) const;

  RecurrentCell cell_ = RecurrentCell::Lstm;
  int input_dim_ = 0;
  int hidden_dim_ = 0;
  Vector params_;
};

extern template class BasicRecurrent<float>;
extern template class BasicRecurrent<double>;

using Recurrent = BasicRecurrent<float>;

}  // namespace hybridnav::nn
