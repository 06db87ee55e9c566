#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/corruption.hpp"
#include "hybridnav/world/limits.hpp"

using namespace hybridnav::world;
namespace core = hybridnav::core;

namespace {

LidarSpec fullCircle(int beams = 360) {
  LidarSpec spec;
  spec.beams = beams;
  spec.fov = 2.0 * kPi;
  spec.min_range = 0.1;
  spec.max_range = 10.0;
  return spec;
}

/// 181 beams over 180 deg: one beam per degree, beams at both ends of the fov.
LidarSpec halfCircle() {
  LidarSpec spec = fullCircle(181);
  spec.fov = kPi;
  return spec;
}

std::vector<float> scanOf(const LidarSpec& spec, float value) {
  return std::vector<float>(static_cast<std::size_t>(spec.beams), value);
}

std::vector<float> corrupted(Corruption& c, const LidarSpec& spec, float value = 5.0f) {
  auto scan = scanOf(spec, value);
  c.apply(scan, spec);
  return scan;
}

/// Lengths of the maximal runs of zero readings; on a ring a run may cross beam 0.
std::vector<int> zeroRuns(const std::vector<float>& r, bool ring) {
  const int n = static_cast<int>(r.size());
  int first_live = 0;
  while (first_live < n && r[static_cast<std::size_t>(first_live)] == 0.0f) ++first_live;
  if (first_live == n) return {n};
  const int begin = ring ? first_live : 0;
  std::vector<int> runs;
  int run = 0;
  for (int t = 0; t < n; ++t) {
    const bool zero = r[static_cast<std::size_t>((begin + t) % n)] == 0.0f;
    if (zero) {
      ++run;
    } else if (run > 0) {
      runs.push_back(run);
      run = 0;
    }
  }
  if (run > 0) runs.push_back(run);
  return runs;
}

std::vector<bool> zeroMask(const std::vector<float>& r) {
  std::vector<bool> m(r.size());
  for (std::size_t k = 0; k < r.size(); ++k) m[k] = r[k] == 0.0f;
  return m;
}

int countZeros(const std::vector<float>& r) {
  int n = 0;
  for (float x : r) n += x == 0.0f;
  return n;
}

/// Binomial count bound: |hits - n p| <= 5 sqrt(n p (1 - p)).
void expectBinomial(long hits, long trials, double p) {
  const double mean = static_cast<double>(trials) * p;
  EXPECT_NEAR(static_cast<double>(hits), mean, 5.0 * std::sqrt(mean * (1.0 - p)))
      << hits << " of " << trials << " at p = " << p;
}

void expectInputError(const std::string& spec, std::initializer_list<std::string> fragments) {
  try {
    (void)Corruption::parse(spec);
    ADD_FAILURE() << "no InputError for '" << spec << "'";
  } catch (const core::InputError& e) {
    for (const auto& f : fragments) EXPECT_THAT(e.what(), ::testing::HasSubstr(f)) << spec;
  }
}

}  // namespace

TEST(CorruptionSectors, ZeroExactlyKRunsOfTheGivenWidthOnFullCircle) {
  const LidarSpec spec = fullCircle();
  Corruption c = Corruption::parse("sectors:k=3,width=20deg");
  const double beams_per_sector = (20.0 * kPi / 180.0) / spec.angleIncrement();
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    c.reset(seed);
    const auto runs = zeroRuns(corrupted(c, spec), true);
    ASSERT_EQ(runs.size(), 3u) << "seed " << seed;
    for (int len : runs) EXPECT_NEAR(len, beams_per_sector, 1.0) << "seed " << seed;
  }
}

