#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/barn.hpp"
#include "hybridnav/world/limits.hpp"
#include "hybridnav/world/map_io.hpp"
#include "loader_fixtures.hpp"
#include "test_support.hpp"

using namespace hybridnav::world;
using hybridnav::test::expectInputError;
using hybridnav::test::TempDir;

namespace {

std::filesystem::path barnDir() {
  return hybridnav::test::sharedData("barn");
}

#define SKIP_WITHOUT_BARN()                                          \
  if (!std::filesystem::exists(barnDir() / "grid_files/grid_0.npy")) \
  GTEST_SKIP() << "no shared BARN data at " << barnDir()

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Reference length of `world` from the challenge's json (start x = -2.25 variant).
std::optional<double> jsonReferenceLength(const std::string& json, int world) {
  const std::string key = "\"world\": " + std::to_string(world) + ",";
  const std::size_t at = json.find(key);
  if (at == std::string::npos) return std::nullopt;
  const std::string field = "\"path_len_m_init_m2p25\": ";
  const std::size_t f = json.find(field, at);
  if (f == std::string::npos) return std::nullopt;
  return std::strtod(json.c_str() + f + field.size(), nullptr);
}

/// Obstacle cells of `world` in barn_grids.txt ('#'), an independent dump of the grids.
int textObstacleCount(const std::string& text, int world) {
  std::istringstream in(text);
  std::string line;
  const std::string header = "world " + std::to_string(world);
  while (std::getline(in, line) && line != header) {
  }
  int n = 0;
  for (int r = 0; r < 30 && std::getline(in, line); ++r)
    n += static_cast<int>(std::count(line.begin(), line.end(), '#'));
  return n;
}

/// Distance from p to the shape, negative inside (m).
double signedDistance(const Shape& shape, Vec2 p) {
  if (const auto* c = std::get_if<Circle>(&shape)) return distance(p, c->center) - c->radius;
  const auto& b = std::get<Box>(shape);
  const Vec2 d = p - b.center;
  const double ca = std::cos(b.yaw), sa = std::sin(b.yaw);
  const double lx = std::abs(ca * d.x + sa * d.y) - b.half_extents.x;
  const double ly = std::abs(-sa * d.x + ca * d.y) - b.half_extents.y;
  if (lx > 0.0 || ly > 0.0) return std::hypot(std::max(lx, 0.0), std::max(ly, 0.0));
  return std::max(lx, ly);
}

double clearance(const std::vector<Shape>& shapes, Vec2 p) {
  double d = 1e9;
  for (const Shape& s : shapes) d = std::min(d, signedDistance(s, p));
  return d;
}

}  // namespace

TEST(Barn, ReferenceLengthsMatchChallengeJson) {
  SKIP_WITHOUT_BARN();
  const std::string json = slurp(barnDir() / "barn_reference_path_lengths.json");
  EXPECT_NEAR(loadBarnWorld(barnDir(), 0).reference_length, 13.592, 5e-4);
  for (int w = 0; w < 300; w += 7) {
    const auto expected = jsonReferenceLength(json, w);
    ASSERT_TRUE(expected.has_value()) << w;
    EXPECT_NEAR(loadBarnWorld(barnDir(), w).reference_length, *expected, 1e-3) << w;
  }
}

