// Layers of BasicMlp: shapes, PyTorch initialisation, batched forward and backward passes.
#include "hybridnav/nn/network.hpp"

#include <cmath>
#include <cstring>
#include <string>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "gemm.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/nn/limits.hpp"

namespace hybridnav::nn {
namespace {

using core::InputError;

std::string layerName(std::size_t index, const char* kind) {
  return "network layer " + std::to_string(index) + " (" + kind + ")";
}

void require(bool ok, std::size_t index, const char* kind, const std::string& what) {
  if (!ok) throw InputError(layerName(index, kind) + ": " + what);
}

/// out[i] = key[i] > 0 ? in[i] : slope * in[i], branch-free; out may alias in or key.
/// Eigen 3.4 does not vectorise select(), and the sign of ReLU inputs is unpredictable, so
/// the branchy form costs a mispredicted branch per element.
void maskedScale(float* out, const float* in, const float* key, Eigen::Index n, float slope) {
  Eigen::Index i = 0;
#ifdef __SSE2__
  const __m128 zero = _mm_setzero_ps(), s = _mm_set1_ps(slope);
  for (; i + 4 <= n; i += 4) {
    const __m128 mask = _mm_cmpgt_ps(_mm_loadu_ps(key + i), zero);
    const __m128 v = _mm_loadu_ps(in + i);
    _mm_storeu_ps(out + i, _mm_or_ps(_mm_and_ps(mask, v), _mm_andnot_ps(mask, _mm_mul_ps(s, v))));
  }
#endif
  for (; i < n; ++i) out[i] = key[i] > 0.0f ? in[i] : slope * in[i];
}

void maskedScale(double* out, const double* in, const double* key, Eigen::Index n, double slope) {
  Eigen::Index i = 0;
#ifdef __SSE2__
  const __m128d zero = _mm_setzero_pd(), s = _mm_set1_pd(slope);
  for (; i + 2 <= n; i += 2) {
    const __m128d mask = _mm_cmpgt_pd(_mm_loadu_pd(key + i), zero);
    const __m128d v = _mm_loadu_pd(in + i);
    _mm_storeu_pd(out + i, _mm_or_pd(_mm_and_pd(mask, v), _mm_andnot_pd(mask, _mm_mul_pd(s, v))));
  }
#endif
  for (; i < n; ++i) out[i] = key[i] > 0.0 ? in[i] : slope * in[i];
}

/// y = f(x) for `cols` columns of `rows` values (leading dimensions ldx, ldy); y may be x.
template <class Scalar>
void activate(Activation act, Scalar slope, const Scalar* x, Eigen::Index ldx, Scalar* y,
              Eigen::Index ldy, Eigen::Index rows, Eigen::Index cols) {
  using Array = Eigen::Array<Scalar, Eigen::Dynamic, 1>;
  for (Eigen::Index j = 0; j < cols; ++j) {
    const Scalar* xj = x + j * ldx;
    Scalar* yj = y + j * ldy;
    switch (act) {
      case Activation::Identity:
        if (yj != xj) Eigen::Map<Array>(yj, rows) = Eigen::Map<const Array>(xj, rows);
        break;
      case Activation::Relu:
        Eigen::Map<Array>(yj, rows) = Eigen::Map<const Array>(xj, rows).max(Scalar(0));
        break;
      case Activation::LeakyRelu:
        maskedScale(yj, xj, xj, rows, slope);
        break;
      case Activation::Tanh:
        Eigen::Map<Array>(yj, rows) = Eigen::Map<const Array>(xj, rows).tanh();
        break;
    }
  }
}

/// dx = dy * f'(.) expressed through the activation's output y (ReLU and LeakyReLU keep the
/// sign of their input for slope >= 0; tanh' = 1 - y^2); dx may be dy. Same layout as activate.
template <class Scalar>
void activationGradient(Activation act, Scalar slope, const Scalar* y, Eigen::Index ldy,
                        const Scalar* dy, Eigen::Index lddy, Scalar* dx, Eigen::Index lddx,
                        Eigen::Index rows, Eigen::Index cols) {
  using Array = Eigen::Array<Scalar, Eigen::Dynamic, 1>;
  for (Eigen::Index j = 0; j < cols; ++j) {
    const Scalar* yj = y + j * ldy;
    const Scalar* dyj = dy + j * lddy;
    Scalar* dxj = dx + j * lddx;
    switch (act) {
      case Activation::Identity:
        if (dxj != dyj) Eigen::Map<Array>(dxj, rows) = Eigen::Map<const Array>(dyj, rows);
        break;
      case Activation::Relu:
        maskedScale(dxj, dyj, yj, rows, Scalar(0));
        break;
      case Activation::LeakyRelu:
        maskedScale(dxj, dyj, yj, rows, slope);
        break;
      case Activation::Tanh:
        Eigen::Map<Array>(dxj, rows) = Eigen::Map<const Array>(dyj, rows) *
                                       (Scalar(1) - Eigen::Map<const Array>(yj, rows).square());
        break;
    }
  }
}

/// out = sum of the columns of m (a bias gradient), column by column so the access is contiguous.
template <class M, class Out>
void sumColumns(const M& m, Out&& out) {
  out = m.col(0);
  for (Eigen::Index j = 1; j < m.cols(); ++j) out += m.col(j);
}

}  // namespace

std::vector<Layer> mlpLayers(const std::vector<int>& hidden, int outputs, Layer hidden_activation,
                             std::optional<Layer> output_activation) {
  std::vector<Layer> layers;
  for (int width : hidden) {
    layers.push_back(Linear{width});
    layers.push_back(hidden_activation);
  }
  layers.push_back(Linear{outputs});
  if (output_activation) layers.push_back(*output_activation);
  return layers;
}

void ConvEncoder::validate() const {
  if (channels < 1)
    throw InputError("encoder.channels must be >= 1, got " + std::to_string(channels));
  if (bins < 1) throw InputError("encoder.bins must be >= 1, got " + std::to_string(bins));
  if (stages.empty()) throw InputError("encoder.stages must not be empty");
  int length = bins;
  for (std::size_t s = 0; s < stages.size(); ++s) {
    const std::string field = "encoder.stages[" + std::to_string(s) + "]";
    const Stage& st = stages[s];
    if (st.out_channels < 1 || st.kernel < 1 || st.stride < 1)
      throw InputError(field + ": out_channels, kernel and stride must be >= 1, got " +
                       std::to_string(st.out_channels) + ", " + std::to_string(st.kernel) + ", " +
                       std::to_string(st.stride));
    if (st.kernel > length)
      throw InputError(field + ".kernel (" + std::to_string(st.kernel) +
                       ") exceeds the feature length " + std::to_string(length));
    length = (length - st.kernel) / st.stride + 1;
  }
}

std::vector<Layer> convEncoderLayers(const ConvEncoder& encoder, int passthrough) {
  encoder.validate();
  std::vector<Layer> layers;
  int channels = encoder.channels;
  for (const auto& st : encoder.stages) {
    layers.push_back(
        Conv1d{channels, st.out_channels, st.kernel, st.stride, passthrough, encoder.activation});
    channels = st.out_channels;
  }
  return layers;
}

template <class Scalar>
Eigen::Index BasicMlp<Scalar>::Tensor::size() const {
  Eigen::Index n = 1;
  for (int d : shape) n *= d;
  return n;
}

template <class Scalar>
BasicMlp<Scalar>::BasicMlp(int input_dim, std::vector<Layer> layers)
    : input_dim_(input_dim), layers_(std::move(layers)) {
  build();
}

template <class Scalar>
BasicMlp<Scalar>::BasicMlp(int input_dim, std::vector<Layer> layers, core::Rng& rng)
    : BasicMlp(input_dim, std::move(layers)) {
  initialize(rng);
}

template <class Scalar>
void BasicMlp<Scalar>::build() {
  if (input_dim_ < 1 || input_dim_ > kMaxRows)
    throw InputError("network input dimension must be in [1, " + std::to_string(kMaxRows) +
                     "], got " + std::to_string(input_dim_));
  if (layers_.empty()) throw InputError("network needs at least one layer");
  int dim = input_dim_;
  Eigen::Index offset = 0;
  ops_.clear();
  for (std::size_t li = 0; li < layers_.size(); ++li) {
    Op op;
    op.in = dim;
    op.layer_index = static_cast<int>(li);
    std::visit(
        [&](const auto& layer) {
          using T = std::decay_t<decltype(layer)>;
          if constexpr (std::is_same_v<T, Linear>) {
            require(layer.out_features >= 1 && layer.out_features <= kMaxLayerWidth, li, "Linear",
                    "out_features must be in [1, " + std::to_string(kMaxLayerWidth) + "], got " +
                        std::to_string(layer.out_features));
            op.kind = Kind::Linear;
            op.out = layer.out_features;
            op.w = offset;
            op.b = offset + Eigen::Index(op.out) * op.in;
            offset = op.b + op.out;
          } else if constexpr (std::is_same_v<T, Conv1d>) {
            const char* kind = "Conv1d";
            require(layer.in_channels >= 1 && layer.out_channels >= 1 && layer.kernel >= 1 &&
                        layer.stride >= 1 && layer.passthrough >= 0,
                    li, kind, "channels, kernel and stride must be >= 1 and passthrough >= 0");
            require(layer.in_channels <= kMaxLayerWidth && layer.out_channels <= kMaxLayerWidth, li,
                    kind,
                    "in_channels and out_channels must be at most " +
                        std::to_string(kMaxLayerWidth) + ", got " +
                        std::to_string(layer.in_channels) + " and " +
                        std::to_string(layer.out_channels));
            const int scan = dim - layer.passthrough;
            require(scan > 0 && scan % layer.in_channels == 0, li, kind,
                    "input of " + std::to_string(dim) + " rows minus passthrough " +
                        std::to_string(layer.passthrough) + " is not a positive multiple of " +
                        "in_channels " + std::to_string(layer.in_channels));
            op.kind = Kind::Conv1d;
            op.c_in = layer.in_channels;
            op.c_out = layer.out_channels;
            op.len = scan / layer.in_channels;
            require(layer.kernel <= op.len, li, kind,
                    "kernel " + std::to_string(layer.kernel) + " exceeds the length " +
                        std::to_string(op.len));
            require(layer.activation != Activation::LeakyRelu ||
                        (layer.negative_slope >= 0.0f && std::isfinite(layer.negative_slope)),
                    li, kind, "negative_slope must be finite and >= 0");
            op.kernel = layer.kernel;
            op.stride = layer.stride;
            op.pass = layer.passthrough;
            op.len_out = (op.len - op.kernel) / op.stride + 1;
            require(std::int64_t{op.c_out} * op.len_out + op.pass <= kMaxRows, li, kind,
                    "output of " + std::to_string(std::int64_t{op.c_out} * op.len_out + op.pass) +
                        " rows exceeds the limit of " + std::to_string(kMaxRows));
            op.act = layer.activation;
            op.slope = static_cast<Scalar>(layer.negative_slope);
            op.out = op.c_out * op.len_out + op.pass;
            op.w = offset;
            op.b = offset + Eigen::Index(op.c_out) * op.c_in * op.kernel;
            offset = op.b + op.c_out;
          } else {
            op.kind = Kind::Activation;
            op.out = dim;
            if constexpr (std::is_same_v<T, Relu>) {
              op.act = Activation::Relu;
            } else if constexpr (std::is_same_v<T, LeakyRelu>) {
              require(layer.negative_slope >= 0.0f && std::isfinite(layer.negative_slope), li,
                      "LeakyRelu", "negative_slope must be finite and >= 0");
              op.act = Activation::LeakyRelu;
              op.slope = static_cast<Scalar>(layer.negative_slope);
            } else {
              op.act = Activation::Tanh;
            }
          }
        },
        layers_[li]);
    require(offset <= kMaxNetworkParameters, li, "network",
            std::to_string(offset) + " parameters so far exceed the limit of " +
                std::to_string(kMaxNetworkParameters));
    dim = op.out;
    ops_.push_back(op);
  }
  output_dim_ = dim;
  params_ = Vector::Zero(offset);
  grads_ = Vector::Zero(offset);
  prepare(ws_);
  first_param_op_ = ops_.size();
  for (std::size_t i = 0; i < ops_.size(); ++i) {
    if (ops_[i].kind != Kind::Activation) {
      first_param_op_ = i;
      break;
    }
  }
}

template <class Scalar>
void BasicMlp<Scalar>::initialize(core::Rng& rng) {
  for (const Op& op : ops_) {
    if (op.kind == Kind::Activation) continue;
    const int fan_in = op.kind == Kind::Linear ? op.in : op.c_in * op.kernel;
    const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
    const Eigen::Index end = op.kind == Kind::Linear ? op.b + op.out : op.b + op.c_out;
    for (Eigen::Index j = op.w; j < end; ++j)
      params_[j] = static_cast<Scalar>(rng.uniform(-bound, bound));
  }
}

template <class Scalar>
std::vector<typename BasicMlp<Scalar>::Tensor> BasicMlp<Scalar>::tensors() const {
  std::vector<Tensor> out;
  for (const Op& op : ops_) {
    const std::string prefix = std::to_string(op.layer_index);
    if (op.kind == Kind::Linear) {
      out.push_back({prefix + ".weight", op.w, {op.out, op.in}});
      out.push_back({prefix + ".bias", op.b, {op.out}});
    } else if (op.kind == Kind::Conv1d) {
      out.push_back({prefix + ".weight", op.w, {op.c_out, op.c_in, op.kernel}});
      out.push_back({prefix + ".bias", op.b, {op.c_out}});
    }
  }
  return out;
}

template <class Scalar>
void BasicMlp<Scalar>::prepare(Workspace& ws) const {
  if (ws.acts.size() == ops_.size() + 1) return;
  ws.acts.assign(ops_.size() + 1, Matrix());
  ws.deltas.assign(ops_.size() + 1, Matrix());
  ws.cols.assign(ops_.size(), Matrix());
}

template <class Scalar>
const typename BasicMlp<Scalar>::Matrix& BasicMlp<Scalar>::forward(
    const Eigen::Ref<const Matrix>& x, Workspace& ws) const {
  if (x.rows() != input_dim_ || x.cols() < 1)
    throw InputError("network forward: input must be " + std::to_string(input_dim_) +
                     " x batch (batch >= 1), got " + std::to_string(x.rows()) + " x " +
                     std::to_string(x.cols()));
  prepare(ws);
  ws.acts[0] = x;
  for (std::size_t i = 0; i < ops_.size(); ++i) forwardOp(i, ws);
  return ws.acts.back();
}

template <class Scalar>
void BasicMlp<Scalar>::forwardOp(std::size_t i, Workspace& ws) const {
  const Op& op = ops_[i];
  const Matrix& x = ws.acts[i];
  Matrix& y = ws.acts[i + 1];
  const int batch = static_cast<int>(x.cols());
  y.resize(op.out, batch);
  const Scalar* w = params_.data() + op.w;
  switch (op.kind) {
    case Kind::Linear: {
      y.colwise() = params_.segment(op.b, op.out);
      detail::gemm(true, false, op.out, batch, op.in, Scalar(1), w, op.in, x.data(), op.in,
                   Scalar(1), y.data(), op.out);
      break;
    }
    case Kind::Activation: {
      activate(op.act, op.slope, x.data(), 0, y.data(), 0, x.size(), 1);
      break;
    }
    case Kind::Conv1d: {
      // im2col: column (l + len_out * b) holds the c_in x kernel patch at position l of sample b.
      const int patch = op.c_in * op.kernel;
      const int positions = op.len_out * batch;
      Matrix& col = ws.cols[i];
      col.resize(patch, positions);
      for (int b = 0; b < batch; ++b) {
        for (int l = 0; l < op.len_out; ++l) {
          Scalar* dst = col.col(l + op.len_out * b).data();
          const Scalar* src = x.col(b).data() + l * op.stride;
          for (int c = 0; c < op.c_in; ++c)
            std::memcpy(dst + c * op.kernel, src + c * op.len, sizeof(Scalar) * op.kernel);
        }
      }
      ws.conv_scratch.resize(op.c_out, positions);
      ws.conv_scratch.colwise() = params_.segment(op.b, op.c_out);
      detail::gemm(true, false, op.c_out, positions, patch, Scalar(1), w, patch, col.data(), patch,
                   Scalar(1), ws.conv_scratch.data(), op.c_out);
      // Per sample, (c_out x len_out) -> channel-major rows c * len_out + l.
      const int features = op.c_out * op.len_out;
      for (int b = 0; b < batch; ++b)
        Eigen::Map<Matrix>(y.col(b).data(), op.len_out, op.c_out) =
            ws.conv_scratch.middleCols(op.len_out * b, op.len_out).transpose();
      activate(op.act, op.slope, y.data(), op.out, y.data(), op.out, features, batch);
      y.bottomRows(op.pass) = x.bottomRows(op.pass);
      break;
    }
  }
}

template <class Scalar>
void BasicMlp<Scalar>::backward(const Eigen::Ref<const Matrix>& dy, Workspace& ws,
                                Vector& grads) const {
  if (grads.size() != params_.size()) grads.resize(params_.size());
  runBackward(dy, ws, grads.data(), first_param_op_, false);
}

template <class Scalar>
const typename BasicMlp<Scalar>::Matrix& BasicMlp<Scalar>::inputGradient(
    const Eigen::Ref<const Matrix>& dy, Workspace& ws) const {
  runBackward(dy, ws, nullptr, 0, true);
  return ws.deltas[0];
}

template <class Scalar>
const typename BasicMlp<Scalar>::Matrix& BasicMlp<Scalar>::backwardWithInputGradient(
    const Eigen::Ref<const Matrix>& dy, Workspace& ws, Vector& grads) const {
  if (grads.size() != params_.size()) grads.resize(params_.size());
  runBackward(dy, ws, grads.data(), 0, true);
  return ws.deltas[0];
}

/// Backward from the output down to op `stop`: parameter gradients into `grads` unless it is
/// null, input gradients of every op above `stop` (and of `stop` itself if input_grad_at_stop).
template <class Scalar>
void BasicMlp<Scalar>::runBackward(const Eigen::Ref<const Matrix>& dy, Workspace& ws, Scalar* grads,
                                   std::size_t stop, bool input_grad_at_stop) const {
  const Matrix* y = ws.acts.empty() ? nullptr : &ws.acts.back();
  if (!y || y->size() == 0 || dy.rows() != y->rows() || dy.cols() != y->cols())
    throw InputError("network backward: gradient must be " + std::to_string(y ? y->rows() : 0) +
                     " x " + std::to_string(y ? y->cols() : 0) +
                     " (the last forward's output), got " + std::to_string(dy.rows()) + " x " +
                     std::to_string(dy.cols()));
  ws.deltas.back() = dy;
  for (std::size_t i = ops_.size(); i-- > stop;)
    backwardOp(i, ws, grads, i > stop || input_grad_at_stop);
}

template <class Scalar>
void BasicMlp<Scalar>::backwardOp(std::size_t i, Workspace& ws, Scalar* grads,
                                  bool input_grad) const {
  const Op& op = ops_[i];
  const Matrix& x = ws.acts[i];
  const Matrix& y = ws.acts[i + 1];
  Matrix& dy = ws.deltas[i + 1];  // consumed here: may be scaled in place
  Matrix& dx = ws.deltas[i];
  const int batch = static_cast<int>(x.cols());
  const Scalar* w = params_.data() + op.w;
  const bool param_grads = grads != nullptr;
  Scalar* dw = param_grads ? grads + op.w : nullptr;
  switch (op.kind) {
    case Kind::Linear: {
      if (param_grads) {
        detail::gemm(false, true, op.in, op.out, batch, Scalar(1), x.data(), op.in, dy.data(),
                     op.out, Scalar(0), dw, op.in);
        sumColumns(dy, Eigen::Map<Vector>(grads + op.b, op.out));
      }
      if (input_grad) {
        dx.resize(op.in, batch);
        detail::gemm(false, false, op.in, batch, op.out, Scalar(1), w, op.in, dy.data(), op.out,
                     Scalar(0), dx.data(), op.in);
      }
      break;
    }
    case Kind::Activation: {
      if (input_grad) {
        dx.resize(dy.rows(), dy.cols());
        activationGradient(op.act, op.slope, y.data(), 0, dy.data(), 0, dx.data(), 0, dy.size(), 1);
      }
      break;
    }
    case Kind::Conv1d: {
      const int patch = op.c_in * op.kernel;
      const int positions = op.len_out * batch;
      const int features = op.c_out * op.len_out;
      activationGradient(op.act, op.slope, y.data(), op.out, dy.data(), op.out, dy.data(), op.out,
                         features, batch);
      ws.conv_scratch.resize(op.c_out, positions);
      for (int b = 0; b < batch; ++b)
        ws.conv_scratch.middleCols(op.len_out * b, op.len_out) =
            Eigen::Map<const Matrix>(dy.col(b).data(), op.len_out, op.c_out).transpose();
      if (param_grads) {
        detail::gemm(false, true, patch, op.c_out, positions, Scalar(1), ws.cols[i].data(), patch,
                     ws.conv_scratch.data(), op.c_out, Scalar(0), dw, patch);
        sumColumns(ws.conv_scratch, Eigen::Map<Vector>(grads + op.b, op.c_out));
      }
      if (input_grad) {
        ws.dcol_scratch.resize(patch, positions);
        detail::gemm(false, false, patch, positions, op.c_out, Scalar(1), w, patch,
                     ws.conv_scratch.data(), op.c_out, Scalar(0), ws.dcol_scratch.data(), patch);
        dx.resize(op.in, batch);
        dx.topRows(op.c_in * op.len).setZero();
        for (int b = 0; b < batch; ++b) {
          for (int l = 0; l < op.len_out; ++l) {
            const Scalar* src = ws.dcol_scratch.col(l + op.len_out * b).data();
            Scalar* dst = dx.col(b).data() + l * op.stride;
            for (int c = 0; c < op.c_in; ++c)
              for (int k = 0; k < op.kernel; ++k) dst[c * op.len + k] += src[c * op.kernel + k];
          }
        }
        dx.bottomRows(op.pass) = dy.bottomRows(op.pass);
      }
      break;
    }
  }
}

template class BasicMlp<float>;
template class BasicMlp<double>;

}  // namespace hybridnav::nn
