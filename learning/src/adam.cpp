// Adam as torch.optim.Adam's single-tensor path, and Polyak averaging.
#include "hybridnav/learning/adam.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hybridnav/world/error.hpp"

namespace hybridnav::learning {

using world::InputError;

void AdamConfig::validate() const {
  if (!(lr >= 0.0) || !std::isfinite(lr))
    throw InputError("adam.lr must be finite and >= 0, got " + std::to_string(lr));
  if (!(beta1 >= 0.0 && beta1 < 1.0))
    throw InputError("adam.beta1 must be in [0, 1), got " + std::to_string(beta1));
  if (!(beta2 >= 0.0 && beta2 < 1.0))
    throw InputError("adam.beta2 must be in [0, 1), got " + std::to_string(beta2));
  if (!(eps > 0.0) || !std::isfinite(eps))
    throw InputError("adam.eps must be finite and > 0, got " + std::to_string(eps));
}

Adam::Adam(Eigen::Index num_params, const AdamConfig& config)
    : config_(config),
      m_(Eigen::VectorXf::Zero(num_params)),
      v_(Eigen::VectorXf::Zero(num_params)) {
  config_.validate();
}

void Adam::step(Eigen::Ref<Eigen::VectorXf> params,
                const Eigen::Ref<const Eigen::VectorXf>& grads) {
  if (params.size() != m_.size() || grads.size() != m_.size())
    throw InputError("adam: state has " + std::to_string(m_.size()) + " parameters, got " +
                     std::to_string(params.size()) + " parameters and " +
                     std::to_string(grads.size()) + " gradients");
  ++steps_;
  // Scalars in double as PyTorch forms them in Python, rounded to float for the elementwise math.
  const double t = static_cast<double>(steps_);
  const double bias_correction1 = 1.0 - std::pow(config_.beta1, t);
  const double bias_correction2 = 1.0 - std::pow(config_.beta2, t);
  const float step_size = static_cast<float>(config_.lr / bias_correction1);
  const float bc2_sqrt = static_cast<float>(std::sqrt(bias_correction2));
  const float w1 = static_cast<float>(1.0 - config_.beta1);
  const float b2 = static_cast<float>(config_.beta2);
  const float w2 = static_cast<float>(1.0 - config_.beta2);
  const float eps = static_cast<float>(config_.eps);
  // Blocks that stay in L1 so the four vectors are streamed from memory once.
  constexpr Eigen::Index kBlock = 2048;
  for (Eigen::Index start = 0; start < m_.size(); start += kBlock) {
    const Eigen::Index n = std::min(kBlock, m_.size() - start);
    auto g = grads.segment(start, n).array();
    auto m = m_.segment(start, n).array();
    auto v = v_.segment(start, n).array();
    m += w1 * (g - m);
    v = b2 * v + w2 * g * g;
    params.segment(start, n).array() -= step_size * m / (v.sqrt() / bc2_sqrt + eps);
  }
}

void Adam::setState(Eigen::VectorXf first_moment, Eigen::VectorXf second_moment,
                    std::int64_t steps) {
  if (first_moment.size() != m_.size() || second_moment.size() != m_.size() || steps < 0)
    throw InputError("adam state: expected " + std::to_string(m_.size()) +
                     " moments and steps >= 0, got " + std::to_string(first_moment.size()) + ", " +
                     std::to_string(second_moment.size()) + " and " + std::to_string(steps));
  m_ = std::move(first_moment);
  v_ = std::move(second_moment);
  steps_ = steps;
}

void polyak(Eigen::Ref<Eigen::VectorXf> target, const Eigen::Ref<const Eigen::VectorXf>& source,
            float tau) {
  if (target.size() != source.size())
    throw InputError("polyak: target has " + std::to_string(target.size()) +
                     " parameters, source " + std::to_string(source.size()));
  target = tau * source + (1.0f - tau) * target;
}

void polyak(Mlp& target, const Mlp& source, float tau) {
  polyak(target.params(), source.params(), tau);
}

}  // namespace hybridnav::learning
