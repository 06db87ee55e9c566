// Scene generators: config validation, dispatch, rasterisation and start/goal/agent placement.
#include "hybridnav/world/generators.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "generators_internal.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/world/limits.hpp"

namespace hybridnav::world {
namespace {

std::string fieldName(std::string_view prefix, std::string_view field) {
  return std::string(prefix) + "." + std::string(field);
}

std::string show(double v) {
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

void requirePositive(double v, std::string_view prefix, std::string_view field) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw core::InputError(fieldName(prefix, field) + " must be positive and finite, got " +
                           show(v));
}

void requireNonNegative(double v, std::string_view prefix, std::string_view field) {
  if (!(v >= 0.0) || !std::isfinite(v))
    throw core::InputError(fieldName(prefix, field) + " must be finite and >= 0, got " + show(v));
}

void requireUnit(double v, std::string_view prefix, std::string_view field) {
  if (!(v >= 0.0 && v <= 1.0))
    throw core::InputError(fieldName(prefix, field) + " must be in [0, 1], got " + show(v));
}

void requireCount(int v, int lo, std::string_view prefix, std::string_view field) {
  if (v < lo)
    throw core::InputError(fieldName(prefix, field) + " must be >= " + std::to_string(lo) +
                           ", got " + std::to_string(v));
}

/// A count in [lo, hi], hi being one of the limits of limits.hpp.
void requireCount(int v, int lo, int hi, std::string_view prefix, std::string_view field) {
  requireCount(v, lo, prefix, field);
  if (v > hi)
    throw core::InputError(fieldName(prefix, field) + " must be at most " + std::to_string(hi) +
                           " (the limit), got " + std::to_string(v));
}

/// A length (m) up to kMaxRobotRadius: radii and margins that set an inflation.
void requireRadiusLimit(double v, std::string_view prefix, std::string_view field) {
  if (v > kMaxRobotRadius)
    throw core::InputError(fieldName(prefix, field) + " must be at most " + show(kMaxRobotRadius) +
                           " m (the limit), got " + show(v));
}

void requireOrdered(double lo, double hi, std::string_view prefix, std::string_view lo_field,
                    std::string_view hi_field) {
  if (lo > hi)
    throw core::InputError(fieldName(prefix, lo_field) + " (" + show(lo) + ") exceeds " +
                           fieldName(prefix, hi_field) + " (" + show(hi) + ")");
}

void requireGridSize(double width, double height, double resolution, std::string_view prefix) {
  const double cells = std::ceil(width / resolution) * std::ceil(height / resolution);
  if (!(cells <= kMaxGeneratedGridCells))
    throw core::InputError(fieldName(prefix, "resolution") + " " + show(resolution) +
                           " gives a grid of " + show(cells) + " cells, more than the limit of " +
                           show(kMaxGeneratedGridCells));
}

void requireAtLeastCell(double v, double resolution, std::string_view prefix,
                        std::string_view field) {
  if (v < resolution - 1e-12)
    throw core::InputError(fieldName(prefix, field) + " (" + show(v) +
                           " m) must be at least one cell (resolution " + show(resolution) + " m)");
}

template <class Config>
Scene generateFromDraws(const Config& config, std::string_view name, std::uint64_t seed,
                        const RobotSpec& robot, const LidarSpec& lidar,
                        OccupancyGrid (*draw)(const Config&, core::Rng&)) {
  const double radius = robot.footprint.boundingRadius();
  const int attempts = config.placement.max_attempts;
  for (std::uint64_t s : detail::attemptSeeds(seed, attempts)) {
    core::Rng rng(s);
    OccupancyGrid grid = draw(config, rng);
    if (auto placed = detail::place(grid, config.placement, radius, rng))
      return detail::assembleScene(std::string(name) + "_" + std::to_string(seed), std::move(grid),
                                   std::move(*placed), robot, lidar);
  }
  detail::throwNoDraw(name, seed, attempts);
}

}  // namespace

// ---- Validation. ----

void PlacementConfig::validate(std::string_view p) const {
  requireNonNegative(min_start_goal_distance, p, "min_start_goal_distance");
  requireNonNegative(clearance_margin, p, "clearance_margin");
  requireRadiusLimit(clearance_margin, p, "clearance_margin");
  requireCount(pedestrians, 0, kMaxAgents, p, "pedestrians");
  requireCount(patrols, 0, kMaxAgents - pedestrians, p, "patrols");
  requirePositive(agent_radius, p, "agent_radius");
  requireRadiusLimit(agent_radius, p, "agent_radius");
  requireNonNegative(pedestrian_speed, p, "pedestrian_speed");
  requireNonNegative(patrol_speed, p, "patrol_speed");
  requirePositive(min_patrol_length, p, "min_patrol_length");
  requirePositive(max_patrol_length, p, "max_patrol_length");
  requireOrdered(min_patrol_length, max_patrol_length, p, "min_patrol_length", "max_patrol_length");
  requireNonNegative(agent_keep_out, p, "agent_keep_out");
  requireCount(max_attempts, 1, kMaxGeneratorAttempts, p, "max_attempts");
}

void RandomObstaclesConfig::validate() const {
  constexpr std::string_view p = "random";
  requirePositive(width, p, "width");
  requirePositive(height, p, "height");
  requirePositive(resolution, p, "resolution");
  requireGridSize(width, height, resolution, p);
  requirePositive(wall_thickness, p, "wall_thickness");
  requireAtLeastCell(wall_thickness, resolution, p, "wall_thickness");
  if (2.0 * wall_thickness >= std::min(width, height))
    throw core::InputError("random.wall_thickness (" + show(wall_thickness) +
                           " m) leaves no free space inside the border");
  requireCount(boxes, 0, kMaxGeneratorCount, p, "boxes");
  requireCount(circles, 0, kMaxGeneratorCount, p, "circles");
  requirePositive(min_size, p, "min_size");
  requirePositive(max_size, p, "max_size");
  requireOrdered(min_size, max_size, p, "min_size", "max_size");
  placement.validate(p);
}

void MazeConfig::validate() const {
  constexpr std::string_view p = "maze";
  requireCount(cols, 1, p, "cols");
  requireCount(rows, 1, p, "rows");
  requirePositive(corridor_width, p, "corridor_width");
  requirePositive(wall_thickness, p, "wall_thickness");
  requirePositive(resolution, p, "resolution");
  requireAtLeastCell(corridor_width, resolution, p, "corridor_width");
  requireAtLeastCell(wall_thickness, resolution, p, "wall_thickness");
  requireGridSize(cols * (corridor_width + wall_thickness) + wall_thickness,
                  rows * (corridor_width + wall_thickness) + wall_thickness, resolution, p);
  requireUnit(braid, p, "braid");
  placement.validate(p);
}

void OfficeConfig::validate() const {
  constexpr std::string_view p = "office";
  requirePositive(width, p, "width");
  requirePositive(height, p, "height");
  requirePositive(resolution, p, "resolution");
  requireGridSize(width, height, resolution, p);
  requirePositive(wall_thickness, p, "wall_thickness");
  requireAtLeastCell(wall_thickness, resolution, p, "wall_thickness");
  requirePositive(corridor_width, p, "corridor_width");
  requireCount(min_rooms_per_side, 1, kMaxGeneratorCount, p, "min_rooms_per_side");
  requireCount(max_rooms_per_side, min_rooms_per_side, kMaxGeneratorCount, p, "max_rooms_per_side");
  requirePositive(min_room_width, p, "min_room_width");
  requirePositive(door_width, p, "door_width");
  requireNonNegative(door_clearance, p, "door_clearance");
  requireCount(min_furniture, 0, kMaxGeneratorCount, p, "min_furniture");
  requireCount(max_furniture, min_furniture, kMaxGeneratorCount, p, "max_furniture");
  requirePositive(min_furniture_size, p, "min_furniture_size");
  requirePositive(max_furniture_size, p, "max_furniture_size");
  requireOrdered(min_furniture_size, max_furniture_size, p, "min_furniture_size",
                 "max_furniture_size");
  requireUnit(round_table_probability, p, "round_table_probability");
  const double along = width - 2.0 * wall_thickness;
  const double needed =
      min_rooms_per_side * min_room_width + (min_rooms_per_side - 1) * wall_thickness;
  if (needed > along)
    throw core::InputError("office.min_rooms_per_side: " + std::to_string(min_rooms_per_side) +
                           " rooms of min_room_width " + show(min_room_width) + " m need " +
                           show(needed) + " m, width leaves " + show(along) + " m");
  if (door_width + 0.2 > min_room_width)
    throw core::InputError("office.door_width (" + show(door_width) +
                           " m) must be at least 0.2 m narrower than min_room_width (" +
                           show(min_room_width) + " m)");
  const double depth = 0.5 * (height - corridor_width) - 1.5 * wall_thickness;
  if (depth < door_clearance + 0.5)
    throw core::InputError("office.corridor_width (" + show(corridor_width) + " m) leaves rooms " +
                           show(depth) + " m deep in height " + show(height) +
                           " m; need door_clearance + 0.5 m");
  placement.validate(p);
}

double WarehouseConfig::width() const {
  return 2.0 * (wall_thickness + perimeter_aisle) + shelves_per_row * shelf_length +
         (shelves_per_row - 1) * cross_aisle_width;
}

double WarehouseConfig::height() const {
  return 2.0 * (wall_thickness + perimeter_aisle) + shelf_rows * shelf_depth +
         (shelf_rows - 1) * aisle_width;
}

void WarehouseConfig::validate() const {
  constexpr std::string_view p = "warehouse";
  requireCount(shelf_rows, 1, kMaxGeneratorCount, p, "shelf_rows");
  requireCount(shelves_per_row, 1, kMaxGeneratorCount, p, "shelves_per_row");
  requirePositive(shelf_length, p, "shelf_length");
  requirePositive(shelf_depth, p, "shelf_depth");
  requirePositive(aisle_width, p, "aisle_width");
  requirePositive(cross_aisle_width, p, "cross_aisle_width");
  requirePositive(perimeter_aisle, p, "perimeter_aisle");
  requirePositive(wall_thickness, p, "wall_thickness");
  requirePositive(resolution, p, "resolution");
  for (auto [v, f] : {std::pair{shelf_length, "shelf_length"},
                      {shelf_depth, "shelf_depth"},
                      {aisle_width, "aisle_width"},
                      {cross_aisle_width, "cross_aisle_width"},
                      {perimeter_aisle, "perimeter_aisle"},
                      {wall_thickness, "wall_thickness"}})
    requireAtLeastCell(v, resolution, p, f);
  requireGridSize(width(), height(), resolution, p);
  requireCount(pallets, 0, kMaxGeneratorCount, p, "pallets");
  requirePositive(min_pallet_size, p, "min_pallet_size");
  requirePositive(max_pallet_size, p, "max_pallet_size");
  requireOrdered(min_pallet_size, max_pallet_size, p, "min_pallet_size", "max_pallet_size");
  placement.validate(p);
}

void CaveConfig::validate() const {
  constexpr std::string_view p = "cave";
  requireCount(cells_x, 3, p, "cells_x");
  requireCount(cells_y, 3, p, "cells_y");
  requirePositive(cell_size, p, "cell_size");
  requirePositive(resolution, p, "resolution");
  requireAtLeastCell(cell_size, resolution, p, "cell_size");
  requireGridSize(cells_x * cell_size, cells_y * cell_size, resolution, p);
  requireUnit(fill, p, "fill");
  requireCount(smoothing_iterations, 0, kMaxSmoothingIterations, p, "smoothing_iterations");
  if (birth_threshold < 0 || birth_threshold > 9)
    throw core::InputError("cave.birth_threshold must be in [0, 9], got " +
                           std::to_string(birth_threshold));
  if (death_threshold < 0 || death_threshold > 9)
    throw core::InputError("cave.death_threshold must be in [0, 9], got " +
                           std::to_string(death_threshold));
  placement.validate(p);
}

void validate(const GeneratorConfig& config) {
  std::visit([](const auto& c) { c.validate(); }, config);
}

const PlacementConfig& placementOf(const GeneratorConfig& config) {
  return std::visit([](const auto& c) -> const PlacementConfig& { return c.placement; }, config);
}

PlacementConfig& placementOf(GeneratorConfig& config) {
  return std::visit([](auto& c) -> PlacementConfig& { return c.placement; }, config);
}

std::string generatorName(const GeneratorConfig& config) {
  struct Name {
    const char* operator()(const RandomObstaclesConfig&) const { return "random"; }
    const char* operator()(const MazeConfig&) const { return "maze"; }
    const char* operator()(const OfficeConfig&) const { return "office"; }
    const char* operator()(const WarehouseConfig&) const { return "warehouse"; }
    const char* operator()(const CaveConfig&) const { return "cave"; }
  };
  return std::visit(Name{}, config);
}

std::optional<GeneratorConfig> defaultGeneratorConfig(std::string_view name) {
  if (name == "random") return RandomObstaclesConfig{};
  if (name == "maze") return MazeConfig{};
  if (name == "office") return OfficeConfig{};
  if (name == "warehouse") return WarehouseConfig{};
  if (name == "cave") return CaveConfig{};
  return std::nullopt;
}

Scene generateScene(const GeneratorConfig& config, std::uint64_t seed, const RobotSpec& robot,
                    const LidarSpec& lidar) {
  validate(config);
  robot.validate();
  lidar.validate();
  const double r = robot.footprint.boundingRadius();
  struct Generate {
    std::uint64_t seed;
    const RobotSpec& robot;
    const LidarSpec& lidar;
    double r;
    Scene operator()(const RandomObstaclesConfig& c) const {
      return generateFromDraws(c, "random", seed, robot, lidar, &detail::drawRandomObstacles);
    }
    Scene operator()(const MazeConfig& c) const {
      detail::requirePassable(c.corridor_width, "maze.corridor_width", r, c.placement);
      return generateFromDraws(c, "maze", seed, robot, lidar, &detail::drawMaze);
    }
    Scene operator()(const OfficeConfig& c) const {
      return generateOffice(c, seed, robot, lidar).scene;
    }
    Scene operator()(const WarehouseConfig& c) const {
      detail::requirePassable(c.aisle_width, "warehouse.aisle_width", r, c.placement);
      detail::requirePassable(c.cross_aisle_width, "warehouse.cross_aisle_width", r, c.placement);
      detail::requirePassable(c.perimeter_aisle, "warehouse.perimeter_aisle", r, c.placement);
      return generateFromDraws(c, "warehouse", seed, robot, lidar, &detail::drawWarehouse);
    }
    Scene operator()(const CaveConfig& c) const {
      return generateFromDraws(c, "cave", seed, robot, lidar, &detail::drawCave);
    }
  };
  return std::visit(Generate{seed, robot, lidar, r}, config);
}

namespace detail {

// ---- Rasterisation. ----

namespace {
// First cell index whose centre is >= x (cells of size res from origin o).
int firstCentreAtOrAfter(double x, double o, double res) {
  return static_cast<int>(std::ceil((x - o) / res - 0.5));
}
}  // namespace

void fillCells(OccupancyGrid& grid, int i0, int j0, int i1, int j1, CellState state) {
  i0 = std::max(i0, 0), j0 = std::max(j0, 0);
  i1 = std::min(i1, grid.width()), j1 = std::min(j1, grid.height());
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) grid.set(i, j, state);
}

void fillRect(OccupancyGrid& grid, const Rect& rect, CellState state) {
  const double res = grid.resolution();
  const Vec2 o = grid.origin();
  fillCells(grid, firstCentreAtOrAfter(rect.min.x, o.x, res),
            firstCentreAtOrAfter(rect.min.y, o.y, res), firstCentreAtOrAfter(rect.max.x, o.x, res),
            firstCentreAtOrAfter(rect.max.y, o.y, res), state);
}

void fillDisc(OccupancyGrid& grid, Vec2 center, double radius, CellState state) {
  const CellIndex lo = grid.cellAtUnchecked(center - Vec2{radius, radius});
  const CellIndex hi = grid.cellAtUnchecked(center + Vec2{radius, radius});
  for (int j = std::max(lo.j, 0); j <= std::min(hi.j, grid.height() - 1); ++j)
    for (int i = std::max(lo.i, 0); i <= std::min(hi.i, grid.width() - 1); ++i)
      if ((grid.cellCenter(i, j) - center).squaredNorm() < radius * radius) grid.set(i, j, state);
}

void fillBox(OccupancyGrid& grid, const Box& box, CellState state) {
  const Pose2D frame{box.center.x, box.center.y, box.yaw};
  const double reach = box.half_extents.norm();
  const CellIndex lo = grid.cellAtUnchecked(box.center - Vec2{reach, reach});
  const CellIndex hi = grid.cellAtUnchecked(box.center + Vec2{reach, reach});
  for (int j = std::max(lo.j, 0); j <= std::min(hi.j, grid.height() - 1); ++j) {
    for (int i = std::max(lo.i, 0); i <= std::min(hi.i, grid.width() - 1); ++i) {
      const Vec2 local = frame.inverseTransform(grid.cellCenter(i, j));
      if (std::abs(local.x) < box.half_extents.x && std::abs(local.y) < box.half_extents.y)
        grid.set(i, j, state);
    }
  }
}

void addBorder(OccupancyGrid& grid, int cells) {
  const int w = grid.width(), h = grid.height();
  fillCells(grid, 0, 0, w, cells);
  fillCells(grid, 0, h - cells, w, h);
  fillCells(grid, 0, 0, cells, h);
  fillCells(grid, w - cells, 0, w, h);
}

int toCells(double metres, double resolution, int at_least) {
  return std::max(at_least, static_cast<int>(std::lround(metres / resolution)));
}

// ---- Placement. ----

void requirePassable(double width_m, std::string_view field, double robot_radius,
                     const PlacementConfig& placement) {
  const double needed = 2.0 * (robot_radius + placement.clearance_margin);
  if (width_m < needed)
    throw core::InputError(std::string(field) + " (" + show(width_m) +
                           " m) is too narrow for a robot of radius " + show(robot_radius) +
                           " m with clearance_margin " + show(placement.clearance_margin) +
                           " m: needs >= " + show(needed) + " m");
}

std::vector<std::uint64_t> attemptSeeds(std::uint64_t seed, int attempts) {
  core::Rng master(seed);
  std::vector<std::uint64_t> seeds(static_cast<std::size_t>(std::max(attempts, 0)));
  for (auto& s : seeds) s = master.fork();
  return seeds;
}

[[noreturn]] void throwNoDraw(std::string_view generator, std::uint64_t seed, int attempts) {
  throw core::InputError(
      std::string(generator) + ": no draw out of " + std::to_string(attempts) + " from seed " +
      std::to_string(seed) +
      " has a connected start and goal; loosen the config (fewer obstacles, wider "
      "passages, smaller min_start_goal_distance) or raise max_attempts");
}

Scene assembleScene(std::string name, OccupancyGrid grid, Placement placement,
                    const RobotSpec& robot, const LidarSpec& lidar) {
  Scene scene;
  scene.name = std::move(name);
  scene.grid = std::make_shared<const OccupancyGrid>(std::move(grid));
  scene.agents = std::move(placement.agents);
  scene.robot = robot;
  scene.lidar = lidar;
  scene.start = placement.start;
  scene.goal = placement.goal;
  return scene;
}

namespace {

constexpr int kStartTries = 16;  // starts tried per draw before the draw is rejected
constexpr int kAgentTries = 64;  // positions tried per agent

double segmentPointDistance(Vec2 a, Vec2 b, Vec2 p) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return distance(a + t * ab, p);
}

// True when every point of segment ab lies in a Free cell of `space`.
bool segmentFree(const OccupancyGrid& space, Vec2 a, Vec2 b) {
  const double step = 0.5 * space.resolution();
  const int n = static_cast<int>(std::ceil(distance(a, b) / step));
  for (int k = 0; k <= n; ++k) {
    const Vec2 p = n == 0 ? a : a + (static_cast<double>(k) / n) * (b - a);
    const std::optional<CellIndex> c = space.cellAt(p);
    if (!c || !space.isFree(c->i, c->j)) return false;
  }
  return true;
}

std::optional<std::vector<AgentSpec>> placeAgents(const OccupancyGrid& grid,
                                                  const PlacementConfig& config,
                                                  double robot_radius,
                                                  const std::vector<int>& robot_component,
                                                  int start_label, Vec2 start, Vec2 goal,
                                                  core::Rng& rng) {
  std::vector<AgentSpec> agents;
  if (config.pedestrians + config.patrols == 0) return agents;
  const double ar = config.agent_radius;
  const OccupancyGrid space = inflate(grid, ar + config.clearance_margin);
  const double keep = robot_radius + ar + config.agent_keep_out;
  const double path_keep = robot_radius + ar + config.clearance_margin;
  std::vector<Vec2> candidates;
  for (int j = 0; j < grid.height(); ++j) {
    for (int i = 0; i < grid.width(); ++i) {
      if (!space.isFree(i, j) || robot_component[grid.index(i, j)] != start_label) continue;
      const Vec2 p = grid.cellCenter(i, j);
      if (distance(p, start) >= keep && distance(p, goal) >= keep) candidates.push_back(p);
    }
  }
  if (candidates.empty()) return std::nullopt;
  auto spaced = [&](Vec2 p) {
    for (const AgentSpec& a : agents)
      if (distance(a.position, p) < 2.0 * ar + config.clearance_margin) return false;
    return true;
  };
  auto pick = [&]() -> std::optional<Vec2> {
    for (int t = 0; t < kAgentTries; ++t) {
      const Vec2 p = candidates[rng.uniformIndex(candidates.size())];
      if (spaced(p)) return p;
    }
    return std::nullopt;
  };
  for (int k = 0; k < config.pedestrians; ++k) {
    const std::optional<Vec2> p = pick();
    if (!p) return std::nullopt;
    AgentSpec a;
    a.kind = AgentKind::Pedestrian;
    a.radius = ar;
    a.position = *p;
    a.speed = config.pedestrian_speed;
    agents.push_back(std::move(a));
  }
  for (int k = 0; k < config.patrols; ++k) {
    const std::optional<Vec2> from = pick();
    if (!from) return std::nullopt;
    std::optional<Vec2> to;
    for (int t = 0; t < kAgentTries && !to; ++t) {
      const Vec2 q = candidates[rng.uniformIndex(candidates.size())];
      const double len = distance(*from, q);
      if (len < config.min_patrol_length || len > config.max_patrol_length) continue;
      if (segmentPointDistance(*from, q, start) < path_keep ||
          segmentPointDistance(*from, q, goal) < path_keep)
        continue;
      if (segmentFree(space, *from, q)) to = q;
    }
    if (!to) return std::nullopt;
    AgentSpec a;
    a.kind = AgentKind::Patrol;
    a.radius = ar;
    a.position = *from;
    a.waypoints = {*from, *to};
    a.speed = config.patrol_speed;
    agents.push_back(std::move(a));
  }
  return agents;
}

}  // namespace

