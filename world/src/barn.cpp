// BARN worlds (Perille et al., SSRR 2020) with the task and reference length of the BARN
// challenge's run.py (Daffan/the-barn-challenge).
#include "hybridnav/world/barn.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>
#include <string>
#include <type_traits>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/limits.hpp"
#include "hybridnav/world/npy.hpp"

namespace hybridnav::world {
namespace {

using K = BarnConstants;

/// Lower-left corner of the 30 x 30 BARN grid: cell centres fall on the cylinder centres.
constexpr Vec2 kGridOrigin{-4.5, 5.1};
/// Extent of the walled start area along x (m).
constexpr double kWallXMin = -4.5;
constexpr double kWallXMax = 0.0;
/// Shapes closer than this to a cell only touch it and leave it free (m).
constexpr double kTouchTolerance = 1e-9;

bool isBinaryInteger(double v) {
  return v == 0.0 || v == 1.0;
}

OccupancyGrid gridFromNpy(const NpyArray& a, const std::string& src) {
  constexpr auto n = static_cast<std::size_t>(K::kGridSize);
  if (a.ndim() != 2 || a.shape[0] != n || a.shape[1] != n)
    throw core::InputError(src + ": BARN grid must have shape (30, 30)");
  OccupancyGrid grid(K::kGridSize, K::kGridSize, K::kCellSize, kGridOrigin);
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t c = 0; c < n; ++c) {
      const double v = a.at(r, c);
      if (!isBinaryInteger(v))
        throw core::InputError(src + ": BARN grid value at (" + std::to_string(r) + ", " +
                               std::to_string(c) + ") must be 0 or 1, got " + std::to_string(v));
      if (v == 1.0) grid.set(static_cast<int>(r), static_cast<int>(c), CellState::Occupied);
    }
  }
  return grid;
}

std::vector<CellIndex> pathFromNpy(const NpyArray& a, const std::string& src) {
  if (a.ndim() != 2 || a.shape[1] != 2 || a.shape[0] == 0)
    throw core::InputError(src + ": BARN path must have shape (K, 2) with K >= 1");
  std::vector<CellIndex> path;
  path.reserve(a.shape[0]);
  for (std::size_t k = 0; k < a.shape[0]; ++k) {
    const double r = a.at(k, 0), c = a.at(k, 1);
    const auto inside = [](double v) { return v == std::floor(v) && v >= 0.0 && v < K::kGridSize; };
    if (!inside(r) || !inside(c))
      throw core::InputError(src + ": path point " + std::to_string(k) + " (" + std::to_string(r) +
                             ", " + std::to_string(c) + ") is not a cell of the 30 x 30 grid");
    path.push_back({static_cast<int>(r), static_cast<int>(c)});
  }
  return path;
}

std::vector<Box> barnWalls() {
  const double side_half_y = 0.5 * (K::kSideWallYMax - K::kSideWallYMin) + K::kCylinderRadius;
  const double side_cy = 0.5 * (K::kSideWallYMax + K::kSideWallYMin);
  const Vec2 side_half{K::kCylinderRadius, side_half_y};
  const double right_x = K::kCylinderX0 + K::kCellSize * (K::kGridSize - 1);
  return {
      Box{{K::kCylinderX0, side_cy}, side_half, 0.0},
      Box{{right_x, side_cy}, side_half, 0.0},
      Box{{0.5 * (kWallXMin + kWallXMax), K::kBackWallY},
          {0.5 * (kWallXMax - kWallXMin), K::kCylinderRadius},
          0.0},
  };
}

/// True when the shape overlaps the open square of half size h centred at p.
bool overlapsCell(const Shape& shape, Vec2 p, double h) {
  if (const auto* c = std::get_if<Circle>(&shape)) {
    const double dx = std::max(std::abs(p.x - c->center.x) - h, 0.0);
    const double dy = std::max(std::abs(p.y - c->center.y) - h, 0.0);
    return std::hypot(dx, dy) < c->radius - kTouchTolerance;
  }
  // Separating axes of two rectangles: the square's axes and the box's axes.
  const auto& b = std::get<Box>(shape);
  const Vec2 u{std::cos(b.yaw), std::sin(b.yaw)}, v{-u.y, u.x};
  const Vec2 d = p - b.center;
  const Vec2 axes[] = {{1.0, 0.0}, {0.0, 1.0}, u, v};
  for (const Vec2& a : axes) {
    const double square = h * (std::abs(a.x) + std::abs(a.y));
    const double box =
        b.half_extents.x * std::abs(a.dot(u)) + b.half_extents.y * std::abs(a.dot(v));
    if (std::abs(d.dot(a)) >= square + box - kTouchTolerance) return false;
  }
  return true;
}

/// Half extents of the shape's axis-aligned bounding box (m).
Vec2 boundingHalfExtents(const Shape& shape) {
  if (const auto* c = std::get_if<Circle>(&shape)) return {c->radius, c->radius};
  const auto& b = std::get<Box>(shape);
  const double cs = std::abs(std::cos(b.yaw)), sn = std::abs(std::sin(b.yaw));
  return {b.half_extents.x * cs + b.half_extents.y * sn,
          b.half_extents.x * sn + b.half_extents.y * cs};
}

Vec2 centerOf(const Shape& shape) {
  return std::visit([](const auto& s) { return s.center; }, shape);
}

void rasterise(const Shape& shape, OccupancyGrid& grid) {
  const Vec2 c = centerOf(shape), e = boundingHalfExtents(shape);
  const CellIndex lo = grid.cellAtUnchecked(c - e), hi = grid.cellAtUnchecked(c + e);
  const double h = 0.5 * grid.resolution();
  for (int j = std::max(lo.j, 0); j <= std::min(hi.j, grid.height() - 1); ++j)
    for (int i = std::max(lo.i, 0); i <= std::min(hi.i, grid.width() - 1); ++i)
      if (overlapsCell(shape, grid.cellCenter(i, j), h)) grid.set(i, j, CellState::Occupied);
}

