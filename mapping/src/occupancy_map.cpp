#include "hybridnav/mapping/occupancy_map.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bt_format.hpp"
#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"

namespace hybridnav::mapping {
namespace {

using world::CellState;

void requireProbability(double p, const char* field) {
  if (!(p > 0.0 && p < 1.0))
    throw core::InputError(std::string("mapping.") + field + " must be in (0, 1), got " +
                           std::to_string(p));
}

}  // namespace

void OccupancyMapConfig::validate() const {
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw core::InputError("mapping.resolution must be positive, got " +
                           std::to_string(resolution));
  requireProbability(prob_hit, "prob_hit");
  requireProbability(prob_miss, "prob_miss");
  requireProbability(clamp_min, "clamp_min");
  requireProbability(clamp_max, "clamp_max");
  requireProbability(occupied_threshold, "occupied_threshold");
  if (prob_hit <= 0.5 || prob_miss >= 0.5)
    throw core::InputError("mapping: prob_hit must exceed 0.5 and prob_miss be below 0.5");
}

struct OccupancyMap::Impl {
  octomap::OcTree tree;
  world::OccupancyGrid window;   // the cells the belief is projected onto; its states = cache
  octomap::key_type key_x0 = 0;  // key of window cell column 0
  octomap::key_type key_y0 = 0;  // key of window cell row 0
  octomap::key_type key_z = 0;   // the one z slab
  double z = 0.0;
  std::optional<CellBox> dirty;  // cells changed since the last takeChanges()

  explicit Impl(double resolution) : tree(resolution) {}

  void attach(const world::OccupancyGrid& extent) {
    window = world::OccupancyGrid(extent.width(), extent.height(), extent.resolution(),
                                  extent.origin(), CellState::Unknown);
    const world::Vec2 c0 = window.cellCenter(0, 0);
    key_x0 = tree.coordToKey(c0.x);
    key_y0 = tree.coordToKey(c0.y);
    z = 0.5 * tree.getResolution();
    key_z = tree.coordToKey(z);
  }

  octomap::OcTreeKey key(int i, int j) const {
    return octomap::OcTreeKey(static_cast<octomap::key_type>(key_x0 + i),
                              static_cast<octomap::key_type>(key_y0 + j), key_z);
  }
  bool cellOf(const octomap::OcTreeKey& k, int& i, int& j) const {
    i = static_cast<int>(k[0]) - static_cast<int>(key_x0);
    j = static_cast<int>(k[1]) - static_cast<int>(key_y0);
    return window.inBounds(i, j);
  }
  CellState stateOf(const octomap::OcTreeNode* node) const {
    if (!node) return CellState::Unknown;
    return tree.isNodeOccupied(node) ? CellState::Occupied : CellState::Free;
  }
  /// Sets every window cell to the state of the leaf holding it in the slab: O(leaves + cells).
  void projectLeaves() {
    const int depth = static_cast<int>(tree.getTreeDepth());
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      const int span = 1 << (depth - static_cast<int>(it.getDepth()));
      const octomap::OcTreeKey base = it.getIndexKey();
      if (key_z < base[2] || key_z >= base[2] + span) continue;
      const CellState s = tree.isNodeOccupied(*it) ? CellState::Occupied : CellState::Free;
      const int i0 = std::max(0, static_cast<int>(base[0]) - static_cast<int>(key_x0));
      const int j0 = std::max(0, static_cast<int>(base[1]) - static_cast<int>(key_y0));
      const int i1 = std::min(window.width(), static_cast<int>(base[0]) + span - int(key_x0));
      const int j1 = std::min(window.height(), static_cast<int>(base[1]) + span - int(key_y0));
      for (int j = j0; j < j1; ++j)
        for (int i = i0; i < i1; ++i) window.set(i, j, s);
    }
  }
};

OccupancyMap::OccupancyMap(const world::OccupancyGrid& extent, OccupancyMapConfig config) {
  config.resolution = extent.resolution();
  config.validate();
  impl_ = std::make_unique<Impl>(config.resolution);
  octomap::OcTree& t = impl_->tree;
  t.setProbHit(config.prob_hit);
  t.setProbMiss(config.prob_miss);
  t.setClampingThresMin(config.clamp_min);
  t.setClampingThresMax(config.clamp_max);
  t.setOccupancyThres(config.occupied_threshold);
  impl_->attach(extent);
}

OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;
OccupancyMap::OccupancyMap(const OccupancyMap& other)
    : impl_(std::make_unique<Impl>(*other.impl_)), version_(other.version_) {}
OccupancyMap& OccupancyMap::operator=(const OccupancyMap& other) {
  if (this != &other) {
    impl_ = std::make_unique<Impl>(*other.impl_);
    version_ = other.version_;
  }
  return *this;
}

OccupancyMap OccupancyMap::fromGrid(const world::OccupancyGrid& grid) {
  OccupancyMap map(grid);
  Impl& m = *map.impl_;
  const float occupied = m.tree.getClampingThresMaxLog();
  const float free = m.tree.getClampingThresMinLog();
  for (int j = 0; j < grid.height(); ++j)
    for (int i = 0; i < grid.width(); ++i) {
      const CellState s = grid.at(i, j);
      if (s == CellState::Unknown) continue;
      m.tree.setNodeValue(m.key(i, j), s == CellState::Occupied ? occupied : free, true);
      m.window.set(i, j, s);
    }
  m.tree.updateInnerOccupancy();
  return map;
}

