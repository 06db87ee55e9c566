// Scenario sets of the planning benchmark (MovingAI, BARN) and the path checks they use.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <utility>

#include "hybridnav/bench/plan_benchmark.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/planning/limits.hpp"
#include "hybridnav/world/barn.hpp"
#include "hybridnav/world/map_io.hpp"

namespace hybridnav::bench {
namespace {

using core::InputError;
using world::OccupancyGrid;
using world::Vec2;

/// Overlaps shallower than this (cells) are round-off, not collisions.
constexpr double kGridEps = 1e-9;

/// Penetration a swept path may have before it counts as a collision (m): the sweep stops at
/// clearance <= kSweepTolerance of a disc kPenetration + kSweepTolerance smaller than the robot,
/// so a path that only touches an obstacle passes.
constexpr double kPenetration = 1e-6;
constexpr double kSweepTolerance = 1e-6;

/// The smallest disc a CollisionWorld footprint may be (m); stands in for a point robot.
constexpr double kMinFootprint = 1e-6;

bool allFinite(const std::vector<world::Pose2D>& path) {
  return std::all_of(path.begin(), path.end(),
                     [](const world::Pose2D& p) { return world::isFinite(p); });
}

/// True when the segment a-b (cell units) meets the open interior of no blocked cell.
bool segmentClear(const OccupancyGrid& g, Vec2 a, Vec2 b) {
  const auto blocked = [&](long i, long j) {
    return !g.inBounds(static_cast<int>(i), static_cast<int>(j)) ||
           g.at(static_cast<int>(i), static_cast<int>(j)) != world::CellState::Free;
  };
  const double min_x = std::min(a.x, b.x), max_x = std::max(a.x, b.x);
  const long first = static_cast<long>(std::floor(min_x + kGridEps));
  const long last = static_cast<long>(std::ceil(max_x - kGridEps)) - 1;
  // A segment on a column boundary (vertical, x integral) only touches its neighbours.
  for (long i = first; i <= std::max(first, last); ++i) {
    if (!(min_x < i + 1 - kGridEps && max_x > i + kGridEps)) continue;
    double lo = std::min(a.y, b.y), hi = std::max(a.y, b.y);
    if (b.x != a.x) {
      const double xl = std::max(min_x, static_cast<double>(i));
      const double xr = std::min(max_x, static_cast<double>(i + 1));
      const double slope = (b.y - a.y) / (b.x - a.x);
      const double y1 = a.y + (xl - a.x) * slope, y2 = a.y + (xr - a.x) * slope;
      lo = std::min(y1, y2);
      hi = std::max(y1, y2);
    }
    const long j0 = static_cast<long>(std::floor(lo + kGridEps));
    const long j1 = static_cast<long>(std::ceil(hi - kGridEps)) - 1;
    for (long j = j0; j <= j1; ++j)
      if (blocked(i, j)) return false;
  }
  return true;
}

int parseNonNegative(std::string_view text, std::string_view field, std::string_view spec) {
  int v = -1;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v < 0)
    throw InputError(std::string(field) + ": expected a non-negative integer, got " +
                     core::quote(text) + " in " + core::quote(spec));
  return v;
}

std::string fileStem(const std::filesystem::path& p) {
  std::string s = p.filename().string();
  const auto dot = s.find('.');
  return dot == std::string::npos ? s : s.substr(0, dot);
}

}  // namespace

PathCheck pointOnGridCheck(std::shared_ptr<const OccupancyGrid> grid) {
  if (!grid) throw InputError("pointOnGridCheck: no grid given");
  return [grid = std::move(grid)](const std::vector<world::Pose2D>& path) {
    if (path.empty() || !allFinite(path)) return false;
    const double r = grid->resolution();
    const Vec2 o = grid->origin();
    std::vector<Vec2> cells;
    cells.reserve(path.size());
    for (const auto& p : path) {
      const Vec2 c{(p.x - o.x) / r, (p.y - o.y) / r};
      if (c.x < -kGridEps || c.y < -kGridEps || c.x > grid->width() + kGridEps ||
          c.y > grid->height() + kGridEps)
        return false;
      cells.push_back(c);
    }
    if (cells.size() == 1) return segmentClear(*grid, cells[0], cells[0]);
    for (std::size_t k = 0; k + 1 < cells.size(); ++k)
      if (!segmentClear(*grid, cells[k], cells[k + 1])) return false;
    return true;
  };
}

PathCheck sweptFootprintCheck(std::shared_ptr<const world::CollisionWorld> truth) {
  if (!truth) throw InputError("sweptFootprintCheck: no collision world given");
  return [truth = std::move(truth)](const std::vector<world::Pose2D>& path) {
    if (path.empty() || !allFinite(path)) return false;
    if (path.size() == 1) return !truth->collides(path[0]);
    for (std::size_t k = 0; k + 1 < path.size(); ++k)
      if (truth->sweep(path[k], path[k + 1])) return false;
    return true;
  };
}

std::shared_ptr<const world::CollisionWorld> truthWorld(const OccupancyGrid& grid,
                                                        std::vector<world::Shape> shapes,
                                                        double radius, bool shapes_only) {
  if (!(radius >= 0.0) || !std::isfinite(radius))
    throw InputError("truth world: robot radius must be >= 0 and finite, got " +
                     std::to_string(radius));
  const world::Footprint footprint{
      world::Footprint::Kind::Circle,
      std::max(radius - kPenetration - kSweepTolerance, kMinFootprint)};
  const world::CollisionConfig config{.sweep_tolerance = kSweepTolerance};
  if (!shapes_only)
    return std::make_shared<const world::CollisionWorld>(grid, std::move(shapes), footprint,
                                                         config);
  const OccupancyGrid open(grid.width(), grid.height(), grid.resolution(), grid.origin());
  return std::make_shared<const world::CollisionWorld>(open, std::move(shapes), footprint, config);
}

