#pragma once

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

}  // namespace hybridnav::world