TEST(CorruptionSectors, EveryBeamEquallyLikelyToBeDamagedAcrossTheWrap) {
  // Uniform placement on a ring: each beam is dead with probability 3 * 20 / 360.
  const LidarSpec spec = fullCircle();
  Corruption c = Corruption::parse("sectors:k=3,width=20deg");
  const int episodes = 3000;
  std::vector<long> hits(360, 0);
  int wrapped = 0;
  for (int e = 0; e < episodes; ++e) {
    c.reset(static_cast<std::uint64_t>(e) + 1000);
    const auto scan = corrupted(c, spec);
    for (std::size_t k = 0; k < scan.size(); ++k) hits[k] += scan[k] == 0.0f;
    wrapped += scan.front() == 0.0f && scan.back() == 0.0f;
  }
  for (std::size_t k = 0; k < hits.size(); ++k) expectBinomial(hits[k], episodes, 60.0 / 360.0);
  EXPECT_GT(wrapped, 0);  // some sector crossed beam 0 as one sector
}

TEST(CorruptionSectors, PartialFovKeepsSectorsInsideWithTheirWidth) {
  const LidarSpec spec = halfCircle();
  Corruption c = Corruption::parse("sectors:k=2,width=30deg");
  const double beams_per_sector = (30.0 * kPi / 180.0) / spec.angleIncrement();
  bool first_hit = false, last_hit = false;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    c.reset(seed);
    const auto scan = corrupted(c, spec);
    const auto runs = zeroRuns(scan, false);
    ASSERT_EQ(runs.size(), 2u) << "seed " << seed;
    for (int len : runs) EXPECT_NEAR(len, beams_per_sector, 1.0) << "seed " << seed;
    first_hit |= scan.front() == 0.0f;
    last_hit |= scan.back() == 0.0f;
  }
  EXPECT_TRUE(first_hit);
  EXPECT_TRUE(last_hit);
}

TEST(CorruptionSectors, FractionZeroesThatShareOfTheFov) {
  const LidarSpec ring = fullCircle();
  Corruption c = Corruption::parse("sectors:fraction=25%,k=2");
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    c.reset(seed);
    const auto scan = corrupted(c, ring);
    EXPECT_EQ(zeroRuns(scan, true).size(), 2u);
    EXPECT_NEAR(countZeros(scan), 0.25 * 360, 2.0);
  }
  const LidarSpec half = halfCircle();
  Corruption d = Corruption::parse("sectors:fraction=0.5");
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    d.reset(seed);
    const auto scan = corrupted(d, half);
    EXPECT_EQ(zeroRuns(scan, false).size(), 1u);
    EXPECT_NEAR(countZeros(scan), 0.5 * 181, 1.0);
  }
}

TEST(CorruptionSectors, OverlapAllowedSometimesMergesSectors) {
  const LidarSpec spec = fullCircle();
  Corruption c = Corruption::parse("sectors:k=3,width=60deg,overlap=1");
  int merged = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    c.reset(seed);
    const auto scan = corrupted(c, spec);
    const auto runs = zeroRuns(scan, true);
    merged += runs.size() < 3;
    EXPECT_LE(countZeros(scan), 180);
    EXPECT_GE(countZeros(scan), 60);
    for (int len : runs) EXPECT_GE(len, 60);
  }
  EXPECT_GT(merged, 0);
}

TEST(CorruptionSectors, WiderThanFovIsRejected) {
  expectInputError("sectors:width=400deg", {"400deg", "width"});
  Corruption c = Corruption::parse("sectors:width=200deg");
  const LidarSpec half = halfCircle();
  EXPECT_NO_THROW(c.check(fullCircle()));
  EXPECT_THROW(c.check(half), core::InputError);
  auto scan = scanOf(half, 5.0f);
  EXPECT_THROW(c.apply(scan, half), core::InputError);
}

TEST(CorruptionSectors, MoreSectorsThanBeamsAreRejectedBeforeAnyWork) {
  // Found by fuzzing: k=270001437 kept apply() busy for minutes on a 90-beam scan. Such a k
  // is now refused by the parser (the sector limit); below it, more sectors than beams is
  // refused against the lidar.
  EXPECT_THROW(Corruption::parse("sectors:fraction=12%,k=270001437"), core::InputError);
  Corruption c = Corruption::parse("sectors:fraction=12%,k=5000");
  const LidarSpec spec = fullCircle(90);
  try {
    c.check(spec);
    ADD_FAILURE() << "accepted 5000 sectors on 90 beams";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("k=5000 sectors exceed the lidar's 90 beams"));
  }
  auto scan = scanOf(spec, 5.0f);
  EXPECT_THROW(c.apply(scan, spec), core::InputError);
  // One sector per beam is still a damaged sensor.
  Corruption every = Corruption::parse("sectors:k=90,width=4deg");
  every.reset(3);
  EXPECT_NO_THROW(every.apply(scan, spec));
  EXPECT_GT(countZeros(scan), 0);
}

