// The damaged-sector predictor: its inputs by hand, its fill, learning a rule it can see, files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/envs/sector_predictor.hpp"

namespace hn = hybridnav;
using hn::learning::NavSpec;
using hn::learning::SectorPredictor;
using hn::learning::SectorPredictorConfig;

namespace {

NavSpec smallSpec() {
  NavSpec s;
  s.bins = 4;
  s.lidar_beams = 8;
  s.range_scale = 4.0;
  s.lidar_max_range = 10.0;
  return s;
}

}  // namespace

TEST(SectorPredictor, InputAndTargetByHand) {
  const NavSpec spec = smallSpec();
  // Bins of two beams each. Bin 1 is half dead, bin 2 wholly dead, bin 3 beyond the range scale.
  const std::vector<float> scan{1.0f, 2.0f, 0.0f, 3.0f, 0.0f, 0.0f, 6.0f, 9.0f};
  const std::vector<float> memory{1.0f, 2.0f, 0.5f, 3.0f, 2.0f, 0.0f, 6.0f, 9.0f};
  const Eigen::VectorXf in = hn::learning::predictorInput(spec, scan, memory);
  ASSERT_EQ(in.size(), 12);
  const float live[4] = {0.25f, 0.75f, 1.0f, 1.0f};  // min live range / 4, 1 with none live
  const float frac[4] = {1.0f, 0.5f, 0.0f, 1.0f};
  const float mem[4] = {0.25f, 0.125f, 0.5f, 1.0f};  // bin 2: beam 4 remembered at 2 m
  for (int b = 0; b < 4; ++b) {
    EXPECT_FLOAT_EQ(in[b], live[b]) << b;
    EXPECT_FLOAT_EQ(in[4 + b], frac[b]) << b;
    EXPECT_FLOAT_EQ(in[8 + b], mem[b]) << b;
  }
  // The target counts every beam of the clean scan.
  const std::vector<float> clean{1.0f, 2.0f, 0.4f, 3.0f, 2.0f, 1.0f, 6.0f, 9.0f};
  const Eigen::VectorXf t = hn::learning::predictorTarget(spec, clean);
  EXPECT_FLOAT_EQ(t[0], 0.25f);
  EXPECT_FLOAT_EQ(t[1], 0.1f);
  EXPECT_FLOAT_EQ(t[2], 0.25f);
  EXPECT_FLOAT_EQ(t[3], 1.0f);
  // A scan of the wrong width is refused, naming both widths.
  const std::vector<float> short_scan(7, 1.0f);
  try {
    hn::learning::predictorInput(spec, short_scan, memory);
    FAIL() << "accepted 7 beams";
  } catch (const hn::core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("7 beams"), std::string::npos) << e.what();
  }
}

TEST(SectorPredictor, FillWritesOnlyDeadBeams) {
  const NavSpec spec = smallSpec();
  SectorPredictor p(spec, SectorPredictorConfig{}, 1);
  std::vector<float> scan{1.0f, 0.0f, 0.0f, 3.0f, 0.0f, 0.0f, 6.0f, 0.0f};
  Eigen::VectorXf prediction(4);
  prediction << 0.5f, 0.25f, 1.0f, 0.0f;
  p.fill(scan, prediction);
  EXPECT_FLOAT_EQ(scan[0], 1.0f);   // live: kept
  EXPECT_FLOAT_EQ(scan[1], 2.0f);   // 0.5 x range scale
  EXPECT_FLOAT_EQ(scan[2], 1.0f);   // 0.25 x 4
  EXPECT_FLOAT_EQ(scan[3], 3.0f);   // live
  EXPECT_FLOAT_EQ(scan[4], 10.0f);  // predicted free: the sensor's max range
  EXPECT_FLOAT_EQ(scan[5], 10.0f);
  EXPECT_FLOAT_EQ(scan[6], 6.0f);
  EXPECT_GT(scan[7], 0.0f);  // a prediction of 0 still makes the beam a return, not dead
}

// Synthetic scans where a dead bin equals the mean of its two neighbours: the live bins show the
// answer, the memory block is stale. The trained predictor must beat both baselines by far.
TEST(SectorPredictor, LearnsWhatTheLiveBinsShow) {
  NavSpec spec;
  spec.bins = 8;
  spec.lidar_beams = 8;
  spec.range_scale = 4.0;
  hn::core::Rng rng(7);
  const int samples = 4000;
  Eigen::MatrixXf in(24, samples), target(8, samples);
  for (int j = 0; j < samples; ++j) {
    std::vector<float> clean(8), scan(8), memory(8);
    for (int k = 0; k < 8; k += 2) clean[k] = 0.5f + 3.0f * float(rng.uniform());
    for (int k = 1; k < 8; k += 2) clean[k] = 0.5f * (clean[k - 1] + clean[(k + 1) % 8]);
    const int dead = 1 + 2 * static_cast<int>(rng.uniformIndex(4));  // one odd beam dead
    for (int k = 0; k < 8; ++k) {
      scan[k] = k == dead ? 0.0f : clean[k];
      memory[k] = k == dead ? 0.5f + 3.0f * float(rng.uniform()) : clean[k];
    }
    in.col(j) = hn::learning::predictorInput(spec, scan, memory);
    target.col(j) = hn::learning::predictorTarget(spec, clean);
  }
  SectorPredictorConfig cfg;
  cfg.hidden = {64, 64};
  cfg.epochs = 60;
  SectorPredictor p(spec, cfg, 3);
  const Eigen::MatrixXf test_in = in.rightCols(1000), test_target = target.rightCols(1000);
  const Eigen::MatrixXf train_in = in.leftCols(3000), train_target = target.leftCols(3000);
  for (int e = 0; e < cfg.epochs; ++e) p.trainEpoch(train_in, train_target, rng);
  const double live_only = p.loss(test_in, test_target, 0);
  const double memory = p.loss(test_in, test_target, 2);
  const double learned = p.loss(test_in, test_target);
  // Live-only reads 1 in the dead bin: its error is known in closed form, (1 - t)^2 on average.
  EXPECT_GT(live_only, 0.05);
  EXPECT_GT(memory, 0.05);
  EXPECT_LT(learned, 0.1 * std::min(live_only, memory)) << live_only << " " << memory;
}

TEST(SectorPredictor, SaveLoadRoundTripAndSpecCheck) {
  const NavSpec spec = smallSpec();
  SectorPredictor p(spec, SectorPredictorConfig{}, 5);
  const auto path = std::filesystem::path(testing::TempDir()) / "predictor.safetensors";
  p.save(path);
  SectorPredictor q = SectorPredictor::load(path, spec);
  Eigen::VectorXf x = Eigen::VectorXf::LinSpaced(12, 0.0f, 1.0f);
  EXPECT_TRUE(p.predict(x).isApprox(q.predict(x)));
  NavSpec other = spec;
  other.bins = 2;
  EXPECT_THROW(SectorPredictor::load(path, other), hn::core::InputError);
  std::filesystem::remove(path);
}
