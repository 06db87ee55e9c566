#include <gtest/gtest.h>

#include <vector>

#include "hybridnav/world/distance_transform.hpp"
#include "hybridnav/world/random.hpp"

using namespace hybridnav::world;

TEST(LowerEnvelope, MatchesBruteForceMinimum) {
  Rng rng(3);
  LowerEnvelope envelope;
  for (int trial = 0; trial < 50; ++trial) {
    const int n = rng.uniformInt(1, 40);
    std::vector<double> f(n), d(n);
    std::vector<int> arg(n);
    for (double& v : f) v = rng.bernoulli(0.3) ? rng.uniform(0.0, 20.0) : 1e18;
    envelope.compute(f, d, arg);
    for (int q = 0; q < n; ++q) {
      double best = 1e300;
      for (int p = 0; p < n; ++p) best = std::min(best, double(q - p) * (q - p) + f[p]);
      ASSERT_DOUBLE_EQ(d[q], best) << "n " << n << " q " << q;
      ASSERT_DOUBLE_EQ(double(q - arg[q]) * (q - arg[q]) + f[arg[q]], best);
    }
  }
}
