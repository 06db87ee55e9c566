#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/world/generators.hpp"
#include "hybridnav/world/limits.hpp"
#include "hybridnav/world/map_io.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "test_support.hpp"
#include "world/independent_checks.hpp"

using namespace hybridnav::world;
using namespace hybridnav::test;
namespace core = hybridnav::core;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

// A fresh folder under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() / ("hybridnav_scene_io_" + name)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// A 12 x 8 MovingAI map (1 m cells) with a wall of `@` at column 6 except rows 3-4 (file rows).
fs::path writeMovingAiMap(const fs::path& file) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file);
  out << "type octile\nheight 8\nwidth 12\nmap\n";
  for (int row = 0; row < 8; ++row) {
    std::string line(12, '.');
    if (row != 3 && row != 4) line[6] = '@';
    out << line << '\n';
  }
  return file;
}

void expectSameAgents(const std::vector<AgentSpec>& a, const std::vector<AgentSpec>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].kind, b[k].kind) << k;
    EXPECT_EQ(a[k].radius, b[k].radius) << k;
    EXPECT_EQ(a[k].position, b[k].position) << k;
    EXPECT_EQ(a[k].velocity, b[k].velocity) << k;
    EXPECT_EQ(a[k].waypoints, b[k].waypoints) << k;
    EXPECT_EQ(a[k].speed, b[k].speed) << k;
  }
}

void expectSameScene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.name, b.name);
  ASSERT_TRUE(a.grid && b.grid);
  EXPECT_EQ(*a.grid, *b.grid);
  EXPECT_EQ(a.shapes, b.shapes);
  expectSameAgents(a.agents, b.agents);
  EXPECT_EQ(a.robot.footprint.kind, b.robot.footprint.kind);
  EXPECT_EQ(a.robot.footprint.boundingRadius(), b.robot.footprint.boundingRadius());
  EXPECT_EQ(a.robot.limits.v_min, b.robot.limits.v_min);
  EXPECT_EQ(a.robot.limits.v_max, b.robot.limits.v_max);
  EXPECT_EQ(a.robot.limits.w_max, b.robot.limits.w_max);
  EXPECT_EQ(a.robot.limits.a_max, b.robot.limits.a_max);
  EXPECT_EQ(a.robot.limits.alpha_max, b.robot.limits.alpha_max);
  EXPECT_EQ(a.lidar, b.lidar);
  EXPECT_EQ(a.start, b.start);
  EXPECT_EQ(a.goal, b.goal);
  EXPECT_EQ(a.goal_tolerance, b.goal_tolerance);
  EXPECT_EQ(a.time_limit, b.time_limit);
  EXPECT_EQ(a.reference_length, b.reference_length);
}