TEST(CorruptionModes, EpisodeDamagePersistsAndIsRedrawnNextEpisode) {
  const LidarSpec spec = fullCircle();
  Corruption c = Corruption::parse("sectors:k=3,width=20deg+noise:sigma=0.05");
  c.reset(11);
  const auto first = corrupted(c, spec);
  const auto mask = zeroMask(first);
  EXPECT_EQ(c.damagedMask(spec), mask);
  for (int scan = 0; scan < 10; ++scan) {
    const auto next = corrupted(c, spec);
    EXPECT_EQ(zeroMask(next), mask);
    EXPECT_NE(next, first);  // the noise is redrawn every scan
  }
  c.reset(12);
  EXPECT_NE(zeroMask(corrupted(c, spec)), mask);
  c.reset(11);
  EXPECT_EQ(zeroMask(corrupted(c, spec)), mask);
}

TEST(CorruptionModes, ScanModeRedrawsEveryScanAndEpisodeModeDropoutDoesNot) {
  const LidarSpec spec = fullCircle();
  Corruption c = Corruption::parse("sectors:k=3,width=20deg,mode=scan");
  c.reset(5);
  auto previous = zeroMask(corrupted(c, spec));
  for (int scan = 0; scan < 10; ++scan) {
    const auto mask = zeroMask(corrupted(c, spec));
    EXPECT_NE(mask, previous);
    previous = mask;
  }
  EXPECT_EQ(c.damagedMask(spec), std::vector<bool>(360, false));

  Corruption d = Corruption::parse("dropout:p=0.2,mode=episode");
  d.reset(5);
  const auto mask = zeroMask(corrupted(d, spec));
  EXPECT_GT(countZeros(corrupted(d, spec)), 0);
  for (int scan = 0; scan < 10; ++scan) EXPECT_EQ(zeroMask(corrupted(d, spec)), mask);
  EXPECT_EQ(d.damagedMask(spec), mask);
}

TEST(CorruptionDropout, RateWithinBinomialBound) {
  const LidarSpec spec = fullCircle();
  for (const char* text : {"dropout:p=0.1", "dropout:p=10%,to=max"}) {
    Corruption c = Corruption::parse(text);
    c.reset(3);
    const bool to_max = std::string(text).find("max") != std::string::npos;
    const float dropped = to_max ? static_cast<float>(spec.max_range) : 0.0f;
    long hits = 0, trials = 0, other = 0;
    for (int scan = 0; scan < 300; ++scan) {
      for (float r : corrupted(c, spec)) {
        hits += r == dropped;
        other += r != dropped && r != 5.0f;
        ++trials;
      }
    }
    expectBinomial(hits, trials, 0.1);
    EXPECT_EQ(other, 0) << text;
  }
}

TEST(CorruptionNoise, MeanAndStandardDeviation) {
  const LidarSpec spec = fullCircle();
  Corruption c = Corruption::parse("noise:sigma=0.05m");
  c.reset(9);
  double sum = 0.0, sum2 = 0.0;
  long n = 0;
  for (int scan = 0; scan < 300; ++scan) {
    for (float r : corrupted(c, spec)) {
      sum += r - 5.0;
      sum2 += (r - 5.0) * (r - 5.0);
      ++n;
    }
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 5.0 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.05, 5.0 * 0.05 / std::sqrt(2.0 * n));
}

