// Office generator: a corridor along x, rooms on both sides with doors, furniture in rooms.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "generators_internal.hpp"
#include "hybridnav/core/error.hpp"

namespace hybridnav::world {
namespace {

struct OfficeDraw {
  OccupancyGrid grid;
  Rect corridor;
  std::vector<OfficeRoom> rooms;
  std::vector<Vec2> door_inside;  // a point in each room's furniture-free zone
};

bool overlaps(const Rect& a, const Rect& b) {
  return a.min.x < b.max.x && b.min.x < a.max.x && a.min.y < b.max.y && b.min.y < a.max.y;
}

// Splits `total` cells into n widths >= min_width, the surplus shared by random weights.
std::vector<int> splitWidths(int total, int n, int min_width, core::Rng& rng) {
  std::vector<double> weight(static_cast<std::size_t>(n));
  double sum = 0.0;
  for (double& u : weight) sum += (u = rng.uniform(0.5, 1.5));
  const int surplus = total - n * min_width;
  std::vector<int> widths(static_cast<std::size_t>(n), min_width);
  int given = 0;
  for (int k = 0; k + 1 < n; ++k) {
    const int extra = static_cast<int>(std::floor(surplus * weight[k] / sum));
    widths[k] += extra;
    given += extra;
  }
  widths.back() += surplus - given;
  return widths;
}

void furnish(OccupancyGrid& grid, const OfficeConfig& config, const Rect& room,
             const Rect& keep_out, core::Rng& rng) {
  constexpr int kTries = 20;
  const double room_w = room.max.x - room.min.x, room_h = room.max.y - room.min.y;
  const int pieces = rng.uniformInt(config.min_furniture, config.max_furniture);
  for (int k = 0; k < pieces; ++k) {
    const bool round = rng.bernoulli(config.round_table_probability);
    for (int t = 0; t < kTries; ++t) {
      const double sx =
          std::min(rng.uniform(config.min_furniture_size, config.max_furniture_size), room_w);
      const double sy =
          round
              ? sx
              : std::min(rng.uniform(config.min_furniture_size, config.max_furniture_size), room_h);
      const Vec2 c{rng.uniform(room.min.x + 0.5 * sx, room.max.x - 0.5 * sx),
                   rng.uniform(room.min.y + 0.5 * sy, room.max.y - 0.5 * sy)};
      const Rect bounds{c - 0.5 * Vec2{sx, sy}, c + 0.5 * Vec2{sx, sy}};
      if (overlaps(bounds, keep_out)) continue;
      if (round)
        detail::fillDisc(grid, c, 0.5 * sx);
      else
        detail::fillRect(grid, bounds);
      break;
    }
  }
}

OfficeDraw drawOffice(const OfficeConfig& config, core::Rng& rng) {
  using detail::fillCells;
  using detail::toCells;
  const double res = config.resolution;
  const int w = toCells(config.width, res), h = toCells(config.height, res);
  const int t = toCells(config.wall_thickness, res);
  const int cw = toCells(config.corridor_width, res);
  const int min_room = toCells(config.min_room_width, res);
  const int door = toCells(config.door_width, res);
  const int jamb = toCells(0.1, res);
  const int clear = toCells(config.door_clearance, res, 0);
  auto metres = [res](int i, int j) { return Vec2{i * res, j * res}; };

  OfficeDraw d{OccupancyGrid(w, h, res), {}, {}, {}};
  OccupancyGrid& g = d.grid;
  detail::addBorder(g, t);
  const int c0 = (h - cw) / 2, c1 = c0 + cw;  // corridor rows [c0, c1)
  fillCells(g, 0, c0 - t, w, c0);
  fillCells(g, 0, c1, w, c1 + t);
  d.corridor = {metres(t, c0), metres(w - t, c1)};

  struct Side {
    int j0, j1;        // room rows [j0, j1)
    int wall0, wall1;  // corridor-side wall rows
    bool below;
  };
  const Side sides[2] = {{t, c0 - t, c0 - t, c0, true}, {c1 + t, h - t, c1, c1 + t, false}};
  const int along = w - 2 * t;
  for (const Side& side : sides) {
    const int fit = std::max(1, (along + t) / (min_room + t));
    const int n = rng.uniformInt(std::min(config.min_rooms_per_side, fit),
                                 std::min(config.max_rooms_per_side, fit));
    const std::vector<int> widths = splitWidths(along - (n - 1) * t, n, min_room, rng);
    int x = t;
    for (int k = 0; k < n; ++k) {
      const int x1 = x + widths[k];
      if (k + 1 < n) fillCells(g, x1, side.j0, x1 + t, side.j1);
      const int d_lo = x + jamb, d_hi = std::max(d_lo, x1 - jamb - door);
      const int d0 = rng.uniformInt(d_lo, d_hi);
      fillCells(g, d0, side.wall0, d0 + door, side.wall1, CellState::Free);
      const int k0 = side.below ? side.j1 - clear : side.j0;
      const int k1 = side.below ? side.j1 : side.j0 + clear;
      const Rect keep_out{metres(d0 - clear, k0), metres(d0 + door + clear, k1)};
      const Rect interior{metres(x, side.j0), metres(x1, side.j1)};
      furnish(g, config, interior, keep_out, rng);
      d.rooms.push_back({interior, {metres(d0, side.wall0), metres(d0 + door, side.wall1)}});
      const int inside_j =
          side.below ? side.j1 - std::max(1, clear / 2) - 1 : side.j0 + std::max(1, clear / 2);
      d.door_inside.push_back(g.cellCenter(d0 + door / 2, inside_j));
      x = x1 + t;
    }
  }
  return d;
}

// Every door zone lies in the corridor's component of the robot's free space.
bool roomsReachable(const OfficeDraw& d, double robot_radius) {
  const OccupancyGrid space = inflate(d.grid, robot_radius);
  const std::vector<int> label = detail::labelComponents(space);
  const CellIndex hall = d.grid.cellAtUnchecked(d.corridor.center());
  const int corridor_label = label[d.grid.index(hall.i, hall.j)];
  if (corridor_label < 0) return false;
  for (Vec2 p : d.door_inside) {
    const CellIndex c = d.grid.cellAtUnchecked(p);
    if (label[d.grid.index(c.i, c.j)] != corridor_label) return false;
  }
  return true;
}

}  // namespace

OfficeScene generateOffice(const OfficeConfig& config, std::uint64_t seed, const RobotSpec& robot,
                           const LidarSpec& lidar) {
  config.validate();
  robot.validate();
  lidar.validate();
  const double r = robot.footprint.boundingRadius();
  detail::requirePassable(config.door_width, "office.door_width", r, config.placement);
  detail::requirePassable(config.corridor_width, "office.corridor_width", r, config.placement);
  const int attempts = config.placement.max_attempts;
  for (std::uint64_t s : detail::attemptSeeds(seed, attempts)) {
    core::Rng rng(s);
    OfficeDraw d = drawOffice(config, rng);
    if (!roomsReachable(d, r)) continue;
    auto placed = detail::place(d.grid, config.placement, r, rng);
    if (!placed) continue;
    OfficeScene out;
    out.scene = detail::assembleScene("office_" + std::to_string(seed), std::move(d.grid),
                                      std::move(*placed), robot, lidar);
    out.corridor = d.corridor;
    out.rooms = std::move(d.rooms);
    return out;
  }
  detail::throwNoDraw("office", seed, attempts);
}

}  // namespace hybridnav::world
