#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace hybridnav::world {

/// \brief The 1D squared distance transform of sampled functions (Felzenszwalb & Huttenlocher,
/// "Distance Transforms of Sampled Functions", 2012): d[q] = min_p (q - p)^2 + f[p] and arg[q]
/// the minimising p, in O(n). Two passes (columns, then rows) give an exact 2D Euclidean
/// transform. Mark "no site" with a large finite f (e.g. 1e18), not infinity.
class LowerEnvelope {
 public:
  /// \brief f, d (and arg, when given) have the same length n >= 1.
  void compute(std::span<const double> f, std::span<double> d, std::span<int> arg = {});

 private:
  std::vector<int> v_;     // parabola sites of the envelope
  std::vector<double> z_;  // boundaries between them
};

/// \brief The cells of a width x height grid (row-major, index j * width + i) whose centre lies
/// less than `radius` cells from the square of a blocked cell, blocked cells included: 1 for
/// those, 0 for the others. Squares are closed, so a centre touching one at exactly `radius`
/// stays 0; radius <= 0 returns the blocked cells alone.
///
/// Exact for any radius in O(width * height) time and O(width) extra memory: a square t > 0
/// cells away along an axis is t - 1/2 away from the centre along it, so a separable
/// transform (a column pass, then a lower envelope of parabolas along each row, as in
/// LowerEnvelope) gives every centre's distance. Two sweeps take the blocked cells on or
/// below each row, then those on or above.
std::vector<std::uint8_t> cellsNearBlocked(std::span<const std::uint8_t> blocked, int width,
                                           int height, double radius);

}  // namespace hybridnav::world
