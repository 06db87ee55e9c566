#include "hybridnav/world/distance_transform.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hybridnav::world {

void LowerEnvelope::compute(std::span<const double> f, std::span<double> d, std::span<int> arg) {
  const int n = static_cast<int>(f.size());
  if (n == 0) return;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  v_.resize(static_cast<std::size_t>(n));
  z_.resize(static_cast<std::size_t>(n) + 1);
  auto cross = [&](int q, int p) {
    return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * q - 2.0 * p);
  };
  int k = 0;
  v_[0] = 0;
  z_[0] = -kInf;
  z_[1] = kInf;
  for (int q = 1; q < n; ++q) {
    double s = cross(q, v_[k]);
    while (s <= z_[k]) s = cross(q, v_[--k]);  // z[0] = -inf stops it at k = 0
    v_[++k] = q;
    z_[k] = s;
    z_[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z_[k + 1] < q) ++k;
    const double dq = q - v_[k];
    d[q] = dq * dq + f[v_[k]];
    if (!arg.empty()) arg[q] = v_[k];
  }
}

namespace {

/// One sweep of cellsNearBlocked over the rows, upward or downward: in every row, the squared
/// distance from each centre to the nearest blocked square on the swept side (the rows
/// already visited, this one included), marking the centres it brings within the radius.
///
/// A square t > 0 cells away along an axis is t - 1/2 away from the centre, so with G(k) the
/// squared vertical gap to the nearest swept blocked cell of column k, the squared distance
/// from centre i is min(G(i), min_{k<i} (i - 1/2 - k)^2 + G(k), min_{k>i} (i + 1/2 - k)^2 +
/// G(k)): the lower envelope of the parabolas (q - k)^2 + G(k) (Felzenszwalb & Huttenlocher,
/// as LowerEnvelope) evaluated half a cell either side of i, where each side's other
/// parabolas only lie higher. Columns with G(k) >= radius^2 cannot bring any centre within
/// the radius and are left out of the envelope.
class HalfPlaneSweep {
 public:
  HalfPlaneSweep(std::span<const std::uint8_t> blocked, int width, int height, double radius)
      : blocked_(blocked),
        w_(width),
        h_(height),
        radius_(radius),
        radius2_(radius * radius),
        nearest_(static_cast<std::size_t>(width)) {}

  void run(bool upward, std::vector<std::uint8_t>& out) {
    std::fill(nearest_.begin(), nearest_.end(), kNone);
    for (int step = 0; step < h_; ++step) {
      const int j = upward ? step : h_ - 1 - step;
      const std::size_t row = static_cast<std::size_t>(j) * static_cast<std::size_t>(w_);
      sites_.clear();
      for (int i = 0; i < w_; ++i) {
        if (blocked_[row + static_cast<std::size_t>(i)]) nearest_[static_cast<std::size_t>(i)] = j;
        const int t = nearest_[static_cast<std::size_t>(i)];
        if (t == kNone) continue;
        const double gap = t == j ? 0.0 : std::abs(j - t) - 0.5;
        if (gap * gap < radius2_) sites_.push_back({i, gap * gap});
      }
      if (sites_.empty()) continue;
      buildEnvelope();
      markRow(row, out);
    }
  }

 private:
  static constexpr int kNone = std::numeric_limits<int>::min();
  struct Site {
    int k;
    double g;  // squared vertical gap of column k
  };

  /// The lower envelope of (q - k)^2 + g over sites_ (ascending k): hull_ holds the sites that
  /// appear on it, bound_[m] where hull_[m] takes over.
  void buildEnvelope() {
    hull_.clear();
    bound_.clear();
    for (const Site& s : sites_) {
      double z = -std::numeric_limits<double>::infinity();
      while (!hull_.empty()) {
        const Site& p = hull_.back();
        z = ((s.g + double(s.k) * s.k) - (p.g + double(p.k) * p.k)) / (2.0 * (s.k - p.k));
        if (z > bound_.back()) break;
        hull_.pop_back();
        bound_.pop_back();
        z = -std::numeric_limits<double>::infinity();
      }
      hull_.push_back(s);
      bound_.push_back(z);
    }
  }

  /// Marks the centres of the row within the radius of a swept blocked square.
  void markRow(std::size_t row, std::vector<std::uint8_t>& out) const {
    std::size_t m = 0;
    auto envelope = [&](double q) {  // q ascending between calls
      while (m + 1 < hull_.size() && bound_[m + 1] < q) ++m;
      const double dq = q - hull_[m].k;
      return dq * dq + hull_[m].g;
    };
    std::size_t s = 0;  // next site at or after column i
    double left = envelope(-0.5);
    for (int i = 0; i < w_; ++i) {
      const double right = envelope(i + 0.5);
      double d2 = std::min(left, right);
      while (s < sites_.size() && sites_[s].k < i) ++s;
      if (s < sites_.size() && sites_[s].k == i) d2 = std::min(d2, sites_[s].g);
      if (d2 < radius2_ * (1.0 + 1e-12) && std::sqrt(d2) < radius_)
        out[row + static_cast<std::size_t>(i)] = 1;
      left = right;
    }
  }

  std::span<const std::uint8_t> blocked_;
  int w_, h_;
  double radius_, radius2_;
  std::vector<int> nearest_;  // per column: nearest blocked row swept so far
  std::vector<Site> sites_, hull_;
  std::vector<double> bound_;
};

}  // namespace

std::vector<std::uint8_t> cellsNearBlocked(std::span<const std::uint8_t> blocked, int width,
                                           int height, double radius) {
  std::vector<std::uint8_t> out(blocked.begin(), blocked.end());
  for (auto& v : out) v = v ? 1 : 0;
  if (!(radius > 0.0) || width <= 0 || height <= 0) return out;
  HalfPlaneSweep sweep(blocked, width, height, radius);
  sweep.run(true, out);
  sweep.run(false, out);
  return out;
}

}  // namespace hybridnav::world