BucketRange parseBucketRange(std::string_view spec, std::string_view field) {
  BucketRange range;
  const auto dash = spec.find('-');
  if (spec.empty() || (dash != std::string_view::npos && spec.size() == 1))
    throw InputError(std::string(field) + ": expected A-B, A-, -B or A, got " + core::quote(spec));
  if (dash == std::string_view::npos) {
    range.min = range.max = parseNonNegative(spec, field, spec);
    return range;
  }
  const std::string_view left = spec.substr(0, dash), right = spec.substr(dash + 1);
  if (!left.empty()) range.min = parseNonNegative(left, field, spec);
  if (!right.empty()) range.max = parseNonNegative(right, field, spec);
  if (range.min && range.max && *range.min > *range.max)
    throw InputError(std::string(field) + ": empty range " + core::quote(spec));
  return range;
}

ScenarioSet loadMovingAiScenarios(const std::filesystem::path& map_file,
                                  const std::filesystem::path& scen_file,
                                  const MovingAiSelection& selection) {
  auto grid = std::make_shared<const OccupancyGrid>(world::loadMovingAiMap(map_file));
  const std::vector<world::MovingAiScenario> all = world::loadMovingAiScen(scen_file);
  std::vector<std::size_t> kept;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const auto& s = all[k];
    if (s.width != grid->width() || s.height != grid->height())
      throw InputError(scen_file.string() + ":" + std::to_string(k + 2) + ": map size " +
                       std::to_string(s.width) + " x " + std::to_string(s.height) +
                       " differs from " + map_file.string() + " (" + std::to_string(grid->width()) +
                       " x " + std::to_string(grid->height()) + ")");
    if (selection.buckets.contains(s.bucket)) kept.push_back(k);
  }
  if (selection.limit && *selection.limit == 0)
    throw InputError("movingai: the scenario limit must be at least 1");
  if (selection.limit && *selection.limit < kept.size()) {
    const std::size_t n = kept.size(), m = *selection.limit;
    std::vector<std::size_t> sample;
    sample.reserve(m);
    for (std::size_t k = 0; k < m; ++k)
      sample.push_back(selection.sampling == Sampling::Top ? kept[n - m + k] : kept[k * n / m]);
    kept = std::move(sample);
  }
  if (kept.empty()) throw InputError(scen_file.string() + ": no scenario in the selected buckets");

  ScenarioSet set;
  set.name = "movingai_" + fileStem(map_file);
  set.robot_radius = 0.0;
  set.maps.push_back({fileStem(map_file), grid, pointOnGridCheck(grid)});
  const int h = grid->height();
  for (std::size_t k : kept) {
    const auto& s = all[k];
    const Vec2 a = grid->cellCenter(s.start_x, h - 1 - s.start_y);
    const Vec2 b = grid->cellCenter(s.goal_x, h - 1 - s.goal_y);
    set.scenarios.push_back(
        {0, static_cast<int>(k), s.bucket, {a.x, a.y, 0.0}, {b.x, b.y, 0.0}, s.optimal_length});
  }
  set.description = "MovingAI " + map_file.filename().string() + " with " +
                    scen_file.filename().string() + ": " + std::to_string(set.scenarios.size()) +
                    " of " + std::to_string(all.size()) +
                    " scenarios; point robot in cell units (resolution 1, radius 0), scenario "
                    "(x, y) at the centre of cell (x, H - 1 - y); reference = optimal_length\n";
  return set;
}

ScenarioSet loadBarnScenarios(const std::filesystem::path& barn_dir, const std::vector<int>& worlds,
                              double robot_radius) {
  if (!(robot_radius > 0.0) || !(robot_radius <= planning::kMaxPlanRadius))
    throw InputError("barn: robot radius must be in (0, " +
                     std::to_string(planning::kMaxPlanRadius) + "] m, got " +
                     std::to_string(robot_radius));
  if (worlds.empty()) throw InputError("barn: no worlds selected");
  ScenarioSet set;
  set.robot_radius = robot_radius;
  for (int index : worlds) {
    const world::Scene scene = world::loadBarnScene(barn_dir, index);
    set.maps.push_back({scene.name, scene.grid,
                        sweptFootprintCheck(truthWorld(*scene.grid, scene.shapes, robot_radius,
                                                       /*shapes_only=*/true))});
    set.scenarios.push_back({set.maps.size() - 1, index, -1, scene.start, scene.goal,
                             scene.reference_length.value_or(0.0)});
  }
  set.name = worlds == parseBarnWorlds("test") ? "barn_test"
             : worlds == parseBarnWorlds("all")
                 ? "barn_all"
                 : "barn_" + std::to_string(worlds.size()) + "_worlds";
  set.description =
      "BARN (Perille et al. 2020): " + std::to_string(worlds.size()) +
      " worlds, challenge start and goal; planners get the 0.05 m rasterised grid; paths swept "
      "against the exact cylinders and walls for a circle of radius " +
      std::to_string(robot_radius) + " m; reference = the world's L\n";
  return set;
}

}  // namespace hybridnav::bench