void OccupancyMap::insertScan(const world::Pose2D& robot_pose, const world::LidarSpec& spec,
                              std::span<const float> ranges) {
  Impl& m = *impl_;
  const world::Vec2 o = robot_pose.transform(spec.mount.position());
  const double heading = robot_pose.theta + spec.mount.theta;
  const octomap::point3d origin(static_cast<float>(o.x), static_cast<float>(o.y),
                                static_cast<float>(m.z));
  octomap::KeySet free_keys, occupied_keys;
  octomap::KeyRay ray;
  const std::size_t n = std::min<std::size_t>(ranges.size(), static_cast<std::size_t>(spec.beams));
  for (std::size_t k = 0; k < n; ++k) {
    const double r = ranges[k];
    if (!(r > 0.0) || !std::isfinite(r)) continue;  // a damaged beam says nothing
    const bool hit = r < spec.max_range - 1e-6;
    const double a = heading + spec.beamAngle(static_cast<int>(k));
    // A return lies on the obstacle's surface, often exactly on a voxel boundary: nudge a
    // hit a quarter voxel inward so it marks the obstacle's voxel, not the free one before it.
    const double reach = hit ? r + 0.25 * m.tree.getResolution() : std::min(r, spec.max_range);
    const octomap::point3d end(static_cast<float>(o.x + reach * std::cos(a)),
                               static_cast<float>(o.y + reach * std::sin(a)),
                               static_cast<float>(m.z));
    if (m.tree.computeRayKeys(origin, end, ray)) free_keys.insert(ray.begin(), ray.end());
    octomap::OcTreeKey end_key;
    if (!m.tree.coordToKeyChecked(end, end_key)) continue;
    if (hit)
      occupied_keys.insert(end_key);
    else
      free_keys.insert(end_key);
  }
  bool changed = false;
  auto apply = [&](const octomap::OcTreeKey& key, bool occupied) {
    octomap::OcTreeNode* node = m.tree.updateNode(key, occupied, false);
    int i = 0, j = 0;
    if (!m.cellOf(key, i, j)) return;
    const CellState s = m.stateOf(node);
    if (m.window.at(i, j) != s) {
      m.window.set(i, j, s);
      changed = true;
      m.dirty = m.dirty ? CellBox{std::min(m.dirty->i0, i), std::min(m.dirty->j0, j),
                                  std::max(m.dirty->i1, i), std::max(m.dirty->j1, j)}
                        : CellBox{i, j, i, j};
    }
  };
  for (const auto& key : free_keys)
    if (!occupied_keys.count(key)) apply(key, false);
  for (const auto& key : occupied_keys) apply(key, true);
  if (changed) ++version_;
}

CellState OccupancyMap::state(world::Vec2 p) const {
  const Impl& m = *impl_;
  if (const auto c = m.window.cellAt(p)) return m.window.at(*c);
  octomap::OcTreeKey key;
  if (!m.tree.coordToKeyChecked(octomap::point3d(static_cast<float>(p.x), static_cast<float>(p.y),
                                                 static_cast<float>(m.z)),
                                key))
    return CellState::Unknown;
  return m.stateOf(m.tree.search(key));
}

world::OccupancyGrid OccupancyMap::toGrid() const {
  return impl_->window;
}
const world::OccupancyGrid& OccupancyMap::grid() const {
  return impl_->window;
}
std::optional<CellBox> OccupancyMap::takeChanges() {
  return std::exchange(impl_->dirty, std::nullopt);
}
world::CellCounts OccupancyMap::counts() const {
  return impl_->window.counts();
}
double OccupancyMap::resolution() const {
  return impl_->tree.getResolution();
}
std::size_t OccupancyMap::leafCount() const {
  return impl_->tree.getNumLeafNodes();
}

void OccupancyMap::save(const std::filesystem::path& path) const {
  std::ostringstream out(std::ios::binary);
  if (!impl_->tree.writeBinaryConst(out))
    throw core::InputError(path.string() + ": cannot serialise the OcTree");
  core::writeFileAtomic(path, out.str());
}

OccupancyMap OccupancyMap::load(const std::filesystem::path& path) {
  return fromBinary(core::readFile(path), path.string());
}

OccupancyMap OccupancyMap::fromBinary(std::string_view bytes, const std::string& source) {
  const bt::Checked checked = bt::check(bytes, source);
  // The checked node stream goes straight to the node reader (readBinary would parse the
  // header again and print progress on stderr).
  octomap::OcTree tree(checked.resolution);
  if (checked.nodes > 0) {
    std::istringstream in(std::string(checked.data), std::ios::binary);
    tree.readBinaryData(in);
  }
  if (tree.size() != checked.nodes)
    throw core::InputError(source + ": OctoMap read " + std::to_string(tree.size()) +
                           " nodes of the checked " + std::to_string(checked.nodes));
  // The window: the tree's bounding box in the slab's plane, on the voxel lattice.
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  const double res = tree.getResolution();
  const double w = std::max(1.0, std::round((x1 - x0) / res));
  const double h = std::max(1.0, std::round((y1 - y0) / res));
  if (w * h > static_cast<double>(kMaxWindowCells))
    throw core::InputError(source + ": the tree's extent is " + std::to_string(std::lround(w)) +
                           " x " + std::to_string(std::lround(h)) + " voxels, more than the " +
                           std::to_string(kMaxWindowCells) + " cells a map window may have");
  OccupancyMap map;
  map.impl_ = std::make_unique<Impl>(res);
  map.impl_->tree.swapContent(tree);
  map.impl_->attach(world::OccupancyGrid(static_cast<int>(w), static_cast<int>(h), res, {x0, y0}));
  map.impl_->projectLeaves();
  return map;
}

}  // namespace hybridnav::mapping
