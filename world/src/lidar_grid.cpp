#include "lidar_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace hybridnav::world::detail {
namespace {

constexpr double kNever = 1e300;              // a crossing parameter that is never reached
constexpr std::uint8_t kOutside = 255;        // padding cell: the ray has left the grid
constexpr std::uint8_t kLargestSquare = 254;  // squares are capped at this side (cells)

}  // namespace

GridRaycaster::GridRaycaster(const OccupancyGrid& grid, bool unknown_blocks)
    : width_(grid.width()),
      height_(grid.height()),
      stride_(grid.width() + 2),
      resolution_(grid.resolution()),
      inv_resolution_(1.0 / grid.resolution()),
      origin_(grid.origin()) {
  const auto padded = [&](int i, int j) {
    return static_cast<std::ptrdiff_t>(j + 1) * stride_ + static_cast<std::ptrdiff_t>(i + 1);
  };
  const std::vector<CellState>& cells = grid.cells();
  const auto blocks = [&](std::size_t k) {
    return cells[k] == CellState::Occupied || (unknown_blocks && cells[k] == CellState::Unknown);
  };
  for (int q = 0; q < 4; ++q) {
    const int si = (q & 1) ? -1 : 1, sj = (q & 2) ? -1 : 1;
    const std::ptrdiff_t di = si, dj = sj * static_cast<std::ptrdiff_t>(stride_);
    std::vector<std::uint8_t>& sq = squares_[static_cast<std::size_t>(q)];
    // The padding reads as blocking while the squares grow, so none reaches past the grid.
    sq.assign(static_cast<std::size_t>(stride_) * static_cast<std::size_t>(height_ + 2), 0);
    for (int a = 0; a < height_; ++a) {
      const int j = sj > 0 ? height_ - 1 - a : a;
      for (int b = 0; b < width_; ++b) {
        const int i = si > 0 ? width_ - 1 - b : b;
        const std::ptrdiff_t p = padded(i, j);
        const int n =
            blocks(grid.index(i, j)) ? 0 : 1 + std::min({sq[p + di], sq[p + dj], sq[p + di + dj]});
        sq[p] = static_cast<std::uint8_t>(std::min<int>(n, kLargestSquare));
      }
    }
    for (int i = -1; i <= width_; ++i) sq[padded(i, -1)] = sq[padded(i, height_)] = kOutside;
    for (int j = 0; j < height_; ++j) sq[padded(-1, j)] = sq[padded(width_, j)] = kOutside;
  }
}

GridRaycaster::Origin GridRaycaster::locate(Vec2 o) const {
  // Divide as OccupancyGrid::cellAt does, so that both agree on the cell of a boundary point.
  return {(o.x - origin_.x) / resolution_, (o.y - origin_.y) / resolution_};
}

double GridRaycaster::cast(Origin o, double dx, double dy, double limit) const {
  const double ux = o.ux, uy = o.uy;
  const double t_limit = limit * inv_resolution_;

  const double inv_dx = dx != 0.0 ? 1.0 / dx : 0.0, inv_dy = dy != 0.0 ? 1.0 / dy : 0.0;

  int i = 0, j = 0;
  double t_in = 0.0, t_out = t_limit;
  if (ux >= 0.0 && ux < width_ && uy >= 0.0 && uy < height_) {
    i = static_cast<int>(ux);  // non-negative: truncation is floor
    j = static_cast<int>(uy);
  } else {
    // From outside: clip the ray to the grid rectangle; it leaves through the padding cells.
    const auto clip = [&](double u, double d, double inv, double size) {
      if (d == 0.0) return u >= 0.0 && u < size;
      double ta = -u * inv, tb = (size - u) * inv;
      if (ta > tb) std::swap(ta, tb);
      t_in = std::max(t_in, ta);
      t_out = std::min(t_out, tb);
      return true;
    };
    if (!clip(ux, dx, inv_dx, width_) || !clip(uy, dy, inv_dy, height_) || !(t_in < t_out))
      return limit;
    i = std::clamp(static_cast<int>(std::floor(ux + t_in * dx)), 0, width_ - 1);
    j = std::clamp(static_cast<int>(std::floor(uy + t_in * dy)), 0, height_ - 1);
  }

  const bool x_up = dx >= 0.0, y_up = dy >= 0.0;
  const std::uint8_t* sq = squares_[(x_up ? 0u : 1u) | (y_up ? 0u : 2u)].data();
  const std::ptrdiff_t step_i = x_up ? 1 : -1;
  const std::ptrdiff_t step_j = y_up ? stride_ : -stride_;
  const double slope_x = std::abs(dx), slope_y = std::abs(dy);  // crossings per unit t
  const double delta_x = dx != 0.0 ? std::abs(inv_dx) : kNever;
  const double delta_y = dy != 0.0 ? std::abs(inv_dy) : kNever;
  double next_x = dx > 0.0 ? (i + 1 - ux) * inv_dx : dx < 0.0 ? (i - ux) * inv_dx : kNever;
  double next_y = dy > 0.0 ? (j + 1 - uy) * inv_dy : dy < 0.0 ? (j - uy) * inv_dy : kNever;
  double t_enter = t_in;
  std::ptrdiff_t idx = static_cast<std::ptrdiff_t>(j + 1) * stride_ + (i + 1);

  while (true) {
    const int side = sq[idx];
    if (side == 0) return t_enter * resolution_;
    if (side == 1) {
      if (next_x < next_y) {
        t_enter = next_x;
        next_x += delta_x;
        idx += step_i;
      } else {
        t_enter = next_y;
        next_y += delta_y;
        idx += step_j;
      }
    } else if (side == kOutside) {
      return limit;
    } else {
      // Leap to the cell where the ray leaves the empty square of `side` cells.
      const int extra = side - 1;
      const double exit_x = next_x + extra * delta_x, exit_y = next_y + extra * delta_y;
      if (exit_x < exit_y) {
        int rows = 0;
        if (next_y <= exit_x)
          rows = std::min(extra, static_cast<int>((exit_x - next_y) * slope_y) + 1);
        t_enter = exit_x;
        next_x = exit_x + delta_x;
        next_y += rows * delta_y;
        idx += side * step_i + rows * step_j;
      } else {
        int cols = 0;
        if (next_x < exit_y)
          cols = std::min(extra, static_cast<int>((exit_y - next_x) * slope_x) + 1);
        t_enter = exit_y;
        next_y = exit_y + delta_y;
        next_x += cols * delta_x;
        idx += side * step_j + cols * step_i;
      }
    }
    if (t_enter >= t_out) return limit;
  }
}

}  // namespace hybridnav::world::detail
