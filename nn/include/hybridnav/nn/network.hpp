#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "hybridnav/core/random.hpp"

namespace hybridnav::nn {

/// \brief Fully connected layer y = W x + b (PyTorch nn.Linear); W is stored (out, in) row-major.
struct Linear {
  int out_features = 0;
};
/// \brief max(x, 0) elementwise.
struct Relu {};
/// \brief x for x > 0, negative_slope * x otherwise.
struct LeakyRelu {
  float negative_slope = 0.01f;
};
/// \brief tanh(x) elementwise.
struct Tanh {};

/// \brief Activation fused into a Conv1d (applied to its feature maps, never to passthrough rows).
enum class Activation { Identity, Relu, LeakyRelu, Tanh };

/// \brief 1D convolution over the scan block of each sample (PyTorch nn.Conv1d, no padding,
/// no dilation), weight (out_channels, in_channels, kernel) row-major.
///
/// Each input column holds `in_channels` blocks of `length` values (channel-major, the layout
/// of a PyTorch (C, L) tensor) followed by `passthrough` rows (goal, last action, ...). The
/// output holds `out_channels` blocks of `length_out = (length - kernel) / stride + 1` values
/// followed by the same passthrough rows, unchanged: flattening the feature maps and
/// concatenating the other inputs is implicit, so a following Linear sees both.
/// `length` is inferred from the input size.
struct Conv1d {
  int in_channels = 1;
  int out_channels = 16;
  int kernel = 5;
  int stride = 1;
  int passthrough = 0;
  Activation activation = Activation::Relu;
  float negative_slope = 0.01f;  ///< used when activation is LeakyRelu
};

using Layer = std::variant<Linear, Relu, LeakyRelu, Tanh, Conv1d>;

/// \brief Layers of an MLP: Linear + `hidden_activation` per hidden width, then Linear(outputs),
/// optionally followed by `output_activation` (Tanh for a bounded actor).
std::vector<Layer> mlpLayers(const std::vector<int>& hidden, int outputs,
                             Layer hidden_activation = Relu{},
                             std::optional<Layer> output_activation = std::nullopt);

/// \brief A stack of Conv1d stages over the scan part of an observation (the 1D-conv
/// architecture of the imperfect-sensor study).
///
/// The observation starts with `channels` blocks of `bins` values (channel-major: stacked
/// frames, or frames plus validity masks, one block each); everything after them is passed
/// through to the MLP head.
struct ConvEncoder {
  struct Stage {
    int out_channels = 16;
    int kernel = 5;
    int stride = 2;
  };
  int channels = 1;  ///< input channels: stacked frames K (x2 with a validity channel each)
  int bins = 0;      ///< scan bins per channel
  std::vector<Stage> stages{{16, 5, 2}, {16, 3, 2}};
  Activation activation = Activation::Relu;

  /// \brief Throws InputError when a stage does not fit the scan length.
  void validate() const;
  /// \brief Rows of the observation the encoder reads: channels * bins.
  int inputRows() const { return channels * bins; }
};

/// \brief The Conv1d layers of `encoder` for an input with `passthrough` trailing rows.
std::vector<Layer> convEncoderLayers(const ConvEncoder& encoder, int passthrough);

/// \brief A feed-forward network built from a layer list, evaluated on batches.
///
/// A batch is a matrix with one sample per column (column-major, so each sample is
/// contiguous and the layer products are single GEMM calls routed to OpenBLAS). All
/// parameters live in one flat vector, laid out like the PyTorch state_dict of the same
/// nn.Sequential (per layer weight then bias, see tensors()); gradients use the same layout, so
/// Adam and Polyak averaging are one vector operation each. `forward` caches every activation;
/// `backward` and `inputGradient` use that cache. Copying a network copies its parameters
/// (target networks are copies).
///
/// Scalar is float for training; the double instantiation exists so that gradients can be
/// checked against finite differences tightly.
template <class Scalar>
class BasicMlp {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  /// \brief One parameter tensor: PyTorch name ("0.weight"), offset in params(), shape.
  struct Tensor {
    std::string name;
    Eigen::Index offset = 0;
    std::vector<int> shape;
    Eigen::Index size() const;
  };

  BasicMlp() = default;
  /// \brief Checks the shapes (InputError on a mismatch); parameters start at zero.
  BasicMlp(int input_dim, std::vector<Layer> layers);
  /// \brief As above, then initialise as PyTorch does by default.
  BasicMlp(int input_dim, std::vector<Layer> layers, core::Rng& rng);

