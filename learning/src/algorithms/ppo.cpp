// PpoAgent: Gaussian policy, the clipped-surrogate loss with its gradient, GAE, the update.
#include "hybridnav/learning/algorithms/ppo.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <string>

#include "hybridnav/core/error.hpp"

namespace hybridnav::learning {

using core::InputError;

namespace {

constexpr double kHalfLog2Pi = 0.91893853320467274178;  // 0.5 log(2 pi)

void requireRange(double value, double lo, double hi, const char* field) {
  if (!(value >= lo && value <= hi))
    throw InputError(std::string("ppo.") + field + " must be in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got " + std::to_string(value));
}

nn::Layer hiddenLayer(nn::Activation a) {
  if (a == nn::Activation::Relu) return nn::Relu{};
  return nn::Tanh{};
}

}  // namespace

void PpoConfig::validate() const {
  for (int w : actor_hidden) requireRange(w, 1, 1 << 16, "actor_hidden");
  for (int w : critic_hidden) requireRange(w, 1, 1 << 16, "critic_hidden");
  if (activation != nn::Activation::Tanh && activation != nn::Activation::Relu)
    throw InputError("ppo.activation must be tanh or relu");
  requireRange(log_std_init, -20.0, 2.0, "log_std_init");
  if (encoder) encoder->validate();
  requireRange(steps_per_env, 1, 1 << 24, "steps_per_env");
  requireRange(gamma, 0.0, 1.0, "gamma");
  requireRange(gae_lambda, 0.0, 1.0, "gae_lambda");
  requireRange(epochs, 1, 1000, "epochs");
  requireRange(minibatch_size, 1, 1 << 24, "minibatch_size");
  requireRange(clip_range, 1e-6, 10.0, "clip_range");
  requireRange(clip_range_vf, 0.0, 1e6, "clip_range_vf");
  requireRange(ent_coef, -1e3, 1e3, "ent_coef");
  requireRange(vf_coef, 0.0, 1e3, "vf_coef");
  requireRange(max_grad_norm, 0.0, 1e6, "max_grad_norm");
  requireRange(target_kl, 0.0, 1e3, "target_kl");
  requireRange(learning_rate, 0.0, 1e3, "learning_rate");
  if (!(adam_eps > 0.0 && std::isfinite(adam_eps)))
    throw InputError("ppo.adam_eps must be finite and > 0, got " + std::to_string(adam_eps));
}

Eigen::RowVectorXf gaeAdvantages(const Eigen::RowVectorXf& rewards,
                                 const Eigen::RowVectorXf& values,
                                 const Eigen::RowVectorXf& next_values,
                                 const std::vector<std::uint8_t>& ended, int envs, float gamma,
                                 float lambda) {
  const Eigen::Index n = rewards.size();
  if (envs < 1 || n % envs != 0 || values.size() != n || next_values.size() != n ||
      static_cast<Eigen::Index>(ended.size()) != n)
    throw InputError("gae: " + std::to_string(n) + " rewards, " + std::to_string(values.size()) +
                     " values, " + std::to_string(next_values.size()) + " next values and " +
                     std::to_string(ended.size()) + " episode flags for " + std::to_string(envs) +
                     " environment copies");
  Eigen::RowVectorXf adv(n);
  for (int e = 0; e < envs; ++e) {
    float carry = 0.0f;
    for (Eigen::Index i = n - envs + e; i >= 0; i -= envs) {
      const float delta = rewards[i] + gamma * next_values[i] - values[i];
      carry = delta + gamma * lambda * (ended[static_cast<std::size_t>(i)] ? 0.0f : carry);
      adv[i] = carry;
    }
  }
  return adv;
}

Eigen::RowVectorXf gaussianLogProb(const Eigen::MatrixXf& actions, const Eigen::MatrixXf& mean,
                                   const Eigen::VectorXf& log_std) {
  const Eigen::ArrayXf inv_std = (-log_std.array()).exp();
  const float norm = static_cast<float>(log_std.sum() + kHalfLog2Pi * log_std.size());
  Eigen::RowVectorXf out(actions.cols());
  for (Eigen::Index j = 0; j < actions.cols(); ++j) {
    const Eigen::ArrayXf z = (actions.col(j) - mean.col(j)).array() * inv_std;
    out[j] = -0.5f * z.square().sum() - norm;
  }
  return out;
}

template <class Scalar>
PpoLossInfo ppoLoss(nn::BasicMlp<Scalar>& actor,
                    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& log_std,
                    nn::BasicMlp<Scalar>& critic, const PpoBatch& batch, const PpoConfig& config,
                    Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& actor_grads,
                    Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& log_std_grads,
                    Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& critic_grads) {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const int n = batch.size(), act = static_cast<int>(log_std.size());
  const Scalar inv_n = Scalar(1) / Scalar(n), eps = Scalar(config.clip_range);
  PpoLossInfo info;

  // Advantages, normalised over the batch (torch.std: n - 1 in the denominator).
  Eigen::Array<Scalar, 1, Eigen::Dynamic> adv = batch.advantages.cast<Scalar>().array();
  if (config.normalize_advantage && n > 1) {
    const Scalar mean = adv.mean();
    const Scalar sd = std::sqrt((adv - mean).square().sum() / Scalar(n - 1));
    adv = (adv - mean) / (sd + Scalar(1e-8));
  }

  // Clipped surrogate through the log-probability of the taken actions.
  const Matrix obs = batch.obs.cast<Scalar>();
  const Matrix mu = actor.forward(obs);
  const Vector inv_var = (Scalar(-2) * log_std.array()).exp().matrix();
  Matrix dmu(act, n);
  log_std_grads = Vector::Zero(act);
  for (int j = 0; j < n; ++j) {
    const Vector diff = batch.actions.col(j).template cast<Scalar>() - mu.col(j);
    Scalar logp = 0;
    for (int i = 0; i < act; ++i)
      logp += Scalar(-0.5) * diff[i] * diff[i] * inv_var[i] - log_std[i] - Scalar(kHalfLog2Pi);
    const Scalar log_ratio = logp - Scalar(batch.log_prob[j]);
    const Scalar ratio = std::exp(log_ratio);
    const Scalar clipped = std::clamp(ratio, Scalar(1) - eps, Scalar(1) + eps);
    const Scalar surrogate = std::min(adv[j] * ratio, adv[j] * clipped);
    info.policy_loss -= static_cast<double>(surrogate * inv_n);
    info.approx_kl += static_cast<double>(((ratio - Scalar(1)) - log_ratio) * inv_n);
    info.clip_fraction += std::abs(ratio - Scalar(1)) > eps ? 1.0 / n : 0.0;
    // d loss / d log p: the unclipped term carries the gradient unless the clip binds.
    const Scalar dlogp = adv[j] * ratio <= adv[j] * clipped ? -adv[j] * ratio * inv_n : Scalar(0);
    for (int i = 0; i < act; ++i) {
      dmu(i, j) = dlogp * diff[i] * inv_var[i];
      log_std_grads[i] += dlogp * (diff[i] * diff[i] * inv_var[i] - Scalar(1));
    }
  }
  actor.backward(dmu);
  actor_grads = actor.grads();

  // Entropy of the diagonal Gaussian, the same for every sample: sum 0.5 + 0.5 log 2 pi + log s.
  info.entropy = static_cast<double>(log_std.sum()) + (0.5 + kHalfLog2Pi) * act;
  log_std_grads.array() -= Scalar(config.ent_coef);

  // Value loss, optionally clipped around the old values (the worse of the two counts).
  const Matrix v = critic.forward(obs);
  Matrix dv(1, n);
  const Scalar vf = Scalar(config.vf_coef), clip_v = Scalar(config.clip_range_vf);
  for (int j = 0; j < n; ++j) {
    const Scalar target = Scalar(batch.returns[j]);
    const Scalar err = v(0, j) - target;
    Scalar loss = err * err, grad = Scalar(2) * err;
    if (clip_v > 0) {
      const Scalar old = Scalar(batch.values[j]);
      const Scalar vc = old + std::clamp(v(0, j) - old, -clip_v, clip_v);
      const Scalar err_c = vc - target;
      if (err_c * err_c > loss) {
        loss = err_c * err_c;
        grad = std::abs(v(0, j) - old) < clip_v ? Scalar(2) * err_c : Scalar(0);
      }
    }
    info.value_loss += static_cast<double>(loss * inv_n);
    dv(0, j) = vf * grad * inv_n;
  }
  critic.backward(dv);
  critic_grads = critic.grads();
  info.loss = info.policy_loss + config.vf_coef * info.value_loss - config.ent_coef * info.entropy;
  return info;
}

template PpoLossInfo ppoLoss<float>(nn::Mlp&, const Eigen::VectorXf&, nn::Mlp&, const PpoBatch&,
                                    const PpoConfig&, Eigen::VectorXf&, Eigen::VectorXf&,
                                    Eigen::VectorXf&);
template PpoLossInfo ppoLoss<double>(nn::BasicMlp<double>&, const Eigen::VectorXd&,
                                     nn::BasicMlp<double>&, const PpoBatch&, const PpoConfig&,
                                     Eigen::VectorXd&, Eigen::VectorXd&, Eigen::VectorXd&);

void initializeOrthogonal(nn::Mlp& net, const std::vector<double>& gains, core::Rng& rng) {
  std::size_t layer = 0;
  const auto tensors = net.tensors();
  for (std::size_t n = 0; n < tensors.size(); ++n) {
    const auto& t = tensors[n];
    if (t.shape.size() != 2) continue;  // Conv1d weights keep their initialisation
    if (n + 1 < tensors.size() && tensors[n + 1].shape.size() == 1)
      net.params().segment(tensors[n + 1].offset, tensors[n + 1].size()).setZero();
    if (layer >= gains.size())
      throw InputError("orthogonal init: " + std::to_string(gains.size()) +
                       " gains for a network with more Linear layers");
    const int rows = t.shape[0], cols = t.shape[1];
    const bool wide = rows < cols;  // QR of the tall orientation, as torch does
    Eigen::MatrixXd g(wide ? cols : rows, wide ? rows : cols);
    for (Eigen::Index i = 0; i < g.size(); ++i) g.data()[i] = rng.normal();
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(g);
    Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(g.rows(), g.cols());
    const Eigen::MatrixXd r =
        qr.matrixQR().topRows(g.cols()).template triangularView<Eigen::Upper>();
    for (Eigen::Index k = 0; k < q.cols(); ++k)
      if (r(k, k) < 0) q.col(k) = -q.col(k);
    const Eigen::MatrixXd w = (wide ? Eigen::MatrixXd(q.transpose()) : q) * gains[layer];
    // Weights are stored (out, in) row-major: element (o, i) at offset + o * in + i.
    for (int o = 0; o < rows; ++o)
      for (int i = 0; i < cols; ++i)
        net.params()[t.offset + Eigen::Index(o) * cols + i] = static_cast<float>(w(o, i));
    ++layer;
  }
}

PpoAgent::PpoAgent(int observation_dim, int action_dim, const PpoConfig& config, std::uint64_t seed)
    : config_(config), observation_dim_(observation_dim), action_dim_(action_dim), rng_(seed) {
  config_.validate();
  if (observation_dim < 1 || action_dim < 1)
    throw InputError("ppo: observation and action dimensions must be >= 1, got " +
                     std::to_string(observation_dim) + " and " + std::to_string(action_dim));
  const nn::Layer hidden = hiddenLayer(config_.activation);
  std::vector<nn::Layer> actor_layers, critic_layers;
  if (config_.encoder) {
    const int scan_rows = config_.encoder->inputRows();
    if (scan_rows > observation_dim)
      throw InputError("ppo.encoder reads " + std::to_string(scan_rows) +
                       " rows but the observation has " + std::to_string(observation_dim));
    actor_layers = nn::convEncoderLayers(*config_.encoder, observation_dim - scan_rows);
    critic_layers = actor_layers;
  }
  for (const nn::Layer& l : nn::mlpLayers(config_.actor_hidden, action_dim, hidden))
    actor_layers.push_back(l);
  for (const nn::Layer& l : nn::mlpLayers(config_.critic_hidden, 1, hidden))
    critic_layers.push_back(l);
  actor_ = nn::Mlp(observation_dim, actor_layers, rng_);
  critic_ = nn::Mlp(observation_dim, critic_layers, rng_);
  if (config_.ortho_init) {
    std::vector<double> actor_gains(config_.actor_hidden.size(), std::sqrt(2.0));
    actor_gains.push_back(0.01);
    std::vector<double> critic_gains(config_.critic_hidden.size(), std::sqrt(2.0));
    critic_gains.push_back(1.0);
    initializeOrthogonal(actor_, actor_gains, rng_);
    initializeOrthogonal(critic_, critic_gains, rng_);
  }
  log_std_ = Eigen::VectorXf::Constant(action_dim, static_cast<float>(config_.log_std_init));
  const nn::AdamConfig adam{config_.learning_rate, 0.9, 0.999, config_.adam_eps};
  actor_adam_ = nn::Adam(actor_.numParams(), adam);
  log_std_adam_ = nn::Adam(action_dim, adam);
  critic_adam_ = nn::Adam(critic_.numParams(), adam);
}

void PpoAgent::sample(const Eigen::MatrixXf& obs, Eigen::MatrixXf& actions,
                      Eigen::RowVectorXf& log_prob, Eigen::RowVectorXf& values) {
  const Eigen::MatrixXf& mean = actor_.forward(obs);
  const Eigen::ArrayXf sd = log_std_.array().exp();
  actions.resize(action_dim_, obs.cols());
  for (Eigen::Index j = 0; j < obs.cols(); ++j)
    for (Eigen::Index i = 0; i < action_dim_; ++i)
      actions(i, j) = mean(i, j) + sd[i] * static_cast<float>(rng_.normal());
  log_prob = gaussianLogProb(actions, mean, log_std_);
  values = critic_.forward(obs);
}

Eigen::RowVectorXf PpoAgent::value(const Eigen::MatrixXf& obs) {
  return critic_.forward(obs);
}

Eigen::VectorXf PpoAgent::act(const Eigen::Ref<const Eigen::VectorXf>& obs) {
  return actor_.forward(obs).col(0).cwiseMax(-1.0f).cwiseMin(1.0f);
}

void PpoAgent::setLearningRate(double lr) {
  actor_adam_.setLearningRate(lr);
  log_std_adam_.setLearningRate(lr);
  critic_adam_.setLearningRate(lr);
}

PpoLossInfo PpoAgent::update(const PpoBatch& batch) {
  if (batch.obs.rows() != observation_dim_ || batch.actions.rows() != action_dim_ ||
      batch.size() < 1)
    throw InputError("ppo update: a batch of " + std::to_string(batch.obs.rows()) + " x " +
                     std::to_string(batch.size()) + " observations does not fit the agent");
  PpoLossInfo info = ppoLoss(actor_, log_std_, critic_, batch, config_, actor_grads_,
                             log_std_grads_, critic_grads_);
  if (config_.target_kl > 0.0f && info.approx_kl > 1.5 * config_.target_kl) {
    info.applied = false;  // SB3: the epochs of this update stop before the step
    return info;
  }
  if (config_.max_grad_norm > 0.0f) {
    // torch.nn.utils.clip_grad_norm_ over every parameter of the policy.
    const double norm =
        std::sqrt(actor_grads_.squaredNorm() + static_cast<double>(log_std_grads_.squaredNorm()) +
                  critic_grads_.squaredNorm());
    const double coef = config_.max_grad_norm / (norm + 1e-6);
    if (coef < 1.0) {
      const auto c = static_cast<float>(coef);
      actor_grads_ *= c;
      log_std_grads_ *= c;
      critic_grads_ *= c;
    }
  }
  actor_adam_.step(actor_.params(), actor_grads_);
  log_std_adam_.step(log_std_, log_std_grads_);
  critic_adam_.step(critic_.params(), critic_grads_);
  ++updates_;
  return info;
}

void PpoLossSums::add(const PpoLossInfo& info) {
  policy_loss += info.policy_loss;
  value_loss += info.value_loss;
  entropy += info.entropy;
  approx_kl += info.approx_kl;
  clip_fraction += info.clip_fraction;
  ++updates;
}

void ppoEpochs(PpoAgent& agent, const PpoBatch& batch, const PpoConfig& config, PpoLossSums& sums) {
  const Eigen::Index n = batch.obs.cols();
  PpoBatch mb;
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  for (int epoch = 0; epoch < config.epochs; ++epoch) {
    std::iota(order.begin(), order.end(), Eigen::Index(0));
    for (Eigen::Index i = n - 1; i > 0; --i)
      std::swap(order[static_cast<std::size_t>(i)],
                order[agent.rng().uniformIndex(static_cast<std::uint64_t>(i + 1))]);
    for (Eigen::Index start = 0; start < n; start += config.minibatch_size) {
      const Eigen::Index m = std::min<Eigen::Index>(config.minibatch_size, n - start);
      mb.obs.resize(batch.obs.rows(), m);
      mb.actions.resize(batch.actions.rows(), m);
      for (auto* v : {&mb.log_prob, &mb.values, &mb.advantages, &mb.returns}) v->resize(m);
      for (Eigen::Index j = 0; j < m; ++j) {
        const Eigen::Index i = order[static_cast<std::size_t>(start + j)];
        mb.obs.col(j) = batch.obs.col(i);
        mb.actions.col(j) = batch.actions.col(i);
        mb.log_prob[j] = batch.log_prob[i];
        mb.values[j] = batch.values[i];
        mb.advantages[j] = batch.advantages[i];
        mb.returns[j] = batch.returns[i];
      }
      const PpoLossInfo info = agent.update(mb);
      if (!info.applied) return;  // target_kl reached: this learn step ends
      sums.add(info);
    }
  }
}

}  // namespace hybridnav::learning
