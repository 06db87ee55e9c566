#include "hybridnav/world/distance_transform.hpp"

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

}  // namespace hybridnav::world
