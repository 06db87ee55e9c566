#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/world/distance_transform.hpp"

using namespace hybridnav::world;
namespace core = hybridnav::core;

TEST(LowerEnvelope, MatchesBruteForceMinimum) {
  core::Rng rng(3);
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

namespace {

// Every cell whose centre is closer than r cells to a blocked cell's closed square, by scanning
// all pairs of cells.
std::vector<std::uint8_t> bruteNearBlocked(const std::vector<std::uint8_t>& blocked, int w, int h,
                                           double r) {
  std::vector<std::uint8_t> out(blocked.size(), 0);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double cx = i + 0.5, cy = j + 0.5;
      bool near = false;
      for (int l = 0; l < h && !near; ++l)
        for (int k = 0; k < w && !near; ++k) {
          if (!blocked[static_cast<std::size_t>(l * w + k)]) continue;
          const double qx = std::clamp(cx, double(k), k + 1.0);
          const double qy = std::clamp(cy, double(l), l + 1.0);
          near = (k == i && l == j) || std::hypot(cx - qx, cy - qy) < r;
        }
      out[static_cast<std::size_t>(j * w + i)] = near ? 1 : 0;
    }
  return out;
}

}  // namespace

TEST(CellsNearBlocked, MatchesAllPairsScanOnRandomGridsAndRadii) {
  core::Rng rng(11);
  for (int trial = 0; trial < 120; ++trial) {
    const int w = rng.uniformInt(1, 37), h = rng.uniformInt(1, 29);
    const double density = rng.uniform(0.0, 0.3);
    std::vector<std::uint8_t> blocked(static_cast<std::size_t>(w * h));
    for (auto& b : blocked) b = rng.bernoulli(density) ? 1 : 0;
    // Radii from below one cell to beyond the grid, plus the exact half-cell distances where
    // a strict comparison decides.
    for (const double r : {rng.uniform(0.0, 1.0), rng.uniform(0.0, 6.0), rng.uniform(0.0, 40.0),
                           0.5, 1.0, 2.5, 5.0, double(rng.uniformInt(1, 20))}) {
      const auto got = cellsNearBlocked(blocked, w, h, r);
      const auto want = bruteNearBlocked(blocked, w, h, r);
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
          ASSERT_EQ(got[static_cast<std::size_t>(j * w + i)],
                    want[static_cast<std::size_t>(j * w + i)])
              << w << " x " << h << " grid, trial " << trial << ", radius " << r << ", cell " << i
              << ", " << j;
    }
  }
}

TEST(CellsNearBlocked, RadiusZeroOrNegativeKeepsTheBlockedCellsAlone) {
  const std::vector<std::uint8_t> blocked{0, 1, 0, 0, 0, 0};
  EXPECT_EQ(cellsNearBlocked(blocked, 3, 2, 0.0), blocked);
  EXPECT_EQ(cellsNearBlocked(blocked, 3, 2, -1.0), blocked);
  // Half a cell from the square: the cells beside it, not the diagonal ones (sqrt(2) / 2 away).
  const std::vector<std::uint8_t> side{1, 1, 1, 0, 1, 0};
  EXPECT_EQ(cellsNearBlocked(blocked, 3, 2, 0.6), side);
}

TEST(CellsNearBlocked, HugeRadiusCoversEveryCellOfAGridWithABlockedCell) {
  std::vector<std::uint8_t> blocked(200 * 150, 0);
  blocked[123] = 1;
  const auto out = cellsNearBlocked(blocked, 200, 150, 1e300);
  EXPECT_EQ(std::count(out.begin(), out.end(), 1), 200 * 150);
  const std::vector<std::uint8_t> empty(200 * 150, 0);
  EXPECT_EQ(cellsNearBlocked(empty, 200, 150, 1e300), empty);
}
