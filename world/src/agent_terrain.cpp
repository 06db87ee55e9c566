#include "agent_terrain.hpp"

#include <map>
#include <tuple>
#include <utility>

#include "agent_geometry.hpp"
#include "hybridnav/world/distance_transform.hpp"

namespace hybridnav::world {

using agent_detail::shapeFeature;

AgentSystem::Terrain::Terrain(const OccupancyGrid& grid, const std::vector<Shape>& shapes,
                              const std::vector<AgentSpec>& agents, const AgentSystemConfig& config)
    : width(grid.width()), height(grid.height()), res(grid.resolution()), origin(grid.origin()) {
  const std::size_t n = cells();
  blocked.assign(n, 0);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) blocked[index(i, j)] = !grid.isFree(i, j);
  for (const Shape& s : shapes) blockShape(s);
  computeClearance();

  // Regions per route clearance, components of the starts, and goal candidates.
  region_of.assign(agents.size(), -1);
  label_of.assign(agents.size(), -1);
  goal_set_of.assign(agents.size(), -1);
  std::map<std::tuple<int, int, double>, int> goal_set_index;
  for (std::size_t a = 0; a < agents.size(); ++a) {
    const AgentSpec& spec = agents[a];
    if (spec.kind != AgentKind::Pedestrian) continue;
    const int region = regionFor(spec.radius + config.route_clearance);
    region_of[a] = region;
    const int label = startLabel(regions[static_cast<std::size_t>(region)], spec.position);
    label_of[a] = label;
    if (label < 0 || !spec.waypoints.empty()) continue;
    const double goal_threshold = spec.radius + config.goal_clearance;
    const auto key = std::make_tuple(region, label, goal_threshold);
    if (const auto found = goal_set_index.find(key); found != goal_set_index.end()) {
      goal_set_of[a] = found->second;
      continue;
    }
    const Region& r = regions[static_cast<std::size_t>(region)];
    std::vector<int> cells_in, fallback;
    for (int c = 0; c < static_cast<int>(n); ++c) {
      if (r.label[c] != label) continue;
      fallback.push_back(c);
      if (clearance[c] >= goal_threshold) cells_in.push_back(c);
    }
    goal_sets.push_back(cells_in.empty() ? std::move(fallback) : std::move(cells_in));
    goal_set_of[a] = static_cast<int>(goal_sets.size()) - 1;
    goal_set_index[key] = goal_set_of[a];
  }
}

void AgentSystem::Terrain::blockShape(const Shape& s) {
  const double half_diagonal = 0.5 * std::sqrt(2.0) * res;
  Vec2 centre_of_shape{}, reach{};
  if (const auto* c = std::get_if<Circle>(&s)) {
    centre_of_shape = c->center;
    reach = {c->radius, c->radius};
  } else {
    const Box& b = std::get<Box>(s);
    const double co = std::abs(std::cos(b.yaw)), si = std::abs(std::sin(b.yaw));
    centre_of_shape = b.center;
    reach = {co * b.half_extents.x + si * b.half_extents.y,
             si * b.half_extents.x + co * b.half_extents.y};
  }
  const int i0 = std::max(0, cellOf(centre_of_shape - reach) % width - 1);
  const int j0 = std::max(0, cellOf(centre_of_shape - reach) / width - 1);
  const int i1 = std::min(width - 1, cellOf(centre_of_shape + reach) % width + 1);
  const int j1 = std::min(height - 1, cellOf(centre_of_shape + reach) / width + 1);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (shapeFeature(centre(index(i, j)), s).signed_distance < half_diagonal)
        blocked[index(i, j)] = 1;
}

// Nearest blocked cell of every cell: exact squared Euclidean transform, columns then rows.
void AgentSystem::Terrain::computeClearance() {
  const std::size_t n = cells();
  constexpr double kFar = 1e18;
  std::vector<double> d1(n), f, d;
  std::vector<int> arg_j(n), arg;
  LowerEnvelope envelope;
  auto resize = [&](int m) {
    f.resize(m);
    d.resize(m);
    arg.resize(m);
  };
  resize(height);
  for (int i = 0; i < width; ++i) {
    for (int j = 0; j < height; ++j) f[j] = blocked[index(i, j)] ? 0.0 : kFar;
    envelope.compute(f, d, arg);
    for (int j = 0; j < height; ++j) d1[index(i, j)] = d[j], arg_j[index(i, j)] = arg[j];
  }
  resize(width);
  site.assign(n, -1);
  clearance.assign(n, 0.0);
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) f[i] = d1[index(i, j)];
    envelope.compute(f, d, arg);
    for (int i = 0; i < width; ++i) {
      const int c = index(i, j);
      if (d[i] < 0.5 * kFar) site[c] = index(arg[i], arg_j[index(arg[i], j)]);
      const double border = res * std::min({i + 0.5, width - i - 0.5, j + 0.5, height - j - 0.5});
      double obstacle = kInf;
      if (site[c] >= 0) {
        const double dx = std::max(0.0, std::abs(i - site[c] % width) - 0.5);
        const double dy = std::max(0.0, std::abs(j - site[c] / width) - 0.5);
        obstacle = res * std::hypot(dx, dy);
      }
      clearance[c] = std::min(border, obstacle);
    }
  }
}

int AgentSystem::Terrain::regionFor(double threshold) {
  auto it = std::find_if(regions.begin(), regions.end(),
                         [&](const Region& r) { return r.threshold == threshold; });
  if (it != regions.end()) return static_cast<int>(it - regions.begin());
  const std::size_t n = cells();
  Region r{threshold, std::vector<int>(n, -1)};
  int next_label = 0;
  for (int c = 0; c < static_cast<int>(n); ++c) {
    if (r.label[c] >= 0 || clearance[c] < threshold) continue;
    std::queue<int> open;
    open.push(c);
    r.label[c] = next_label;
    while (!open.empty()) {
      const int u = open.front();
      open.pop();
      forNeighbours(
          u, [&](int m) { return clearance[m] >= threshold; },
          [&](int m, bool) {
            if (r.label[m] < 0) {
              r.label[m] = next_label;
              open.push(m);
            }
          });
    }
    ++next_label;
  }
  regions.push_back(std::move(r));
  return static_cast<int>(regions.size()) - 1;
}

// The component of a start: the nearest region cell reachable through unblocked cells.
int AgentSystem::Terrain::startLabel(const Region& region, Vec2 position) const {
  const std::size_t n = cells();
  const int start = cellOf(position);
  int label = -1;
  {
    std::vector<std::uint8_t> seen(n, 0);
    std::queue<int> open;
    open.push(start);
    seen[start] = 1;
    while (!open.empty() && label < 0) {
      const int u = open.front();
      open.pop();
      if (region.label[u] >= 0) {
        label = region.label[u];
        break;
      }
      forNeighbours(
          u, [&](int m) { return !blocked[m]; },
          [&](int m, bool) {
            if (!seen[m]) {
              seen[m] = 1;
              open.push(m);
            }
          });
    }
  }
  return label;
}

}  // namespace hybridnav::world
