#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/buffers/replay_buffer.hpp"

using namespace hybridnav::learning;
using hybridnav::core::Rng;

namespace {

/// Transition number i: obs (i, -i), action 0.01 i, reward i, next_obs (i + 1, -i - 1).
void addNumbered(ReplayBuffer& buffer, int i, bool terminated, bool truncated) {
  const float f = static_cast<float>(i);
  buffer.add(Eigen::Vector2f(f, -f), Eigen::VectorXf::Constant(1, 0.01f * f), f,
             Eigen::Vector2f(f + 1, -f - 1), terminated, truncated);
}

}  // namespace

TEST(ReplayBuffer, RingOverwritesTheOldestOnceFull) {
  ReplayBuffer buffer(2, 1, 3);
  for (int i = 0; i < 5; ++i) addNumbered(buffer, i, false, false);
  EXPECT_EQ(buffer.size(), 3);
  EXPECT_EQ(buffer.position(), 2);
  // Slots 0 and 1 were overwritten by transitions 3 and 4; slot 2 still holds 2.
  EXPECT_FLOAT_EQ(buffer.rewards()[0], 3.0f);
  EXPECT_FLOAT_EQ(buffer.rewards()[1], 4.0f);
  EXPECT_FLOAT_EQ(buffer.rewards()[2], 2.0f);
  EXPECT_FLOAT_EQ(buffer.observations()(1, 0), -3.0f);
  EXPECT_FLOAT_EQ(buffer.nextObservations()(0, 1), 5.0f);
}

TEST(ReplayBuffer, SamplesOnlyStoredTransitionsUniformly) {
  ReplayBuffer buffer(2, 1, 4);
  for (int i = 0; i < 6; ++i) addNumbered(buffer, i, false, false);  // holds 2, 3, 4, 5
  Rng rng(1);
  std::array<int, 6> counts{};
  Batch batch;
  constexpr int kDraws = 40000;
  for (int k = 0; k < kDraws / 400; ++k) {
    buffer.sample(400, rng, batch);
    for (int j = 0; j < batch.size(); ++j) ++counts.at(static_cast<std::size_t>(batch.reward[j]));
  }
  EXPECT_EQ(counts[0] + counts[1], 0);
  // Binomial(40000, 1/4): sd 87, so +-5 sd is 433.
  for (int i = 2; i < 6; ++i)
    EXPECT_NEAR(counts[static_cast<std::size_t>(i)], kDraws / 4, 433) << i;
}

TEST(ReplayBuffer, KeepsTerminatedAndTruncatedApartAndTransitionsWhole) {
  ReplayBuffer buffer(2, 1, 100);
  // i % 3 == 1: terminal state; i % 3 == 2: time limit; otherwise neither.
  for (int i = 0; i < 60; ++i) addNumbered(buffer, i, i % 3 == 1, i % 3 == 2);
  Rng rng(2);
  const Batch batch = buffer.sample(500, rng);
  for (int j = 0; j < batch.size(); ++j) {
    const int i = static_cast<int>(batch.reward[j]);
    EXPECT_EQ(batch.terminated[j], i % 3 == 1 ? 1.0f : 0.0f) << i;
    EXPECT_EQ(batch.truncated[j], i % 3 == 2 ? 1.0f : 0.0f) << i;
    EXPECT_EQ(batch.obs(1, j), -static_cast<float>(i));
    EXPECT_FLOAT_EQ(batch.action(0, j), 0.01f * static_cast<float>(i));
    EXPECT_EQ(batch.next_obs(0, j), static_cast<float>(i + 1));
  }
}

TEST(ReplayBuffer, SameSeedSameBatch) {
  ReplayBuffer buffer(2, 1, 50);
  for (int i = 0; i < 50; ++i) addNumbered(buffer, i, false, false);
  Rng a(9), b(9);
  EXPECT_EQ(buffer.sample(64, a).reward, buffer.sample(64, b).reward);
}

TEST(ReplayBuffer, RejectsBadSizes) {
  using hybridnav::core::InputError;
  EXPECT_THROW(ReplayBuffer(2, 1, 0), InputError);
  ReplayBuffer buffer(2, 1, 5);
  Rng rng(0);
  EXPECT_THROW(buffer.sample(4, rng), InputError);  // empty
  EXPECT_THROW(buffer.add(Eigen::Vector3f::Zero(), Eigen::VectorXf::Zero(1), 0.0f,
                          Eigen::Vector2f::Zero(), false, false),
               InputError);
}

TEST(ReplayBuffer, RestoreReproducesContentsAndSampling) {
  ReplayBuffer a(2, 1, 8);
  for (int i = 0; i < 11; ++i) addNumbered(a, i, i % 4 == 0, i % 5 == 0);
  ReplayBuffer b(2, 1, 8);
  b.restore(a.observations(), a.actions(), a.rewards(), a.nextObservations(), a.terminatedFlags(),
            a.truncatedFlags(), a.size(), a.position());
  Rng ra(3), rb(3);
  const Batch x = a.sample(50, ra), y = b.sample(50, rb);
  EXPECT_EQ(x.obs, y.obs);
  EXPECT_EQ(x.terminated, y.terminated);
  EXPECT_EQ(x.truncated, y.truncated);
  addNumbered(a, 11, false, false);
  addNumbered(b, 11, false, false);
  EXPECT_EQ(a.rewards(), b.rewards());
  EXPECT_THROW(b.restore(a.observations(), a.actions(), a.rewards(), a.nextObservations(),
                         a.terminatedFlags(), a.truncatedFlags(), 5, 2),
               hybridnav::core::InputError);  // not full, so position must equal size
}
