#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hybridnav/learning/envs/pendulum.hpp"

using namespace hybridnav::learning;
using std::numbers::pi;

namespace {
Eigen::VectorXf torque(float a) {
  return Eigen::VectorXf::Constant(1, a);
}
}  // namespace

TEST(Pendulum, UprightAtRestStaysWithZeroReward) {
  PendulumEnv env;
  env.setState(0.0, 0.0);
  const StepResult s = env.step(torque(0.0f));
  EXPECT_DOUBLE_EQ(env.theta(), 0.0);
  EXPECT_DOUBLE_EQ(env.thetaDot(), 0.0);
  EXPECT_DOUBLE_EQ(s.reward, 0.0);
  EXPECT_FLOAT_EQ(s.obs[0], 1.0f);
  EXPECT_FLOAT_EQ(s.obs[1], 0.0f);
}

TEST(Pendulum, HorizontalFallsUnderGravity) {
  // thetadot' = 3 g / (2 l) sin(pi / 2) dt = 15 * 0.05 = 0.75; theta' = pi/2 + 0.75 * 0.05.
  PendulumEnv env;
  env.setState(pi / 2, 0.0);
  const StepResult s = env.step(torque(0.0f));
  EXPECT_NEAR(env.thetaDot(), 0.75, 1e-12);
  EXPECT_NEAR(env.theta(), pi / 2 + 0.0375, 1e-12);
  EXPECT_NEAR(s.reward, -(pi / 2) * (pi / 2), 1e-12);  // cost of the state before the step
  EXPECT_NEAR(s.obs[0], std::cos(pi / 2 + 0.0375), 1e-6);
  EXPECT_NEAR(s.obs[1], std::sin(pi / 2 + 0.0375), 1e-6);
  EXPECT_NEAR(s.obs[2], 0.75, 1e-6);
}

TEST(Pendulum, ActionOneIsMaxTorqueAndLargerActionsAreClipped) {
  // u = 2 N m: thetadot' = 3 / (m l^2) * 2 * 0.05 = 0.3, cost 0.001 * 4.
  for (float a : {1.0f, 1.7f}) {
    PendulumEnv env;
    env.setState(0.0, 0.0);
    const StepResult s = env.step(torque(a));
    EXPECT_NEAR(env.thetaDot(), 0.3, 1e-12);
    EXPECT_NEAR(env.theta(), 0.015, 1e-12);
    EXPECT_NEAR(s.reward, -0.004, 1e-12);
  }
}

TEST(Pendulum, SpeedIsClippedBeforeTheAngleUpdate) {
  PendulumEnv env;
  env.setState(0.0, 7.9);
  const StepResult s = env.step(torque(1.0f));
  EXPECT_DOUBLE_EQ(env.thetaDot(), 8.0);
  EXPECT_NEAR(env.theta(), 8.0 * 0.05, 1e-12);
  EXPECT_NEAR(s.reward, -(0.1 * 7.9 * 7.9 + 0.004), 1e-12);
}

TEST(Pendulum, RewardUsesTheNormalisedAngle) {
  EXPECT_NEAR(PendulumEnv::angleNormalize(2 * pi + 0.5), 0.5, 1e-12);
  EXPECT_NEAR(PendulumEnv::angleNormalize(1.5 * pi), -0.5 * pi, 1e-12);
  EXPECT_NEAR(PendulumEnv::angleNormalize(pi), -pi, 1e-12);  // Python's % maps pi to -pi
  EXPECT_NEAR(PendulumEnv::angleNormalize(-pi), -pi, 1e-12);
  PendulumEnv env;
  env.setState(4 * pi + 0.5, 0.0);
  EXPECT_NEAR(env.step(torque(0.0f)).reward, -0.25, 1e-12);
}

TEST(Pendulum, EpisodesAreTruncatedAfter200StepsAndNeverTerminate) {
  PendulumEnv env;
  env.reset(3);
  for (int t = 1; t <= 200; ++t) {
    const StepResult s = env.step(torque(0.3f));
    EXPECT_FALSE(s.terminated);
    EXPECT_EQ(s.truncated, t == 200) << t;
  }
  env.reset(4);
  EXPECT_EQ(env.elapsedSteps(), 0);
}

TEST(Pendulum, ResetDrawsUniformStatesAndRepeatsPerSeed) {
  PendulumEnv a, b;
  EXPECT_EQ(a.reset(17), b.reset(17));
  const int n = 4000;
  double sum_th = 0, sq_th = 0, sum_w = 0;
  for (int seed = 0; seed < n; ++seed) {
    a.reset(static_cast<std::uint64_t>(seed));
    ASSERT_GE(a.theta(), -pi);
    ASSERT_LT(a.theta(), pi);
    ASSERT_GE(a.thetaDot(), -1.0);
    ASSERT_LT(a.thetaDot(), 1.0);
    sum_th += a.theta();
    sq_th += a.theta() * a.theta();
    sum_w += a.thetaDot();
  }
  // U(-pi, pi): mean 0, variance pi^2 / 3 (sd of the mean 0.029, of the variance ~0.07).
  EXPECT_NEAR(sum_th / n, 0.0, 0.12);
  EXPECT_NEAR(sq_th / n, pi * pi / 3, 0.3);
  EXPECT_NEAR(sum_w / n, 0.0, 0.04);
}
