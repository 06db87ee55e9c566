#include "hybridnav/mapping/distance_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/distance_transform.hpp"

namespace hybridnav::mapping {
namespace {

constexpr double kFar = 1e20;  // "no obstacle" in the transform (finite: see LowerEnvelope)

}  // namespace

void DistanceMapConfig::validate() const {
  if (!(max_distance > 0.0) || !std::isfinite(max_distance))
    throw core::InputError("distance_map.max_distance must be positive, got " +
                           std::to_string(max_distance));
}

DistanceMap::DistanceMap(const world::OccupancyGrid& grid, DistanceMapConfig config)
    : config_(config),
      width_(grid.width()),
      height_(grid.height()),
      resolution_(grid.resolution()),
      origin_(grid.origin()) {
  config_.validate();
  obstacle_.resize(grid.cells().size());
  for (std::size_t k = 0; k < obstacle_.size(); ++k) obstacle_[k] = isObstacle(grid.cells()[k]);
  distance_.assign(obstacle_.size(), 0.0f);
  recompute(0, 0, width_ - 1, height_ - 1);
}

void DistanceMap::recompute(int i0, int j0, int i1, int j1) {
  // Obstacles up to max_distance beyond the window influence it: transform the padded window.
  const int pad = static_cast<int>(std::ceil(config_.max_distance / resolution_)) + 1;
  const int a0 = std::max(0, i0 - pad), b0 = std::max(0, j0 - pad);
  const int a1 = std::min(width_ - 1, i1 + pad), b1 = std::min(height_ - 1, j1 + pad);
  const int w = a1 - a0 + 1, h = b1 - b0 + 1;
  std::vector<double> grid(static_cast<std::size_t>(w) * h), f(std::max(w, h)), d(std::max(w, h));
  world::LowerEnvelope envelope;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      grid[static_cast<std::size_t>(j) * w + i] =
          obstacle_[static_cast<std::size_t>(j + b0) * width_ + (i + a0)] ? 0.0 : kFar;
  for (int i = 0; i < w; ++i) {  // columns
    for (int j = 0; j < h; ++j) f[j] = grid[static_cast<std::size_t>(j) * w + i];
    envelope.compute(std::span(f).first(h), std::span(d).first(h));
    for (int j = 0; j < h; ++j) grid[static_cast<std::size_t>(j) * w + i] = d[j];
  }
  for (int j = 0; j < h; ++j) {  // rows
    double* row = grid.data() + static_cast<std::size_t>(j) * w;
    envelope.compute(std::span<const double>(row, w), std::span(d).first(w));
    std::copy(d.begin(), d.begin() + w, row);
  }
  const double cap = config_.max_distance;
  for (int j = std::max(j0, 0); j <= std::min(j1, height_ - 1); ++j)
    for (int i = std::max(i0, 0); i <= std::min(i1, width_ - 1); ++i) {
      const double dist =
          std::sqrt(grid[static_cast<std::size_t>(j - b0) * w + (i - a0)]) * resolution_;
      distance_[static_cast<std::size_t>(j) * width_ + i] = static_cast<float>(std::min(dist, cap));
    }
}

std::size_t DistanceMap::update(const world::OccupancyGrid& grid) {
  return update(grid, 0, 0, width_ - 1, height_ - 1);
}

std::size_t DistanceMap::update(const world::OccupancyGrid& grid, int ci0, int cj0, int ci1,
                                int cj1) {
  if (grid.width() != width_ || grid.height() != height_)
    throw core::InputError("DistanceMap::update: grid size changed from " + std::to_string(width_) +
                           " x " + std::to_string(height_) + " to " + std::to_string(grid.width()) +
                           " x " + std::to_string(grid.height()));
  int i0 = width_, j0 = height_, i1 = -1, j1 = -1;
  std::size_t changed = 0;
  for (int j = std::max(0, cj0); j <= std::min(height_ - 1, cj1); ++j)
    for (int i = std::max(0, ci0); i <= std::min(width_ - 1, ci1); ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * width_ + i;
      const std::uint8_t o = isObstacle(grid.cells()[k]);
      if (o == obstacle_[k]) continue;
      obstacle_[k] = o;
      ++changed;
      i0 = std::min(i0, i);
      j0 = std::min(j0, j);
      i1 = std::max(i1, i);
      j1 = std::max(j1, j);
    }
  if (changed == 0) return 0;
  // Cells within max_distance of a changed cell may change.
  const int reach = static_cast<int>(std::ceil(config_.max_distance / resolution_)) + 1;
  recompute(i0 - reach, j0 - reach, i1 + reach, j1 + reach);
  return changed;
}

double DistanceMap::clearance(world::Vec2 p) const {
  if (width_ == 0) return 0.0;
  const double gx = (p.x - origin_.x) / resolution_ - 0.5;
  const double gy = (p.y - origin_.y) / resolution_ - 0.5;
  if (gx < -0.5 || gy < -0.5 || gx > width_ - 0.5 || gy > height_ - 0.5) return 0.0;
  const int ci = static_cast<int>(std::floor(gx + 0.5)),
            cj = static_cast<int>(std::floor(gy + 0.5));
  if (obstacle_[static_cast<std::size_t>(std::clamp(cj, 0, height_ - 1)) * width_ +
                static_cast<std::size_t>(std::clamp(ci, 0, width_ - 1))])
    return 0.0;
  const int i = std::clamp(static_cast<int>(std::floor(gx)), 0, std::max(0, width_ - 2));
  const int j = std::clamp(static_cast<int>(std::floor(gy)), 0, std::max(0, height_ - 2));
  const double fx = std::clamp(gx - i, 0.0, 1.0), fy = std::clamp(gy - j, 0.0, 1.0);
  const int i2 = std::min(i + 1, width_ - 1), j2 = std::min(j + 1, height_ - 1);
  const double d = (1 - fx) * (1 - fy) * cellDistance(i, j) + fx * (1 - fy) * cellDistance(i2, j) +
                   (1 - fx) * fy * cellDistance(i, j2) + fx * fy * cellDistance(i2, j2);
  return std::max(0.0, d - 0.5 * resolution_);
}

}  // namespace hybridnav::mapping