TEST(CorruptionNoise, RelativeSigmaScalesWithRange) {
  const LidarSpec spec = fullCircle();
  Corruption c = Corruption::parse("noise:sigma=2%,relative=1");
  c.reset(4);
  double sum2[2] = {0, 0};
  long n[2] = {0, 0};
  const float truth[2] = {2.0f, 8.0f};
  for (int scan = 0; scan < 300; ++scan) {
    auto r = scanOf(spec, 0.0f);
    for (std::size_t k = 0; k < r.size(); ++k) r[k] = truth[k % 2];
    c.apply(r, spec);
    for (std::size_t k = 0; k < r.size(); ++k) {
      sum2[k % 2] += (r[k] - truth[k % 2]) * (r[k] - truth[k % 2]);
      ++n[k % 2];
    }
  }
  EXPECT_NEAR(std::sqrt(sum2[0] / n[0]), 0.02 * 2.0, 0.02 * 2.0 * 0.03);
  EXPECT_NEAR(std::sqrt(sum2[1] / n[1]), 0.02 * 8.0, 0.02 * 8.0 * 0.03);
}

TEST(CorruptionNoise, ClampsToRangeLimitsAndKeepsZeros) {
  const LidarSpec spec = fullCircle();
  Corruption c = Corruption::parse("noise:sigma=3");
  c.reset(2);
  int at_min = 0, at_max = 0;
  for (int scan = 0; scan < 50; ++scan) {
    auto r = scanOf(spec, 0.0f);
    for (std::size_t k = 0; k < r.size(); ++k)
      r[k] = k % 3 == 0 ? 0.0f : (k % 3 == 1 ? 0.2f : 9.9f);
    c.apply(r, spec);
    for (std::size_t k = 0; k < r.size(); ++k) {
      if (k % 3 == 0) {
        EXPECT_EQ(r[k], 0.0f);
        continue;
      }
      EXPECT_GE(r[k], static_cast<float>(spec.min_range));
      EXPECT_LE(r[k], static_cast<float>(spec.max_range));
      at_min += r[k] == static_cast<float>(spec.min_range);
      at_max += r[k] == static_cast<float>(spec.max_range);
    }
  }
  EXPECT_GT(at_min, 0);
  EXPECT_GT(at_max, 0);
}

TEST(CorruptionSpikes, RateAndUniformValues) {
  const LidarSpec spec = fullCircle();
  Corruption c = Corruption::parse("spikes:p=0.05");
  c.reset(8);
  long hits = 0, trials = 0;
  double sum = 0.0;
  for (int scan = 0; scan < 300; ++scan) {
    for (float r : corrupted(c, spec)) {
      ++trials;
      if (r == 5.0f) continue;
      ++hits;
      sum += r;
      EXPECT_GE(r, static_cast<float>(spec.min_range));
      EXPECT_LE(r, static_cast<float>(spec.max_range));
    }
  }
  expectBinomial(hits, trials, 0.05);
  const double uniform_sd = (spec.max_range - spec.min_range) / std::sqrt(12.0);
  EXPECT_NEAR(sum / hits, 0.5 * (spec.min_range + spec.max_range),
              5.0 * uniform_sd / std::sqrt(static_cast<double>(hits)));
  EXPECT_EQ(countZeros(corrupted(c, spec, 0.0f)), 360);  // dead beams stay dead
}

TEST(CorruptionBias, OffsetAndScaleAreExactAndClamped) {
  LidarSpec spec = fullCircle(5);
  Corruption c = Corruption::parse("bias:offset=0.1m,scale=1.5");
  std::vector<float> r = {2.0f, 0.0f, 9.0f, 0.1f, 4.0f};
  c.apply(r, spec);
  EXPECT_FLOAT_EQ(r[0], 3.1f);
  EXPECT_EQ(r[1], 0.0f);
  EXPECT_FLOAT_EQ(r[2], 10.0f);  // 13.6 clamped to max_range
  EXPECT_FLOAT_EQ(r[3], 0.25f);
  EXPECT_FLOAT_EQ(r[4], 6.1f);

  Corruption d = Corruption::parse("bias:offset=-1");
  std::vector<float> s = {0.5f, 3.0f, 0.0f, 10.0f, 1.05f};
  d.apply(s, spec);
  EXPECT_FLOAT_EQ(s[0], 0.1f);  // clamped to min_range
  EXPECT_FLOAT_EQ(s[1], 2.0f);
  EXPECT_EQ(s[2], 0.0f);
  EXPECT_FLOAT_EQ(s[3], 9.0f);
  EXPECT_FLOAT_EQ(s[4], 0.1f);
}