  /// \brief PyTorch's default initialisation: weights and biases of Linear and Conv1d drawn
  /// from U(-1/sqrt(fan_in), 1/sqrt(fan_in)) (kaiming_uniform with a = sqrt(5)).
  void initialize(core::Rng& rng);

  int inputDim() const { return input_dim_; }
  int outputDim() const { return output_dim_; }
  Eigen::Index numParams() const { return params_.size(); }
  const std::vector<Layer>& layers() const { return layers_; }
  std::vector<Tensor> tensors() const;

  Vector& params() { return params_; }
  const Vector& params() const { return params_; }
  /// \brief dL/dparams of the last backward() (overwritten, not accumulated).
  Vector& grads() { return grads_; }
  const Vector& grads() const { return grads_; }

  /// \brief The activation caches of one forward/backward pass. A network owns one for the
  /// calls without a workspace argument; threads that evaluate the same parameters on
  /// different samples (data-parallel gradients) each bring their own.
  struct Workspace {
    std::vector<Matrix> acts;    // acts[i] = input of op i; acts.back() = output
    std::vector<Matrix> deltas;  // deltas[i] = dL/d acts[i]
    std::vector<Matrix> cols;    // im2col buffers of conv ops (kept for backward)
    Matrix conv_scratch;
    Matrix dcol_scratch;
  };

  /// \brief Output (outputDim x batch) for inputs x (inputDim x batch, batch >= 1). The result
  /// refers to an internal buffer, valid until the next forward().
  const Matrix& forward(const Eigen::Ref<const Matrix>& x) { return forward(x, ws_); }
  /// \brief The same, caching the activations in `ws` instead; the result lives in `ws`.
  const Matrix& forward(const Eigen::Ref<const Matrix>& x, Workspace& ws) const;
  /// \brief Output of the last forward().
  const Matrix& output() const { return ws_.acts.back(); }
  /// \brief Parameter gradients into grads() for dL/dy = dy (outputDim x batch) at the last
  /// forward(); the input gradient is not computed.
  void backward(const Eigen::Ref<const Matrix>& dy) { backward(dy, ws_, grads_); }
  /// \brief The same for the forward() that filled `ws`, writing the gradients into `grads`
  /// (numParams() values, overwritten).
  void backward(const Eigen::Ref<const Matrix>& dy, Workspace& ws, Vector& grads) const;
  /// \brief dL/dx (inputDim x batch) for dL/dy = dy at the last forward(); grads() untouched.
  /// This is how TD3 gets dQ/da from a critic.
  const Matrix& inputGradient(const Eigen::Ref<const Matrix>& dy) { return inputGradient(dy, ws_); }
  /// \brief The same for the forward() that filled `ws`; the result lives in `ws`.
  const Matrix& inputGradient(const Eigen::Ref<const Matrix>& dy, Workspace& ws) const;
  /// \brief backward() and inputGradient() in one pass: parameter gradients into `grads`
  /// (overwritten) and dL/dx returned (it lives in `ws`).
  const Matrix& backwardWithInputGradient(const Eigen::Ref<const Matrix>& dy, Workspace& ws,
                                          Vector& grads) const;

  /// \brief The same network with parameters converted to another scalar type.
  template <class Other>
  BasicMlp<Other> cast() const {
    BasicMlp<Other> out(input_dim_, layers_);
    out.params() = params_.template cast<Other>();
    return out;
  }

 private:
  enum class Kind { Linear, Activation, Conv1d };
  struct Op {
    Kind kind = Kind::Linear;
    int in = 0, out = 0;
    Activation act = Activation::Identity;
    Scalar slope = 0;
    Eigen::Index w = 0, b = 0;  // offsets of weight and bias in params_
    int c_in = 0, c_out = 0, len = 0, len_out = 0, kernel = 0, stride = 0, pass = 0;
    int layer_index = 0;
  };

  void build();
  void forwardOp(std::size_t i, Workspace& ws) const;
  void backwardOp(std::size_t i, Workspace& ws, Scalar* grads, bool input_grad) const;
  void runBackward(const Eigen::Ref<const Matrix>& dy, Workspace& ws, Scalar* grads,
                   std::size_t stop, bool input_grad_at_stop) const;
  void prepare(Workspace& ws) const;

  int input_dim_ = 0;
  int output_dim_ = 0;
  std::vector<Layer> layers_;
  std::vector<Op> ops_;
  Vector params_;
  Vector grads_;
  std::size_t first_param_op_ = 0;
  Workspace ws_;
};

extern template class BasicMlp<float>;
extern template class BasicMlp<double>;

using Mlp = BasicMlp<float>;

}  // namespace hybridnav::nn
