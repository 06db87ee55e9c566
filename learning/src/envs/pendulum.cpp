// Pendulum-v1 dynamics and its TD3 reference configuration.
#include "hybridnav/learning/envs/pendulum.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hybridnav/core/random.hpp"

namespace hybridnav::learning {

double PendulumEnv::angleNormalize(double x) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double shifted = x + std::numbers::pi;
  return shifted - kTwoPi * std::floor(shifted / kTwoPi) - std::numbers::pi;
}

Eigen::VectorXf PendulumEnv::reset(std::uint64_t seed) {
  core::Rng rng(seed);
  theta_ = rng.uniform(-std::numbers::pi, std::numbers::pi);
  theta_dot_ = rng.uniform(-1.0, 1.0);
  steps_ = 0;
  return observation();
}

void PendulumEnv::setState(double theta, double theta_dot) {
  theta_ = theta;
  theta_dot_ = theta_dot;
  steps_ = 0;
}

Eigen::VectorXf PendulumEnv::observation() const {
  return Eigen::Vector3f(static_cast<float>(std::cos(theta_)), static_cast<float>(std::sin(theta_)),
                         static_cast<float>(theta_dot_));
}

StepResult PendulumEnv::step(const Eigen::Ref<const Eigen::VectorXf>& action) {
  const double u = std::clamp(kMaxTorque * static_cast<double>(action[0]), -kMaxTorque, kMaxTorque);
  const double th = angleNormalize(theta_);
  const double cost = th * th + 0.1 * theta_dot_ * theta_dot_ + 0.001 * u * u;
  const double new_theta_dot =
      std::clamp(theta_dot_ + (3.0 * kGravity / (2.0 * kLength) * std::sin(theta_) +
                               3.0 / (kMass * kLength * kLength) * u) *
                                  kDt,
                 -kMaxSpeed, kMaxSpeed);
  theta_ += new_theta_dot * kDt;
  theta_dot_ = new_theta_dot;
  ++steps_;
  return {observation(), -cost, false, steps_ >= kMaxSteps};
}

}  // namespace hybridnav::learning
