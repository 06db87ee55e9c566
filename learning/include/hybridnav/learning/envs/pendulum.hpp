#pragma once

#include <cstdint>

#include "hybridnav/learning/envs/environment.hpp"

namespace hybridnav::learning {

/// \brief The classic pendulum swing-up, Gymnasium's Pendulum-v1 (classic_control/pendulum.py)
/// with its 200-step TimeLimit: the reference task for checking TD3 against published results.
///
/// State (theta, thetadot), theta = 0 upright. Action a in [-1, 1] is the torque
/// u = clip(2 a, -2, 2) N m. Per step of dt = 0.05 s: reward -(normalize(theta)^2 +
/// 0.1 thetadot^2 + 0.001 u^2) from the state before the step, then
/// thetadot += (3 g / (2 l) sin(theta) + 3 / (m l^2) u) dt clipped to +-8 rad/s and
/// theta += thetadot dt. Observation (cos theta, sin theta, thetadot). Episodes never
/// terminate; they are truncated after 200 steps. reset draws theta in [-pi, pi) and thetadot
/// in [-1, 1) rad/s uniformly.
class PendulumEnv : public Environment {
 public:
  static constexpr double kGravity = 10.0;   ///< m/s^2
  static constexpr double kMass = 1.0;       ///< kg
  static constexpr double kLength = 1.0;     ///< m
  static constexpr double kDt = 0.05;        ///< s
  static constexpr double kMaxTorque = 2.0;  ///< N m
  static constexpr double kMaxSpeed = 8.0;   ///< rad/s
  static constexpr int kMaxSteps = 200;      ///< steps per episode (TimeLimit)

  int observationDim() const override { return 3; }
  int actionDim() const override { return 1; }
  Eigen::VectorXf reset(std::uint64_t seed) override;
  /// \brief One step; after kMaxSteps steps `truncated` is set (call reset() to go on).
  StepResult step(const Eigen::Ref<const Eigen::VectorXf>& action) override;

  /// \brief Sets the state directly (theta in rad, thetadot in rad/s) and the step count to 0.
  void setState(double theta, double theta_dot);
  double theta() const { return theta_; }
  double thetaDot() const { return theta_dot_; }
  int elapsedSteps() const { return steps_; }
  Eigen::VectorXf observation() const;

  /// \brief Gym's angle_normalize: x wrapped to [-pi, pi).
  static double angleNormalize(double x);

 private:
  double theta_ = 0.0;
  double theta_dot_ = 0.0;
  int steps_ = 0;
};

}  // namespace hybridnav::learning
