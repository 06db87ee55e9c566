// The simulated LiDAR timed against octomap::OcTree::castRay (`hybridnav sim-bench`).
#include "hybridnav/mapping/lidar_bench.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/world/lidar.hpp"

namespace hybridnav::mapping {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kBenchCells = 400;
constexpr double kBenchResolution = 0.05;
constexpr int kBenchBorderCells = 2;
constexpr int kBenchObstacles = 30;
constexpr int kMaxPoseDraws = 1000000;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

bool blocks(world::CellState s) {
  return s != world::CellState::Free;
}

std::vector<world::Pose2D> randomFreePoses(const world::OccupancyGrid& grid, int n,
                                           std::uint64_t seed) {
  core::Rng rng(seed);
  const world::Vec2 lo = grid.origin(), hi = grid.maxCorner();
  std::vector<world::Pose2D> poses;
  poses.reserve(static_cast<std::size_t>(n));
  for (int draws = 0; static_cast<int>(poses.size()) < n; ++draws) {
    if (draws > kMaxPoseDraws) throw core::InputError("sim-bench: the map has no free cell");
    const world::Pose2D p{rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y),
                          rng.uniform(-world::kPi, world::kPi)};
    const auto cell = grid.cellAt(p.position());
    if (cell && grid.at(*cell) == world::CellState::Free) poses.push_back(p);
  }
  return poses;
}

double timeOctomap(const world::OccupancyGrid& grid, const world::LidarSpec& spec,
                   const std::vector<world::Pose2D>& poses) {
  octomap::OcTree tree(grid.resolution());
  for (int j = 0; j < grid.height(); ++j)
    for (int i = 0; i < grid.width(); ++i)
      if (blocks(grid.at(i, j))) {
        const world::Vec2 c = grid.cellCenter(i, j);
        tree.updateNode(octomap::point3d(static_cast<float>(c.x), static_cast<float>(c.y), 0.0f),
                        true);
      }
  double checksum = 0.0;
  const auto start = Clock::now();
  for (const world::Pose2D& pose : poses) {
    const world::Vec2 o = pose.transform(spec.mount.position());
    const octomap::point3d origin(static_cast<float>(o.x), static_cast<float>(o.y), 0.0f);
    for (int k = 0; k < spec.beams; ++k) {
      const double a = pose.theta + spec.mount.theta + spec.beamAngle(k);
      const octomap::point3d dir(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)),
                                 0.0f);
      octomap::point3d end;
      double range = spec.max_range;
      if (tree.castRay(origin, dir, end, true, spec.max_range))
        range = std::hypot(end.x() - origin.x(), end.y() - origin.y());
      checksum += std::max(range, spec.min_range);
    }
  }
  const double seconds = secondsSince(start);
  if (!(checksum >= 0.0)) throw core::InputError("sim-bench: octomap returned a NaN range");
  return static_cast<double>(poses.size()) / seconds;
}

}  // namespace

LidarBenchResult benchLidar(const world::OccupancyGrid& grid, const world::LidarSpec& spec,
                            int scans, std::uint64_t seed, bool with_octomap) {
  if (scans < 1)
    throw core::InputError("sim-bench: scans must be >= 1, got " + std::to_string(scans));
  const std::vector<world::Pose2D> poses = randomFreePoses(grid, scans, seed);
  const world::Lidar lidar(spec, std::make_shared<const world::OccupancyGrid>(grid));

  std::vector<float> ranges(static_cast<std::size_t>(spec.beams));
  double sum = 0.0;
  const auto start = Clock::now();
  for (const world::Pose2D& pose : poses) {
    lidar.scan(pose, {}, ranges);
    for (float r : ranges) sum += r;
  }
  const double seconds = secondsSince(start);

  LidarBenchResult result;
  result.beams = spec.beams;
  result.scans_per_s = static_cast<double>(poses.size()) / seconds;
  result.mean_range_m = sum / (static_cast<double>(poses.size()) * spec.beams);
  if (with_octomap) {
    result.octomap_scans_per_s = timeOctomap(grid, spec, poses);
    result.ratio = result.scans_per_s / result.octomap_scans_per_s;
  }
  return result;
}

world::OccupancyGrid makeBenchMap(std::uint64_t seed) {
  world::OccupancyGrid grid(kBenchCells, kBenchCells, kBenchResolution);
  for (int j = 0; j < kBenchCells; ++j)
    for (int i = 0; i < kBenchCells; ++i)
      if (std::min({i, j, kBenchCells - 1 - i, kBenchCells - 1 - j}) < kBenchBorderCells)
        grid.set(i, j, world::CellState::Occupied);

  core::Rng rng(seed);
  const double size = kBenchCells * kBenchResolution;
  for (int n = 0; n < kBenchObstacles; ++n) {
    const world::Vec2 c{rng.uniform(1.0, size - 1.0), rng.uniform(1.0, size - 1.0)};
    const bool disc = rng.bernoulli(0.5);
    const double radius = rng.uniform(0.15, 0.6);
    const world::Vec2 half{rng.uniform(0.1, 0.8), rng.uniform(0.1, 0.8)};
    const double reach = disc ? radius : half.norm();
    const auto lo = grid.cellAtUnchecked({c.x - reach, c.y - reach});
    const auto hi = grid.cellAtUnchecked({c.x + reach, c.y + reach});
    for (int j = std::max(lo.j, 0); j <= std::min(hi.j, kBenchCells - 1); ++j)
      for (int i = std::max(lo.i, 0); i <= std::min(hi.i, kBenchCells - 1); ++i) {
        const world::Vec2 d = grid.cellCenter(i, j) - c;
        const bool inside = disc ? d.squaredNorm() <= radius * radius
                                 : std::abs(d.x) <= half.x && std::abs(d.y) <= half.y;
        if (inside) grid.set(i, j, world::CellState::Occupied);
      }
  }
  return grid;
}

}  // namespace hybridnav::mapping
