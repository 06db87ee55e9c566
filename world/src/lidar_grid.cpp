#include "lidar_grid.hpp"

#include <algorithm>
#include <cmath>

namespace hybridnav::world::detail {
namespace {

constexpr double kNever = 1e300;  // a crossing parameter that is never reached

}  // namespace

GridRaycaster::GridRaycaster(const OccupancyGrid& grid, bool unknown_blocks)
    : width_(grid.width()),
      height_(grid.height()),
      resolution_(grid.resolution()),
      inv_resolution_(1.0 / grid.resolution()),
      origin_(grid.origin()) {
  blocked_.resize(grid.cells().size());
  std::transform(grid.cells().begin(), grid.cells().end(), blocked_.begin(), [&](CellState s) {
    return static_cast<std::uint8_t>(s == CellState::Occupied ||
                                     (unknown_blocks && s == CellState::Unknown));
  });
}

double GridRaycaster::cast(Vec2 o, double dx, double dy, double limit) const {
  // Work in cell units: the grid is [0, W) x [0, H), t is the ray parameter in cells.
  const double ux = (o.x - origin_.x) * inv_resolution_;
  const double uy = (o.y - origin_.y) * inv_resolution_;
  const double t_limit = limit * inv_resolution_;

  // Clip the ray to the grid rectangle and to [0, t_limit].
  double t_in = 0.0, t_out = t_limit;
  const auto clip = [&](double u, double d, double size) {
    if (d == 0.0) return u >= 0.0 && u < size;
    double ta = (0.0 - u) / d, tb = (size - u) / d;
    if (ta > tb) std::swap(ta, tb);
    t_in = std::max(t_in, ta);
    t_out = std::min(t_out, tb);
    return true;
  };
  if (!clip(ux, dx, width_) || !clip(uy, dy, height_) || !(t_in < t_out)) return limit;

  const double px = ux + t_in * dx, py = uy + t_in * dy;
  int i = std::clamp(static_cast<int>(std::floor(px)), 0, width_ - 1);
  int j = std::clamp(static_cast<int>(std::floor(py)), 0, height_ - 1);

  const int step_i = dx >= 0.0 ? 1 : -1;
  const int step_j = dy >= 0.0 ? 1 : -1;
  const double delta_x = dx != 0.0 ? 1.0 / std::abs(dx) : kNever;
  const double delta_y = dy != 0.0 ? 1.0 / std::abs(dy) : kNever;
  double next_x = dx > 0.0 ? (i + 1 - ux) / dx : dx < 0.0 ? (i - ux) / dx : kNever;
  double next_y = dy > 0.0 ? (j + 1 - uy) / dy : dy < 0.0 ? (j - uy) / dy : kNever;
  double t_enter = t_in;

  while (true) {
    if (blocked_[static_cast<std::size_t>(j) * width_ + i]) return t_enter * resolution_;
    if (next_x < next_y) {
      t_enter = next_x;
      next_x += delta_x;
      i += step_i;
      if (i < 0 || i >= width_) return limit;
    } else {
      t_enter = next_y;
      next_y += delta_y;
      j += step_j;
      if (j < 0 || j >= height_) return limit;
    }
    if (t_enter >= t_out) return limit;
  }
}

}  // namespace hybridnav::world::detail
