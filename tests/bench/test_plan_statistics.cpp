#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hybridnav/bench/plan_benchmark.hpp"

using namespace hybridnav;
using bench::median;
using bench::PlanRun;
using bench::quantile;
using planning::PlanStatus;

TEST(PlanStatistics, MedianOfOddAndEvenSamples) {
  EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);  // mean of the two middle values
  EXPECT_DOUBLE_EQ(median({7.0}), 7.0);
  EXPECT_TRUE(std::isnan(median({})));
}

TEST(PlanStatistics, QuantileInterpolatesBetweenOrderStatistics) {
  // Type 7: h = (n - 1) q. For 1..5 and q = 0.95, h = 3.8: 4 + 0.8 (5 - 4) = 4.8.
  EXPECT_NEAR(quantile({5.0, 3.0, 1.0, 4.0, 2.0}, 0.95), 4.8, 1e-12);
  // 1..20: h = 18.05, x[18] = 19, x[19] = 20 -> 19.05.
  std::vector<double> v;
  for (int k = 20; k >= 1; --k) v.push_back(k);
  EXPECT_NEAR(quantile(v, 0.95), 19.05, 1e-12);
  EXPECT_NEAR(quantile(v, 0.25), 5.75, 1e-12);  // h = 4.75: 5 + 0.75
  EXPECT_DOUBLE_EQ(quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 20.0);
  EXPECT_DOUBLE_EQ(quantile({2.0}, 0.95), 2.0);
  EXPECT_TRUE(std::isnan(quantile({}, 0.95)));
}

TEST(PlanStatistics, SummaryCountsSuccessesAndSummarisesRatiosOfSuccessesOnly) {
  auto run = [](std::size_t planner, PlanStatus status, bool valid, double time,
                std::optional<double> ratio) {
    PlanRun r;
    r.planner = planner;
    r.status = status;
    r.valid = valid;
    r.success = valid && (status == PlanStatus::Exact || status == PlanStatus::Approximate);
    r.time_s = time;
    if (ratio) r.length = *ratio * 10.0;
    r.ratio = r.success ? ratio : std::nullopt;
    return r;
  };
  const std::vector<PlanRun> runs{
      run(0, PlanStatus::Exact, true, 0.010, 1.0),
      run(0, PlanStatus::Exact, true, 0.030, 0.9),
      run(0, PlanStatus::Exact, false, 0.020, 0.5),  // invalid path: not a success
      run(0, PlanStatus::Timeout, false, 1.000, std::nullopt),
      run(1, PlanStatus::NoPath, false, 0.5, std::nullopt),
  };
  const auto s = bench::summarizeRuns({"a", "b"}, runs);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].planner, "a");
  EXPECT_EQ(s[0].runs, 4u);
  EXPECT_EQ(s[0].successes, 2u);
  EXPECT_DOUBLE_EQ(s[0].success_rate, 0.5);
  EXPECT_NEAR(s[0].median_time_s, 0.025, 1e-12);            // times of all four runs
  EXPECT_NEAR(s[0].p95_time_s, 0.03 + 0.85 * 0.97, 1e-12);  // h = 2.85
  EXPECT_NEAR(s[0].median_ratio, 0.95, 1e-12);              // 1.0 and 0.9 only
  EXPECT_DOUBLE_EQ(s[0].worst_ratio, 1.0);
  EXPECT_DOUBLE_EQ(s[0].below_one, 0.5);
  EXPECT_DOUBLE_EQ(s[0].at_most_one, 1.0);
  EXPECT_EQ(s[0].status_counts[static_cast<int>(PlanStatus::Exact)], 3u);
  EXPECT_EQ(s[0].status_counts[static_cast<int>(PlanStatus::Timeout)], 1u);
  EXPECT_EQ(s[1].runs, 1u);
  EXPECT_EQ(s[1].successes, 0u);
  EXPECT_DOUBLE_EQ(s[1].success_rate, 0.0);
  EXPECT_TRUE(std::isnan(s[1].median_ratio));
  EXPECT_TRUE(std::isnan(s[1].worst_ratio));
  EXPECT_EQ(s[1].status_counts[static_cast<int>(PlanStatus::NoPath)], 1u);
}

TEST(PlanStatistics, StatusListCoversEveryStatusInEnumOrder) {
  const auto& all = bench::allPlanStatuses();
  ASSERT_EQ(all.size(), 9u);
  for (std::size_t k = 0; k < all.size(); ++k) EXPECT_EQ(static_cast<std::size_t>(all[k]), k);
  EXPECT_EQ(planning::toString(all.back()), "time_cap");
}