std::optional<Placement> place(const OccupancyGrid& grid, const PlacementConfig& config,
                               double robot_radius, core::Rng& rng) {
  // Every draw of a generator has the same extent: a distance no two cells have fails them all.
  const double reach = std::hypot(grid.width() - 1, grid.height() - 1) * grid.resolution();
  if (config.min_start_goal_distance > reach)
    throw core::InputError("min_start_goal_distance " + show(config.min_start_goal_distance) +
                           " m exceeds " + show(reach) +
                           " m, the largest distance between two cells of the map");
  const std::vector<int> component = labelComponents(inflate(grid, robot_radius));
  const OccupancyGrid roomy = inflate(grid, robot_radius + config.clearance_margin);
  std::vector<std::size_t> candidates;
  for (std::size_t k = 0; k < roomy.cells().size(); ++k)
    if (roomy.cells()[k] == CellState::Free) candidates.push_back(k);
  if (candidates.empty()) return std::nullopt;
  const int w = grid.width();
  auto centre = [&](std::size_t k) {
    return grid.cellCenter(static_cast<int>(k % w), static_cast<int>(k / w));
  };
  const double min_d2 = config.min_start_goal_distance * config.min_start_goal_distance;
  std::vector<std::size_t> goals;
  for (int t = 0; t < kStartTries; ++t) {
    const std::size_t s = candidates[rng.uniformIndex(candidates.size())];
    const Vec2 start = centre(s);
    goals.clear();
    for (std::size_t g : candidates)
      if (component[g] == component[s] && (centre(g) - start).squaredNorm() >= min_d2)
        goals.push_back(g);
    if (goals.empty()) continue;
    const Vec2 goal = centre(goals[rng.uniformIndex(goals.size())]);
    Placement p;
    if (config.start_yaw == StartYaw::TowardGoal) {
      const double yaw = std::atan2(goal.y - start.y, goal.x - start.x);
      p.start = {start.x, start.y, wrapAngle(yaw)};
      p.goal = {goal.x, goal.y, wrapAngle(yaw)};
    } else {
      p.start = {start.x, start.y, wrapAngle(rng.uniform(-kPi, kPi))};
      p.goal = {goal.x, goal.y, wrapAngle(rng.uniform(-kPi, kPi))};
    }
    auto agents =
        placeAgents(grid, config, robot_radius, component, component[s], start, goal, rng);
    if (!agents) return std::nullopt;
    p.agents = std::move(*agents);
    return p;
  }
  return std::nullopt;
}

}  // namespace detail
}  // namespace hybridnav::world
