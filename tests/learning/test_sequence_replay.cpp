#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/buffers/sequence_replay.hpp"

using namespace hybridnav::learning;
using hybridnav::core::InputError;
using hybridnav::core::Rng;

namespace {

/// A stream of numbered transitions: observation (episode, step in episode, global index g),
/// next observation (episode, step + 1, -g), action and reward g. Episodes of the given lengths
/// end alternately terminated and truncated; the last one is still running.
struct Stream {
  std::vector<int> episode, step;
  std::vector<bool> terminated, truncated;
};

Stream fill(SequenceReplay& replay, const std::vector<int>& lengths) {
  Stream s;
  int g = 0;
  for (std::size_t e = 0; e < lengths.size(); ++e)
    for (int k = 0; k < lengths[e]; ++k, ++g) {
      const bool last = k + 1 == lengths[e] && e + 1 < lengths.size();
      const bool term = last && e % 2 == 0, trunc = last && e % 2 == 1;
      const auto fe = static_cast<float>(e), fk = static_cast<float>(k), fg = static_cast<float>(g);
      replay.add(Eigen::Vector3f(fe, fk, fg), Eigen::VectorXf::Constant(1, fg), fg,
                 Eigen::Vector3f(fe, fk + 1, -fg), term, trunc);
      s.episode.push_back(static_cast<int>(e));
      s.step.push_back(k);
      s.terminated.push_back(term);
      s.truncated.push_back(trunc);
    }
  return s;
}

/// Checks sequence b of `batch` against the stream, whose stored transitions are [lo, hi).
/// Returns the global indices of its trained transitions.
std::vector<int> checkSequence(const SequenceBatch& batch, int b, const Stream& s, int lo, int hi) {
  const int n = batch.batch(), steps = batch.steps(), k = batch.burn_in;
  const auto at = [&](int p) { return p * n + b; };
  std::vector<int> real;
  for (int p = 0; p < steps; ++p)
    if (batch.mask[at(p)] == 1.0f) real.push_back(p);
  EXPECT_FALSE(real.empty());
  if (real.empty()) return {};
  const int p0 = real.front(), p1 = real.back();
  EXPECT_EQ(p1 - p0 + 1, static_cast<int>(real.size())) << "real steps are contiguous";
  EXPECT_LE(p0, k);
  EXPECT_GE(p1, k) << "the sampled transition sits at position burn_in";
  const int g0 = static_cast<int>(batch.obs(2, at(p0)));
  std::vector<int> trained;
  for (int p = p0; p <= p1; ++p) {
    const int g = g0 + (p - p0);
    EXPECT_GE(g, lo);
    EXPECT_LT(g, hi);
    EXPECT_EQ(batch.obs(2, at(p)), static_cast<float>(g));
    EXPECT_EQ(batch.obs(0, at(p)), batch.obs(0, at(p0))) << "one episode";
    EXPECT_EQ(batch.obs(1, at(p)), batch.obs(1, at(p0)) + static_cast<float>(p - p0));
    EXPECT_EQ(batch.obs(1, at(p)), static_cast<float>(s.step[g]));
    EXPECT_EQ(batch.action(0, at(p)), static_cast<float>(g));
    EXPECT_EQ(batch.reward[at(p)], static_cast<float>(g));
    EXPECT_EQ(batch.terminated[at(p)], s.terminated[g] ? 1.0f : 0.0f);
    EXPECT_EQ(batch.truncated[at(p)], s.truncated[g] ? 1.0f : 0.0f);
    if (p >= k) trained.push_back(g);
  }
  // Front padding exactly when the episode start (or the oldest stored) is within burn-in.
  const int gu = g0 + (k - p0);
  EXPECT_EQ(p0, k - std::min({k, s.step[gu], gu - lo}));
  // Back padding only after the episode's end or the newest transition.
  const int g1 = g0 + (p1 - p0);
  if (p1 < steps - 1) {
    EXPECT_TRUE(s.terminated[g1] || s.truncated[g1] || g1 == hi - 1);
  }
  // The position after the last real transition holds its next observation.
  EXPECT_EQ(batch.obs(2, at(p1 + 1)), -static_cast<float>(g1));
  EXPECT_EQ(batch.obs(1, at(p1 + 1)), static_cast<float>(s.step[g1] + 1));
  for (int p = 0; p <= steps; ++p) {
    const bool real_obs = p >= p0 && p <= p1 + 1;
    EXPECT_EQ(batch.observed[at(p)], real_obs ? 1.0f : 0.0f) << "position " << p;
    if (!real_obs) {
      EXPECT_EQ(batch.obs.col(at(p)).squaredNorm(), 0.0f) << "padding is zero";
    }
    if (p < steps && (p < p0 || p > p1)) {
      EXPECT_EQ(batch.action(0, at(p)), 0.0f);
      EXPECT_EQ(batch.reward[at(p)], 0.0f);
    }
  }
  return trained;
}

const std::vector<int> kLengths{5, 1, 12, 3, 30, 7, 2, 9, 4};  // 73 transitions

}  // namespace

