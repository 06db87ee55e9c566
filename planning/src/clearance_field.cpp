#include "clearance_field.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

namespace hybridnav::planning::detail {
namespace {

constexpr double kHalfDiagonal = 0.70710678118654752440;  // half the diagonal of a unit square

}  // namespace

ClearanceField::ClearanceField(const world::OccupancyGrid& grid, bool unknown_is_free,
                               double max_distance)
    : unknown_is_free_(unknown_is_free),
      max_distance_(max_distance),
      width_(grid.width()),
      height_(grid.height()),
      resolution_(grid.resolution()),
      origin_(grid.origin()),
      distance_(grid, mapping::DistanceMapConfig{.unknown_is_occupied = !unknown_is_free,
                                                 .max_distance = max_distance}) {
  blocked_.resize(grid.cells().size());
  for (std::size_t k = 0; k < blocked_.size(); ++k) blocked_[k] = isBlocked(grid.cells()[k]);
}

bool ClearanceField::sameGeometry(const world::OccupancyGrid& grid) const {
  return grid.width() == width_ && grid.height() == height_ && grid.resolution() == resolution_ &&
         grid.origin() == origin_;
}

void ClearanceField::update(const world::OccupancyGrid& grid) {
  for (std::size_t k = 0; k < blocked_.size(); ++k) blocked_[k] = isBlocked(grid.cells()[k]);
  distance_.update(grid);
}

bool ClearanceField::inBounds(world::Vec2 p) const {
  const double gx = (p.x - origin_.x) / resolution_, gy = (p.y - origin_.y) / resolution_;
  return gx >= 0.0 && gy >= 0.0 && gx < width_ && gy < height_;
}

double ClearanceField::lowerBound(world::Vec2 p) const {
  if (!inBounds(p)) return 0.0;
  const int i = std::min(static_cast<int>((p.x - origin_.x) / resolution_), width_ - 1);
  const int j = std::min(static_cast<int>((p.y - origin_.y) / resolution_), height_ - 1);
  if (blocked(i, j)) return 0.0;
  // The nearest blocked centre is cellDistance away from this cell's centre; its square reaches
  // at most half a diagonal closer. Slack covers the float storage of the distances.
  const world::Vec2 c{origin_.x + (i + 0.5) * resolution_, origin_.y + (j + 0.5) * resolution_};
  const double d =
      distance_.cellDistance(i, j) - world::distance(p, c) - (kHalfDiagonal + 1e-5) * resolution_;
  return std::max(0.0, d);
}

double ClearanceField::exact(world::Vec2 p, double cap) const {
  if (!inBounds(p)) return 0.0;
  const int ci = std::min(static_cast<int>((p.x - origin_.x) / resolution_), width_ - 1);
  const int cj = std::min(static_cast<int>((p.y - origin_.y) / resolution_), height_ - 1);
  if (blocked(ci, cj)) return 0.0;
  if (lowerBound(p) >= cap) return cap;
  // Squares closer than cap have their cells within this many cells of p's cell.
  const int reach = static_cast<int>(std::ceil(cap / resolution_)) + 1;
  double best2 = cap * cap;
  const int j0 = std::max(0, cj - reach), j1 = std::min(height_ - 1, cj + reach);
  const int i0 = std::max(0, ci - reach), i1 = std::min(width_ - 1, ci + reach);
  for (int j = j0; j <= j1; ++j) {
    const double lo_y = origin_.y + j * resolution_;
    const double dy = std::max({lo_y - p.y, 0.0, p.y - (lo_y + resolution_)});
    if (dy * dy >= best2) continue;
    for (int i = i0; i <= i1; ++i) {
      if (!blocked(i, j)) continue;
      const double lo_x = origin_.x + i * resolution_;
      const double dx = std::max({lo_x - p.x, 0.0, p.x - (lo_x + resolution_)});
      best2 = std::min(best2, dx * dx + dy * dy);
    }
  }
  return std::sqrt(best2);
}

bool ClearanceField::valid(world::Vec2 p, double required) const {
  if (!inBounds(p)) return false;
  const int i = std::min(static_cast<int>((p.x - origin_.x) / resolution_), width_ - 1);
  const int j = std::min(static_cast<int>((p.y - origin_.y) / resolution_), height_ - 1);
  if (blocked(i, j)) return false;
  if (required <= 0.0 || lowerBound(p) >= required) return true;
  return exact(p, required) >= required;
}

double ClearanceField::safeStep(world::Vec2 p, double required, double min_step) const {
  if (!inBounds(p)) return -1.0;
  const int i = std::min(static_cast<int>((p.x - origin_.x) / resolution_), width_ - 1);
  const int j = std::min(static_cast<int>((p.y - origin_.y) / resolution_), height_ - 1);
  if (blocked(i, j)) return -1.0;
  const double lb = lowerBound(p);
  if (lb - required >= min_step) return lb - required;
  const double e = exact(p, required + 2.0 * resolution_);
  if (e < required) return -1.0;
  return std::max(e - required, min_step);
}

bool ClearanceField::segmentValid(world::Vec2 a, world::Vec2 b, double required, double min_step,
                                  double max_step) const {
  const double length = world::distance(a, b);
  double s = 0.0;
  while (true) {
    const world::Vec2 p = length > 0.0 ? a + (s / length) * (b - a) : a;
    const double step = safeStep(p, required, min_step);
    if (step < 0.0) return false;
    if (s >= length) return true;
    s = std::min(length, s + std::min(step, max_step));
  }
}

bool ClearanceField::mayConnect(world::Vec2 start, world::Vec2 goal, double required) const {
  if (!inBounds(start) || !inBounds(goal)) return false;
  auto cellOf = [&](world::Vec2 p) {
    return world::CellIndex{
        std::min(static_cast<int>((p.x - origin_.x) / resolution_), width_ - 1),
        std::min(static_cast<int>((p.y - origin_.y) / resolution_), height_ - 1)};
  };
  // A point of a cell is at most half a diagonal from the centre, and the nearest blocked square
  // is at least half a cell nearer than its centre: an upper bound of the cell's best clearance.
  const double cap = static_cast<double>(std::nextafter(static_cast<float>(max_distance_), 0.0f));
  auto mayHold = [&](int i, int j) {
    if (blocked(i, j)) return false;
    const double d = distance_.cellDistance(i, j);
    return d >= cap || d + (kHalfDiagonal - 0.5 + 1e-5) * resolution_ >= required;
  };
  const world::CellIndex s = cellOf(start), g = cellOf(goal);
  if (!mayHold(s.i, s.j) || !mayHold(g.i, g.j)) return false;
  std::vector<std::uint8_t> seen(blocked_.size(), 0);
  std::deque<world::CellIndex> open{s};
  seen[static_cast<std::size_t>(s.j) * width_ + s.i] = 1;
  while (!open.empty()) {
    const world::CellIndex c = open.front();
    open.pop_front();
    if (c == g) return true;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int i = c.i + di, j = c.j + dj;
        if (i < 0 || j < 0 || i >= width_ || j >= height_) continue;
        const std::size_t k = static_cast<std::size_t>(j) * width_ + i;
        if (seen[k] || !mayHold(i, j)) continue;
        seen[k] = 1;
        open.push_back({i, j});
      }
  }
  return false;
}

}  // namespace hybridnav::planning::detail