TEST(CorruptionPipeline, AppliesModelsInTheOrderGiven) {
  const LidarSpec spec = fullCircle(4);
  auto run = [&](const char* text) {
    Corruption c = Corruption::parse(text);
    std::vector<float> r = {2.0f, 2.0f, 2.0f, 2.0f};
    c.apply(r, spec);
    return r.front();
  };
  EXPECT_FLOAT_EQ(run("bias:scale=2+bias:offset=1"), 5.0f);
  EXPECT_FLOAT_EQ(run("bias:offset=1+bias:scale=2"), 6.0f);
  EXPECT_FLOAT_EQ(run("bias:offset=1+dropout:p=1,to=max"), 10.0f);
  EXPECT_FLOAT_EQ(run("dropout:p=1,to=max+bias:offset=-1"), 9.0f);
  EXPECT_FLOAT_EQ(run("dropout:p=1+bias:offset=1"), 0.0f);

  // Zeroed sectors stay zero through later noise.
  const LidarSpec ring = fullCircle();
  Corruption c = Corruption::parse("sectors:k=2,width=30deg+noise:sigma=0.5+bias:offset=0.3");
  c.reset(1);
  const auto scan = corrupted(c, ring);
  EXPECT_EQ(zeroMask(scan), c.damagedMask(ring));
  EXPECT_NEAR(countZeros(scan), 60, 2);
}

TEST(CorruptionPipeline, DeterministicUnderSeedAndStagesAreIndependent) {
  const LidarSpec spec = fullCircle();
  const char* text =
      "sectors:k=2,width=15deg+dropout:p=0.05+noise:sigma=0.03+spikes:p=0.01+bias:offset=0.02";
  Corruption a = Corruption::parse(text), b = Corruption::parse(text),
             other = Corruption::parse(text);
  a.reset(7);
  b.reset(7);
  other.reset(8);
  for (int scan = 0; scan < 5; ++scan) {
    EXPECT_EQ(corrupted(a, spec), corrupted(b, spec));
    EXPECT_NE(corrupted(a, spec), corrupted(other, spec));
    (void)corrupted(b, spec);
  }
  Corruption copy = a;
  for (int scan = 0; scan < 5; ++scan) EXPECT_EQ(corrupted(a, spec), corrupted(copy, spec));

  // A stage's draws do not depend on the stages after it.
  Corruption alone = Corruption::parse("sectors:k=3,width=20deg");
  Corruption more = Corruption::parse("sectors:k=3,width=20deg+dropout:p=0.3,mode=episode");
  Corruption noisy = Corruption::parse("sectors:k=3,width=20deg+noise:sigma=0.1");
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    alone.reset(seed);
    noisy.reset(seed);
    more.reset(seed);
    EXPECT_EQ(zeroMask(corrupted(alone, spec)), zeroMask(corrupted(noisy, spec)));
    const auto with_dropout = more.damagedMask(spec);
    const auto sectors = alone.damagedMask(spec);
    for (std::size_t k = 0; k < sectors.size(); ++k)
      EXPECT_TRUE(!sectors[k] || with_dropout[k]) << k;
  }
}