std::string errorOf(const std::string& yaml, const fs::path& origin = "scenes/bad.yaml") {
  try {
    parseScene(yaml, origin);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(SceneIo, MapSceneWithShapesAndAgentsRoundTrips) {
  TempDir dir("map_round_trip");
  const fs::path map = writeMovingAiMap(dir.path() / "maps" / "wall.map");
  Scene scene;
  scene.name = "wall \"gap\" test";
  scene.grid = std::make_shared<const OccupancyGrid>(loadMap(map));
  scene.shapes = {Circle{{2.5, 6.5}, 0.4}, Box{{9.0, 2.0}, {0.6, 0.25}, 0.3}};
  AgentSpec cv;
  cv.kind = AgentKind::ConstantVelocity;
  cv.position = {3.0, 2.0};
  cv.velocity = {0.3, -0.1};
  cv.radius = 0.3;
  AgentSpec patrol;
  patrol.kind = AgentKind::Patrol;
  patrol.waypoints = {{8.0, 1.5}, {8.0, 6.5}, {10.5, 6.5}};
  patrol.position = patrol.waypoints.front();
  patrol.speed = 0.7;
  AgentSpec walker;
  walker.kind = AgentKind::Pedestrian;
  walker.position = {1.5, 1.5};
  walker.speed = 1.3;
  scene.agents = {cv, patrol, walker};
  scene.robot.footprint.kind = Footprint::Kind::Rectangle;
  scene.robot.footprint.length = 0.55;
  scene.robot.footprint.width = 0.41;
  scene.robot.limits.v_min = -0.2;
  scene.robot.limits.v_max = 0.8;
  scene.lidar.beams = 271;
  scene.lidar.fov = 1.5 * kPi;  // 270 degrees
  scene.lidar.max_range = 12.5;
  scene.lidar.mount = {0.1, 0.0, 0.05};
  scene.start = {1.5, 4.2, 0.1};
  scene.goal = {10.5, 4.7, -2.0};
  scene.goal_tolerance = 0.45;
  scene.time_limit = 60.0;
  scene.reference_length = 9.123456789;

  const fs::path file = dir.path() / "scenes" / "wall.yaml";
  fs::create_directories(file.parent_path());
  saveScene(scene, file, MapFileSource{map});
  EXPECT_FALSE(fs::exists(hybridnav::core::temporaryPath(file)));
  EXPECT_THAT(core::readFile(file),
              HasSubstr("file: \"../maps/wall.map\""));  // relative to the file

  const LoadedScene loaded = loadSceneFile(file);
  expectSameScene(loaded.scene, scene);
  ASSERT_TRUE(std::holds_alternative<MapFileSource>(loaded.map));
  EXPECT_TRUE(fs::equivalent(std::get<MapFileSource>(loaded.map).file, map));

  // Saving the loaded scene again gives the same text.
  saveScene(loaded.scene, file, loaded.map);
  EXPECT_EQ(formatScene(loaded.scene, loaded.map, file), core::readFile(file));
  expectSameScene(loadScene(file), scene);
}

TEST(SceneIo, GeneratedSceneRoundTripsAndRegenerates) {
  TempDir dir("generated");
  OfficeConfig office;
  office.placement.pedestrians = 4;
  office.placement.patrols = 1;
  office.placement.start_yaw = StartYaw::Random;
  office.door_width = 1.1;
  RobotSpec robot;
  robot.footprint.radius = 0.25;
  const Scene scene = generateScene(office, 42, robot);
  const fs::path file = dir.path() / "office.yaml";
  saveScene(scene, file, GeneratorSource{office, 42});

  const LoadedScene loaded = loadSceneFile(file);
  expectSameScene(loaded.scene, scene);
  ASSERT_TRUE(std::holds_alternative<GeneratorSource>(loaded.map));
  const auto& source = std::get<GeneratorSource>(loaded.map);
  EXPECT_EQ(source.seed, 42u);
  EXPECT_TRUE(source.config == GeneratorConfig{office});
}

TEST(SceneIo, GeneratorBlockDrawsWhatGenerateSceneDraws) {
  const std::string yaml =
      "name: small_maze\n"
      "generator: {type: maze, seed: 3, cols: 6, rows: 5, corridor_width: 1.2, braid: 0.25,\n"
      "            min_start_goal_distance: 3, start_yaw: random}\n"
      "robot: {footprint: circle, radius: 0.3}\n"
      "lidar: {beams: 90, fov_deg: 180}\n";
  const LoadedScene a = parseScene(yaml, "a.yaml"), b = parseScene(yaml, "b.yaml");
  EXPECT_EQ(*a.scene.grid, *b.scene.grid);
  EXPECT_EQ(a.scene.start, b.scene.start);

  MazeConfig maze;
  maze.cols = 6;
  maze.rows = 5;
  maze.corridor_width = 1.2;
  maze.braid = 0.25;
  maze.placement.min_start_goal_distance = 3.0;
  maze.placement.start_yaw = StartYaw::Random;
  RobotSpec robot;
  robot.footprint.radius = 0.3;
  LidarSpec lidar;
  lidar.beams = 90;
  lidar.fov = kPi;
  const Scene direct = generateScene(maze, 3, robot, lidar);
  EXPECT_EQ(*a.scene.grid, *direct.grid);
  EXPECT_EQ(a.scene.start, direct.start);
  EXPECT_EQ(a.scene.goal, direct.goal);
  EXPECT_EQ(a.scene.lidar, direct.lidar);
  EXPECT_EQ(a.scene.name, "small_maze");
  EXPECT_EQ(a.scene.robot.footprint.radius, 0.3);
  EXPECT_TRUE(std::get<GeneratorSource>(a.map).config == GeneratorConfig{maze});
}

TEST(SceneIo, FileValuesReplaceTheGeneratorsStartGoalAndAgents) {
  const std::string yaml =
      "generator: {type: random, seed: 1, pedestrians: 3}\n"
      "start: [1.0, 1.0]\n"
      "goal: [9.0, 9.0, 1.0]\n"
      "agents: []\n"
      "shapes: [{type: circle, center: [5, 5], radius: 0.5}]\n";
  const Scene s = parseScene(yaml, "x/replaced.yaml").scene;
  EXPECT_EQ(s.name, "replaced");
  EXPECT_EQ(s.start, (Pose2D{1.0, 1.0, 0.0}));
  EXPECT_EQ(s.goal, (Pose2D{9.0, 9.0, 1.0}));
  EXPECT_TRUE(s.agents.empty());
  ASSERT_EQ(s.shapes.size(), 1u);
  EXPECT_EQ(std::get<Circle>(s.shapes[0]).radius, 0.5);
  EXPECT_EQ(parseScene("generator: {type: random, seed: 1, pedestrians: 3}\n", "y.yaml")
                .scene.agents.size(),
            3u);
}

TEST(SceneIo, LoadSceneOrMapTellsScenesFromBareMaps) {
  TempDir dir("scene_or_map");
  const fs::path map = writeMovingAiMap(dir.path() / "wall.map");
  EXPECT_TRUE(std::holds_alternative<OccupancyGrid>(loadSceneOrMap(map)));
  const fs::path scene = dir.path() / "s.yaml";
  core::writeFileAtomic(scene, "map: {file: wall.map}\nstart: [1.5, 1.5]\ngoal: [10.5, 6.5]\n");
  const auto loaded = loadSceneOrMap(scene);
  ASSERT_TRUE(std::holds_alternative<Scene>(loaded));
  EXPECT_EQ(std::get<Scene>(loaded).grid->width(), 12);
  const fs::path server = dir.path() / "server.yaml";
  core::writeFileAtomic(dir.path() / "tiny.pgm", std::string("P5\n2 1\n255\n") + '\xff' + '\x00');
  core::writeFileAtomic(server,
                        "image: tiny.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\n"
                        "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const auto bare = loadSceneOrMap(server);
  ASSERT_TRUE(std::holds_alternative<OccupancyGrid>(bare));
  EXPECT_EQ(std::get<OccupancyGrid>(bare).counts().occupied, 1u);
}

TEST(SceneIo, EveryErrorNamesTheFileAndTheField) {
  const std::string gen = "generator: {type: random, seed: 1}\n";
  const struct {
    std::string yaml;
    std::string field;
  } cases[] = {
      {gen + "robt: {radius: 0.2}\n", "'robt'"},
      {gen + "robot: {raduis: 0.2}\n", "'robot.raduis'"},
      {gen + "robot: {footprint: rectangle, length: 0.5, width: 0.4, radius: 0.2}\n",
       "'robot.radius'"},
      {gen + "robot: {footprint: rectangle, length: 0.5}\n", "'robot.width'"},
      {gen + "robot: {footprint: triangle}\n", "'robot.footprint'"},
      {gen + "robot: {radius: abc}\n", "'robot.radius'"},
      {gen + "robot: {radius: -0.2}\n", "robot.radius"},
      {gen + "robot: {v_min: 1.0, v_max: 0.5}\n", "robot.v_min"},
      {gen + "goal_tolerance: .nan\n", "'goal_tolerance'"},
      {gen + "time_limit: -5\n", "'time_limit'"},
      {gen + "reference_length: 0\n", "'reference_length'"},
      {gen + "lidar: {beams: 360.5}\n", "'lidar.beams'"},
      {gen + "lidar: {fov_deg: 400}\n", "lidar.fov"},
      {gen + "lidar: {mount: [0, 0, 0, 0]}\n", "'lidar.mount'"},
      {"name: nothing\n", "'map'"},
      {gen + "map: {file: x.map}\n", "'generator'"},
      {"map: {file: x.map, res: 1}\nstart: [1, 1]\ngoal: [2, 2]\n", "'map.res'"},
      {"map: {file: missing.map}\nstart: [1, 1]\ngoal: [2, 2]\n", "'map.file'"},
      {"generator: {type: maze}\n", "'generator.seed'"},
      {"generator: {type: maze, seed: -1}\n", "'generator.seed'"},
      {"generator: {type: forest, seed: 1}\n", "'generator.type'"},
      {"generator: {type: maze, seed: 1, corridor_widht: 1.2}\n", "'generator.corridor_widht'"},
      {"generator: {type: maze, seed: 1, braid: 2}\n", "maze.braid"},
      {"generator: {type: maze, seed: 1, cols: 2.5}\n", "'generator.cols'"},
      {"generator: {type: maze, seed: 1, start_yaw: sideways}\n", "'generator.start_yaw'"},
      {"generator: {type: office, seed: 1, door_width: 0.45}\n", "office.door_width"},
      {gen + "start: [50, 5]\n", "'start'"},
      {gen + "goal: [5, -1, 0]\n", "'goal'"},
      {gen + "start: [1, 2, 3, 4]\n", "'start'"},
      {gen + "start: [1, x]\n", "'start'"},
      {gen + "agents: [{type: pedestrian, position: [50, 5]}]\n", "'agents[0].position'"},
      {gen + "agents: [{type: patrol, waypoints: [[1, 1]]}]\n", "'agents[0].waypoints'"},
      {gen + "agents: [{type: patrol, waypoints: [[1, 1], [2, 20]]}]\n",
       "'agents[0].waypoints[1]'"},
      {gen + "agents: [{type: drone, position: [1, 1]}]\n", "'agents[0].type'"},
      {gen + "agents: [{type: constant_velocity, position: [1, 1]}]\n", "'agents[0].velocity'"},
      {gen + "agents: [{type: pedestrian, position: [1, 1], speed: -1}]\n", "'agents[0].speed'"},
      {gen + "agents: [{type: pedestrian, position: [1, 1], radius: 0}]\n", "'agents[0].radius'"},
      {gen + "agents: {type: pedestrian}\n", "'agents'"},
      {gen + "shapes: [{type: circle, center: [1, 1]}]\n", "'shapes[0].radius'"},
      {gen + "shapes: [{type: box, center: [1, 1], size: [1, -1]}]\n", "'shapes[0].size'"},
      {gen + "shapes: [{type: box, center: [1, 1], size: [1, 1], colour: red}]\n",
       "'shapes[0].colour'"},
      {gen + "robot: [0.2]\n", "'robot'"},
  };
  for (const auto& c : cases) {
    const std::string message = errorOf(c.yaml);
    EXPECT_THAT(message, HasSubstr("scenes/bad.yaml")) << c.yaml;
    EXPECT_THAT(message, HasSubstr(c.field)) << c.yaml;
  }
}

TEST(SceneIo, SizesAndCountsAreBoundedBeforeAnyWork) {
  const std::string gen = "generator: {type: random, seed: 1}\n";
  std::string crowd = gen + "agents: [";
  for (int k = 0; k <= kMaxAgents; ++k) crowd += "{type: pedestrian, position: [1, 1]}, ";
  crowd += "]\n";
  const struct {
    std::string yaml;
    std::string field;
    std::string limit;
  } cases[] = {
      {gen + "lidar: {beams: 1000000000}\n", "lidar.beams", std::to_string(kMaxLidarBeams)},
      {"generator: {type: random, seed: 1, boxes: 1000000000}\n", "random.boxes",
       std::to_string(kMaxGeneratorCount)},
      {"generator: {type: random, seed: 1, max_attempts: 1000000000}\n", "random.max_attempts",
       std::to_string(kMaxGeneratorAttempts)},
      {"generator: {type: cave, seed: 1, smoothing_iterations: 1000000000}\n",
       "cave.smoothing_iterations", std::to_string(kMaxSmoothingIterations)},
      {"generator: {type: office, seed: 1, pedestrians: 2000000}\n", "office.pedestrians",
       std::to_string(kMaxAgents)},
      {"generator: {type: warehouse, seed: 1, pallets: 1000000000}\n", "warehouse.pallets",
       std::to_string(kMaxGeneratorCount)},
      {"generator: {type: maze, seed: 1, clearance_margin: 50}\n", "maze.clearance_margin", "10"},
      {gen + "robot: {footprint: rectangle, length: 0.5, width: 4294967296}\n",
       "robot bounding radius", "10"},
      {gen + "robot: {radius: 20}\n", "robot.radius", "10"},
      {gen + "time_limit: 1e12\n", "time_limit", "1000000"},
      {crowd, "agents", std::to_string(kMaxAgents)},
  };
  for (const auto& c : cases) {
    const std::string message = errorOf(c.yaml);
    EXPECT_THAT(message, HasSubstr("scenes/bad.yaml")) << c.yaml.substr(0, 200);
    EXPECT_THAT(message, HasSubstr(c.field)) << c.yaml.substr(0, 200);
    EXPECT_THAT(message, HasSubstr(c.limit)) << c.yaml.substr(0, 200);
  }
}

TEST(SceneIo, EchoedValuesStayOnOneLine) {
  const std::string gen = "generator: {type: random, seed: 1}\n";
  for (const std::string& yaml : {
           std::string("generator: {type: \"off\\nice\", seed: 1}\n"),
           std::string("generator: {type: maze, seed: 1, start_yaw: \"toward\\ngoal\"}\n"),
           gen + "\"na\\nme\": x\n",
           gen + "robot: {footprint: \"cir\\rcle\"}\n",
           gen + "goal_tolerance: \"-1\\n\"\n",
           gen + "agents: [{type: \"ped\\u0007estrian\", position: [1, 1]}]\n",
       }) {
    const std::string message = errorOf(yaml);
    EXPECT_THAT(message, HasSubstr("scenes/bad.yaml")) << yaml;
    for (const char c : message)
      EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20) << int(c) << " in: " << message;
    EXPECT_TRUE(message.find("\\n") != std::string::npos ||
                message.find("\\r") != std::string::npos ||
                message.find("\\x07") != std::string::npos)
        << message;
  }
}

TEST(SceneIo, ErrorsGiveTheLineOfTheField) {
  const std::string yaml =
      "generator: {type: random, seed: 1}\n"
      "robot:\n"
      "  footprint: circle\n"
      "  radius: wide\n";
  EXPECT_THAT(
      errorOf(yaml),
      HasSubstr(
          "scenes/bad.yaml:4: field 'robot.radius' must be a finite decimal number, got 'wide'"));
  EXPECT_THAT(errorOf("generator: {type: random, seed: 1\n"), HasSubstr("malformed YAML"));
  EXPECT_THAT(errorOf("- 1\n- 2\n"), HasSubstr("must be a YAML mapping"));
}

TEST(SceneIo, MissingFileIsAnInputErrorNamingIt) {
  try {
    loadScene("/nonexistent/scene.yaml");
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/scene.yaml"));
  }
}

// ---- The scenes shipped in data/scenes ----

TEST(ShippedScenes, EveryDataSceneLoadsWithConnectedStartAndGoal) {
  const fs::path folder = sourcePath("data/scenes");
  ASSERT_TRUE(fs::is_directory(folder)) << folder;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  EXPECT_GE(files.size(), 7u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const LoadedScene loaded = loadSceneFile(file);
    const Scene& s = loaded.scene;
    EXPECT_EQ(s.name, file.stem().string());
    const double r = s.robot.footprint.boundingRadius();
    EXPECT_GE(bruteClearance(*s.grid, s.start.position()), r);
    EXPECT_GE(bruteClearance(*s.grid, s.goal.position()), r);
    Components comp(*s.grid, r);
    EXPECT_GE(comp.label(s.start.position()), 0);
    EXPECT_EQ(comp.label(s.start.position()), comp.label(s.goal.position()));
    for (const AgentSpec& a : s.agents) EXPECT_GE(bruteClearance(*s.grid, a.position), a.radius);
    // Loading twice regenerates the same scene.
    EXPECT_EQ(*loadScene(file).grid, *s.grid);
  }
}