TEST(Barn, WorldContents) {
  SKIP_WITHOUT_BARN();
  const std::string text = slurp(barnDir() / "barn_grids.txt");
  for (int w : {0, 1, 57, 150, 299}) {
    SCOPED_TRACE(w);
    const BarnWorld b = loadBarnWorld(barnDir(), w);
    EXPECT_EQ(b.index, w);
    ASSERT_EQ(b.grid.width(), 30);
    ASSERT_EQ(b.grid.height(), 30);
    EXPECT_EQ(static_cast<int>(b.cylinders.size()), textObstacleCount(text, w));
    EXPECT_EQ(b.cylinders.size(), b.grid.counts().occupied);
    for (const Circle& c : b.cylinders) {
      EXPECT_EQ(c.radius, 0.075);
      const auto cell = b.grid.cellAt(c.center);
      ASSERT_TRUE(cell.has_value());
      EXPECT_TRUE(b.grid.isOccupied(cell->i, cell->j));
      EXPECT_NEAR(c.center.x, -4.425 + 0.15 * cell->i, 1e-12);
      EXPECT_NEAR(c.center.y, 5.175 + 0.15 * cell->j, 1e-12);
    }
    // Rows 0 and 29 are walls of cylinders along y.
    for (int c = 0; c < 30; ++c) {
      EXPECT_TRUE(b.grid.isOccupied(0, c));
      EXPECT_TRUE(b.grid.isOccupied(29, c));
    }
    ASSERT_GE(b.path.size(), 2u);
    EXPECT_EQ(b.path[0], b.path[1]);
    for (std::size_t k = 0; k < b.path.size(); ++k) {
      EXPECT_TRUE(b.grid.isFree(b.path[k].i, b.path[k].j)) << "path point " << k;
      if (k > 0) {
        EXPECT_LE(std::abs(b.path[k].i - b.path[k - 1].i), 1);
        EXPECT_LE(std::abs(b.path[k].j - b.path[k - 1].j), 1);
      }
    }
    EXPECT_EQ(b.start, (Pose2D{-2.25, 3.0, 1.57}));
    EXPECT_EQ(b.goal.position(), (Vec2{-2.25, 13.0}));
    ASSERT_EQ(b.reference_path.size(), b.path.size() + 2);
    EXPECT_EQ(b.reference_path.front(), b.start.position());
    EXPECT_EQ(b.reference_path.back(), b.goal.position());
    EXPECT_NEAR(b.reference_path[1].x, 0.15 * b.path[0].i - 4.575, 1e-12);
    EXPECT_NEAR(b.reference_path[1].y, 0.15 * b.path[0].j + 5.075, 1e-12);
    EXPECT_EQ(b.walls.size(), 3u);
  }
}

TEST(Barn, BareGridCellCentresAreCylinderCentres) {
  SKIP_WITHOUT_BARN();
  const OccupancyGrid g = loadMap(barnDir() / "grid_files/grid_0.npy");
  EXPECT_EQ(g, loadBarnWorld(barnDir(), 0).grid);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.15);
  for (int r : {0, 13, 29})
    for (int c : {0, 7, 29}) {
      EXPECT_NEAR(g.cellCenter(r, c).x, -4.425 + 0.15 * r, 1e-12);
      EXPECT_NEAR(g.cellCenter(r, c).y, 5.175 + 0.15 * c, 1e-12);
    }
}

TEST(Barn, ShapesMatchDerivedMapServerMaps) {
  SKIP_WITHOUT_BARN();
  // map_files/ were rasterised from the Gazebo worlds (cylinders and wall cylinders) at
  // 0.15 m: a cell is occupied exactly when its centre lies inside our shapes.
  for (int w : {0, 2, 42, 123, 298}) {
    SCOPED_TRACE(w);
    const OccupancyGrid m =
        loadMapServer(barnDir() / "map_files" / ("yaml_" + std::to_string(w) + ".yaml"));
    const Scene s = loadBarnScene(barnDir(), w);
    int mismatches = 0;
    for (int j = 0; j < m.height(); ++j)
      for (int i = 0; i < m.width(); ++i)
        mismatches += (clearance(s.shapes, m.cellCenter(i, j)) < 0.0) != m.isOccupied(i, j);
    EXPECT_EQ(mismatches, 0);
  }
}