TEST(CorruptionParse, ErrorsNameTheTokenAndTheValidChoices) {
  expectInputError("sector:k=3",
                   {"'sector'", "valid models: sectors, dropout, noise, spikes, bias"});
  expectInputError("sectors:k=3,wdth=20deg",
                   {"'wdth'", "valid keys: k, width, fraction, overlap, mode"});
  expectInputError("noise:sigma=abc", {"sigma", "'abc'"});
  expectInputError("noise:sigma=-0.1", {"sigma", "-0.1"});
  expectInputError("noise:sigma=3deg", {"sigma", "deg"});
  expectInputError("noise:sigma=0.1cm", {"'cm'", "valid units"});
  expectInputError("noise:sigma=0.1,sigma=0.2", {"twice"});
  expectInputError("noise:sigma", {"key=value", "'sigma'"});
  expectInputError("noise:relative=1", {"missing", "sigma"});
  expectInputError("dropout:p=1.5", {"'p'", "1.5"});
  expectInputError("dropout:p=150%", {"'p'", "150%"});
  expectInputError("spikes:p=-0.01", {"'p'", "-0.01"});
  expectInputError("dropout:p=0.1,to=sky", {"'sky'", "zero, max"});
  expectInputError("dropout:p=0.1,mode=forever", {"'forever'", "episode, scan"});
  expectInputError("sectors:k=0,width=10deg", {"'k'"});
  expectInputError("sectors:k=two,width=10deg", {"'k'", "'two'"});
  expectInputError("sectors:k=2", {"width", "fraction"});
  expectInputError("sectors:width=10deg,fraction=10%", {"exactly one"});
  expectInputError("sectors:fraction=120%", {"fraction", "120%"});
  expectInputError("bias", {"offset", "scale"});
  expectInputError("bias:scale=0", {"scale"});
  expectInputError("noise:sigma=0.1++bias:offset=1", {"empty"});
}

TEST(CorruptionParse, EchoedTokensStayOnOneLine) {
  for (const std::string spec :
       {"bogus\nmodel", "sectors:k=2,width=10deg\n+noise:sigma=x\ty", "dropout:p=0.1,to=s\x7fky"}) {
    try {
      Corruption::parse(spec);
      ADD_FAILURE() << "no error for " << spec;
    } catch (const core::InputError& e) {
      const std::string message = e.what();
      for (const char c : message)
        EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
            << int(c) << ": " << message;
    }
  }
  expectInputError("bogus\nmodel", {"'bogus\\nmodel'"});
}

TEST(CorruptionParse, SectorCountIsBounded) {
  expectInputError("sectors:k=1000000000,width=1deg", {"'k'", std::to_string(kMaxLidarBeams)});
}

TEST(CorruptionParse, ToStringRoundTripsThroughParse) {
  EXPECT_EQ(Corruption::parse("sectors:k=3,width=20deg+noise:sigma=0.02").toString(),
            "sectors:k=3,width=20deg,overlap=0,mode=episode+noise:sigma=0.02,relative=0,mode=scan");
  const LidarSpec spec = fullCircle();
  for (const char* text :
       {"sectors:k=3,width=20deg+noise:sigma=0.02", "dropout:p=0.1,to=max",
        "sectors:fraction=25%,k=2", " sectors : k = 2 , width = 0.3rad , overlap = 1 ",
        "noise:sigma=1.5%,relative=1,mode=episode+spikes:p=0.001+bias:offset=-0.05m,scale=1.01",
        "dropout:p=0.1,mode=episode+sectors:width=0.1,mode=scan"}) {
    const Corruption c = Corruption::parse(text);
    const std::string canonical = c.toString();
    Corruption again = Corruption::parse(canonical);
    EXPECT_EQ(again.toString(), canonical) << text;
    Corruption original = c;
    original.reset(21);
    again.reset(21);
    for (int scan = 0; scan < 3; ++scan)
      EXPECT_EQ(corrupted(original, spec), corrupted(again, spec)) << text;
  }
}

TEST(CorruptionParse, NoneAndEmptyMeanNoCorruption) {
  for (const char* text : {"", "none", "  none "}) {
    Corruption c = Corruption::parse(text);
    EXPECT_TRUE(c.empty());
    EXPECT_EQ(c.toString(), "none");
    EXPECT_EQ(Corruption::parse(c.toString()).size(), 0u);
    const LidarSpec spec = fullCircle();
    EXPECT_EQ(corrupted(c, spec), scanOf(spec, 5.0f));
  }
  Corruption c;
  const LidarSpec spec = fullCircle(10);
  auto wrong = scanOf(fullCircle(9), 1.0f);
  EXPECT_THROW(c.apply(wrong, spec), core::InputError);
}