int cellsFor(double extent, double resolution) {
  const double cells = std::ceil(extent / resolution - 1e-9);
  if (!(cells <= kMaxGridSide))
    throw core::InputError("barn.resolution " + std::to_string(resolution) + " gives " +
                           std::to_string(cells) + " cells along a side, more than the limit of " +
                           std::to_string(kMaxGridSide));
  return static_cast<int>(cells);
}

}  // namespace

void BarnSceneConfig::validate() const {
  auto positive = [](double v, const char* field) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw core::InputError(std::string("barn.") + field + " must be positive and finite, got " +
                             std::to_string(v));
  };
  positive(resolution, "resolution");
  if (!(side_margin >= 0.0) || !std::isfinite(side_margin))
    throw core::InputError("barn.side_margin must be non-negative and finite, got " +
                           std::to_string(side_margin));
  positive(goal_margin, "goal_margin");
  robot.validate();
}

OccupancyGrid loadBarnGrid(const std::filesystem::path& npy_path) {
  return gridFromNpy(readNpy(npy_path), npy_path.string());
}

BarnWorld loadBarnWorld(const std::filesystem::path& barn_dir, int index) {
  if (index < 0)
    throw core::InputError("BARN world index must be non-negative, got " + std::to_string(index));
  const std::string n = std::to_string(index);
  const auto grid_path = barn_dir / "grid_files" / ("grid_" + n + ".npy");
  const auto path_path = barn_dir / "path_files" / ("path_" + n + ".npy");
  const NpyArray grid = readNpy(grid_path);
  return barnWorldFromArrays(grid, readNpy(path_path), index, grid_path.string(),
                             path_path.string());
}

BarnWorld barnWorldFromArrays(const NpyArray& grid, const NpyArray& path, int index,
                              const std::string& grid_source, const std::string& path_source) {
  BarnWorld w;
  w.index = index;
  w.grid = gridFromNpy(grid, grid_source);
  w.path = pathFromNpy(path, path_source);
  w.start = {K::kStartX, K::kStartY, K::kStartYaw};
  w.goal = {K::kStartX, K::kStartY + K::kGoalOffsetY, K::kStartYaw};

  w.reference_path.push_back(w.start.position());
  for (const CellIndex& c : w.path)
    w.reference_path.push_back({K::kCellSize * c.i + K::kPathX0, K::kCellSize * c.j + K::kPathY0});
  w.reference_path.push_back(w.goal.position());
  for (std::size_t k = 1; k < w.reference_path.size(); ++k)
    w.reference_length += distance(w.reference_path[k - 1], w.reference_path[k]);

  for (int r = 0; r < K::kGridSize; ++r)
    for (int c = 0; c < K::kGridSize; ++c)
      if (w.grid.isOccupied(r, c))
        w.cylinders.push_back(
            {{K::kCylinderX0 + K::kCellSize * r, K::kCylinderY0 + K::kCellSize * c},
             K::kCylinderRadius});
  w.walls = barnWalls();
  return w;
}

Scene barnScene(const BarnWorld& world, const BarnSceneConfig& config) {
  config.validate();
  Scene s;
  s.name = "barn_" + std::to_string(world.index);
  for (const Circle& c : world.cylinders) s.shapes.emplace_back(c);
  for (const Box& b : world.walls) s.shapes.emplace_back(b);

  const Vec2 origin{kWallXMin - config.side_margin, 0.0};
  const int width = cellsFor(kWallXMax - kWallXMin + 2.0 * config.side_margin, config.resolution);
  const int height = cellsFor(world.goal.y + config.goal_margin, config.resolution);
  OccupancyGrid grid(width, height, config.resolution, origin);
  for (const Shape& shape : s.shapes) rasterise(shape, grid);
  s.grid = std::make_shared<const OccupancyGrid>(std::move(grid));

  s.robot = config.robot;
  s.start = world.start;
  s.goal = world.goal;
  s.goal_tolerance = K::kGoalTolerance;
  s.time_limit = K::kTimeLimit;
  s.reference_length = world.reference_length;
  return s;
}

Scene loadBarnScene(const std::filesystem::path& barn_dir, int index,
                    const BarnSceneConfig& config) {
  return barnScene(loadBarnWorld(barn_dir, index), config);
}

std::vector<int> parseBarnWorlds(std::string_view spec, std::string_view field) {
  std::vector<int> out;
  if (spec == "test" || spec == "train" || spec == "all") {
    for (int k = 0; k < kBarnWorlds; ++k)
      if (spec == "all" || (k % 6 == 0) == (spec == "test")) out.push_back(k);
    return out;
  }
  auto number = [&](std::string_view text) {
    int v = -1;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v < 0 ||
        v >= kBarnWorlds)
      throw core::InputError(std::string(field) + ": expected a BARN world 0-" +
                             std::to_string(kBarnWorlds - 1) + " (or test, train, all), got " +
                             core::quote(text) + " in " + core::quote(spec));
    return v;
  };
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t comma = std::min(spec.find(',', start), spec.size());
    const std::string_view item = spec.substr(start, comma - start);
    const auto dash = item.find('-');
    if (dash == std::string_view::npos) {
      out.push_back(number(item));
    } else {
      const int a = number(item.substr(0, dash)), b = number(item.substr(dash + 1));
      if (a > b) throw core::InputError(std::string(field) + ": empty range " + core::quote(item));
      for (int k = a; k <= b; ++k) out.push_back(k);
    }
    start = comma + 1;
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace hybridnav::world