TEST(Barn, SceneTaskAndRasterisedGrid) {
  SKIP_WITHOUT_BARN();
  const Scene s = loadBarnScene(barnDir(), 0);
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.name, "barn_0");
  EXPECT_EQ(s.goal_tolerance, 1.0);
  EXPECT_EQ(s.time_limit, 100.0);
  ASSERT_TRUE(s.reference_length.has_value());
  EXPECT_NEAR(*s.reference_length, 13.592, 5e-4);
  EXPECT_EQ(s.robot.footprint.kind, Footprint::Kind::Circle);
  EXPECT_EQ(s.robot.footprint.radius, 0.25);
  EXPECT_EQ(s.shapes.size(), loadBarnWorld(barnDir(), 0).cylinders.size() + 3);

  const OccupancyGrid& g = *s.grid;
  EXPECT_DOUBLE_EQ(g.resolution(), 0.05);
  EXPECT_LE(g.origin().y, 0.0);
  EXPECT_GE(g.maxCorner().y, s.goal.y + s.goal_tolerance);
  EXPECT_LE(g.origin().x, -4.5);
  EXPECT_GE(g.maxCorner().x, 0.0);
  // The robot's disc is clear at start and goal.
  for (const Pose2D& p : {s.start, s.goal})
    for (double dx = -0.25; dx <= 0.25; dx += 0.05)
      for (double dy = -0.25; dy <= 0.25; dy += 0.05) {
        const auto c = g.cellAt({p.x + dx, p.y + dy});
        ASSERT_TRUE(c.has_value());
        EXPECT_TRUE(g.isFree(c->i, c->j)) << p.x + dx << ", " << p.y + dy;
      }
  for (const Shape& shape : s.shapes) {
    const Vec2 c = std::visit([](const auto& v) { return v.center; }, shape);
    EXPECT_TRUE(g.isOccupied(g.cellAtUnchecked(c).i, g.cellAtUnchecked(c).j));
  }
  // Points of a lattice that is incommensurate with the cells: inside a shape -> occupied
  // cell; farther than a cell diagonal from every shape -> free cell.
  const double diagonal = g.resolution() * std::sqrt(2.0);
  const double step = 0.0313;
  int inside = 0, clear = 0;
  for (double x = g.origin().x + 0.5 * step; x < g.maxCorner().x; x += step) {
    for (double y = g.origin().y + 0.5 * step; y < g.maxCorner().y; y += step) {
      const Vec2 p{x, y};
      const double d = clearance(s.shapes, p);
      const CellIndex c = *g.cellAt(p);
      if (d < 0.0) {
        ++inside;
        EXPECT_TRUE(g.isOccupied(c.i, c.j)) << x << ", " << y;
      } else if (d > diagonal) {
        ++clear;
        EXPECT_TRUE(g.isFree(c.i, c.j)) << x << ", " << y;
      }
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(clear, 50000);
}

TEST(Barn, SceneGridIsBoundedBeforeItsSizeIsConverted) {
  BarnWorld world;
  world.goal = {-2.25, 10.0, 0.0};
  BarnSceneConfig config;
  config.resolution = 1e-9;
  hybridnav::test::expectInputError([&] { barnScene(world, config); },
                                    {"barn.resolution", std::to_string(kMaxGridSide)});
}

TEST(Barn, BadInputNamesTheFile) {
  SKIP_WITHOUT_BARN();
  expectInputError([] { loadBarnWorld(barnDir(), 9999); }, {"grid_9999.npy"});
  expectInputError([] { loadBarnWorld(barnDir(), -1); }, {"-1"});
  expectInputError(
      [] { barnScene(loadBarnWorld(barnDir(), 0), BarnSceneConfig{.resolution = 0.0}); },
      {"resolution"});
}

TEST(Barn, MalformedFilesAreRejected) {
  TempDir dir;
  const auto npy = [](const std::string& shape, const std::vector<std::int64_t>& values) {
    std::string header = "{'descr': '<i8', 'fortran_order': False, 'shape': " + shape + ", }";
    while ((10 + header.size() + 1) % 64 != 0) header.push_back(' ');
    header.push_back('\n');
    std::string out("\x93NUMPY\x01\x00", 8);
    out.push_back(static_cast<char>(header.size() & 0xFF));
    out.push_back(static_cast<char>(header.size() >> 8));
    out += header;
    for (std::int64_t v : values)
      for (int k = 0; k < 8; ++k)
        out.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * k)) & 0xFF));
    return out;
  };
  std::vector<std::int64_t> grid(900, 0);
  dir.write("path_files/path_0.npy", npy("(2, 2)", {5, 5, 5, 6}));
  dir.write("grid_files/grid_0.npy", npy("(30, 30)", grid));
  EXPECT_EQ(loadBarnWorld(dir.path(), 0).path.size(), 2u);

  grid[31] = 2;
  dir.write("grid_files/grid_0.npy", npy("(30, 30)", grid));
  expectInputError([&] { loadBarnWorld(dir.path(), 0); }, {"grid_0.npy", "(1, 1)", "0 or 1"});
  dir.write("grid_files/grid_0.npy", npy("(29, 30)", std::vector<std::int64_t>(870, 0)));
  expectInputError([&] { loadBarnWorld(dir.path(), 0); }, {"grid_0.npy", "(30, 30)"});
  dir.write("grid_files/grid_0.npy", npy("(30, 30)", std::vector<std::int64_t>(900, 0)));
  dir.write("path_files/path_0.npy", npy("(2, 2)", {5, 5, 30, 6}));
  expectInputError([&] { loadBarnWorld(dir.path(), 0); }, {"path_0.npy", "point 1"});
  dir.write("path_files/path_0.npy", npy("(2, 3)", {5, 5, 5, 6, 6, 6}));
  expectInputError([&] { loadBarnWorld(dir.path(), 0); }, {"path_0.npy", "(K, 2)"});
}