TEST(SequenceReplay, SequencesStayInOneEpisodeWithFrontAndBackPadding) {
  SequenceReplay replay(3, 1, 1000);
  const Stream s = fill(replay, kLengths);
  ASSERT_EQ(replay.size(), 73);
  EXPECT_EQ(replay.episodeStep(5), 0);  // the 1-step episode
  EXPECT_EQ(replay.episodeStep(8), 2);
  Rng rng(1);
  SequenceBatch batch;
  replay.sample(64, 4, 6, rng, batch);
  ASSERT_EQ(batch.steps(), 10);
  ASSERT_EQ(batch.obs.cols(), 11 * 64);
  ASSERT_EQ(batch.action.cols(), 10 * 64);
  for (int b = 0; b < 64; ++b) {
    SCOPED_TRACE("sequence " + std::to_string(b));
    checkSequence(batch, b, s, 0, 73);
  }
}

TEST(SequenceReplay, EveryTransitionIsTrainedIncludingEpisodeStarts) {
  SequenceReplay replay(3, 1, 1000);
  const Stream s = fill(replay, kLengths);
  Rng rng(2);
  SequenceBatch batch;
  std::set<int> first, trained;
  for (int round = 0; round < 40; ++round) {
    replay.sample(32, 8, 4, rng, batch);
    for (int b = 0; b < 32; ++b) {
      const std::vector<int> t = checkSequence(batch, b, s, 0, 73);
      if (t.empty()) continue;
      first.insert(t.front());
      trained.insert(t.begin(), t.end());
    }
  }
  EXPECT_EQ(first.size(), 73u);  // every stored transition starts a trained part
  EXPECT_EQ(trained.size(), 73u);
}

TEST(SequenceReplay, RingWrapsAndSequencesNeverReachOverwrittenTransitions) {
  SequenceReplay replay(3, 1, 16);
  const Stream s = fill(replay, kLengths);  // 73 transitions: slots hold 57..72
  EXPECT_EQ(replay.size(), 16);
  EXPECT_EQ(replay.position(), 73 % 16);
  Rng rng(3);
  SequenceBatch batch;
  std::set<int> seen;
  bool crossed_physical_end = false;
  for (int round = 0; round < 20; ++round) {
    replay.sample(16, 5, 5, rng, batch);
    for (int b = 0; b < 16; ++b) {
      const std::vector<int> t = checkSequence(batch, b, s, 57, 73);
      seen.insert(t.begin(), t.end());
      for (int g : t) crossed_physical_end |= g % 16 == 15 && t.back() > g;
    }
  }
  EXPECT_EQ(*seen.begin(), 57);
  EXPECT_EQ(*seen.rbegin(), 72);
  EXPECT_TRUE(crossed_physical_end) << "sequences run on across slot 15 -> slot 0";
}

TEST(SequenceReplay, SameSeedSameSamplesOtherSeedOthers) {
  SequenceReplay replay(3, 1, 50);
  fill(replay, kLengths);
  Rng a(7), b(7), c(8);
  SequenceBatch x, y, z;
  replay.sample(20, 3, 5, a, x);
  replay.sample(20, 3, 5, b, y);
  replay.sample(20, 3, 5, c, z);
  EXPECT_EQ(x.obs, y.obs);
  EXPECT_EQ(x.mask, y.mask);
  EXPECT_EQ(x.observed, y.observed);
  EXPECT_NE(x.obs, z.obs);
}

TEST(SequenceReplay, NoBurnInAndTheRunningEpisode) {
  SequenceReplay replay(3, 1, 100);
  const Stream s = fill(replay, {3});  // one running episode of 3 transitions
  Rng rng(4);
  SequenceBatch batch;
  replay.sample(8, 0, 5, rng, batch);
  for (int b = 0; b < 8; ++b) checkSequence(batch, b, s, 0, 3);
  EXPECT_EQ(batch.mask.leftCols(8), Eigen::RowVectorXf::Ones(8));  // position 0 always real
}

TEST(SequenceReplay, RejectsBadInput) {
  EXPECT_THROW(SequenceReplay(0, 1, 10), InputError);
  EXPECT_THROW(SequenceReplay(3, 1, 0), InputError);
  SequenceReplay replay(3, 1, 10);
  Rng rng(0);
  SequenceBatch batch;
  EXPECT_THROW(replay.sample(4, 2, 2, rng, batch), InputError);  // empty
  EXPECT_THROW(replay.add(Eigen::Vector2f::Zero(), Eigen::VectorXf::Zero(1), 0.0f,
                          Eigen::Vector3f::Zero(), false, false),
               InputError);
  fill(replay, {4});
  EXPECT_THROW(replay.sample(4, -1, 2, rng, batch), InputError);
  EXPECT_THROW(replay.sample(4, 2, 0, rng, batch), InputError);
  EXPECT_THROW(replay.sample(0, 2, 2, rng, batch), InputError);
}
