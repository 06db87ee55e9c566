// The scene YAML format (see scene_io.hpp): the one place where scenes and generator configs
// meet yaml-cpp.
#include "hybridnav/world/scene_io.hpp"

#include "hybridnav/world/yaml_keys.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/world/data_files.hpp"
#include "hybridnav/world/limits.hpp"
#include "hybridnav/world/map_io.hpp"
#include "hybridnav/world/numbers.hpp"

namespace hybridnav::world {
namespace {

namespace fs = std::filesystem;

// Shortest text that reads back as the same double.
std::string num(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc{} ? std::string(buf, end) : std::to_string(v);
}

// ---- Reading ----

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, std::string_view field,
                         std::string_view what) const {
    throw core::InputError(where(node) + "field '" + std::string(field) + "' " + std::string(what));
  }

  /// Rethrows an InputError raised while building from `node` with the file and line.
  [[noreturn]] void rethrow(const YAML::Node& node, const core::InputError& e) const {
    throw core::InputError(where(node) + e.what());
  }

  /// As rethrow, naming the field whose value caused it.
  [[noreturn]] void rethrow(const YAML::Node& node, std::string_view field,
                            const core::InputError& e) const {
    throw core::InputError(where(node) + "field '" + std::string(field) + "': " + e.what());
  }

  void requireMap(const YAML::Node& n, std::string_view field) const {
    if (!n.IsMap()) fail(n, field, "must be a mapping {key: value, ...}");
  }

  void requireKeys(const YAML::Node& n, std::string_view field,
                   const std::vector<std::string>& allowed) const {
    requireMap(n, field);
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      bool known = false;
      for (const std::string& a : allowed) known = known || a == key;
      if (known) continue;
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw core::InputError(where(kv.first) + "unknown field " + core::quote(join(field, key)) +
                             " (known: " + list + ")");
    }
  }

  std::string text(const YAML::Node& n, std::string_view field) const {
    if (!n.IsScalar()) fail(n, field, "must be a string");
    return n.Scalar();
  }

  double number(const YAML::Node& n, std::string_view field) const {
    const std::optional<double> v = n.IsScalar() ? parseDecimal(n.Scalar()) : std::nullopt;
    if (!v) fail(n, field, "must be a finite decimal number, got " + shown(n));
    return *v;
  }

  template <class Int>
  Int integer(const YAML::Node& n, std::string_view field) const {
    Int v{};
    if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec == std::errc{} && end == s.data() + s.size() && !s.empty()) return v;
    }
    fail(n, field,
         std::string(std::is_signed_v<Int> ? "must be an integer" : "must be an integer >= 0") +
             ", got " + shown(n));
  }

  bool boolean(const YAML::Node& n, std::string_view field) const {
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v))
      fail(n, field, "must be true or false, got " + shown(n));
    return v;
  }

  Vec2 vec2(const YAML::Node& n, std::string_view field) const {
    if (!n.IsSequence() || n.size() != 2) fail(n, field, "must be a list [x, y]");
    return {number(n[0], field), number(n[1], field)};
  }

  Pose2D pose(const YAML::Node& n, std::string_view field) const {
    if (!n.IsSequence() || n.size() < 2 || n.size() > 3)
      fail(n, field, "must be a list [x, y] or [x, y, yaw]");
    const double yaw = n.size() == 3 ? number(n[2], field) : 0.0;
    return {number(n[0], field), number(n[1], field), wrapAngle(yaw)};
  }

  YAML::Node required(const YAML::Node& block, const char* key,
                      std::string_view block_field) const {
    const YAML::Node n = block[key];
    if (!n) fail(block, join(block_field, key), "is required");
    return n;
  }

  static std::string join(std::string_view a, std::string_view b) {
    return a.empty() ? std::string(b) : std::string(a) + "." + std::string(b);
  }

  const std::string& file() const { return file_; }

 private:
  std::string where(const YAML::Node& node) const {
    if (node.IsDefined() && node.Mark().line >= 0)
      return file_ + ":" + std::to_string(node.Mark().line + 1) + ": ";
    return file_ + ": ";
  }
  static std::string shown(const YAML::Node& n) {
    if (n.IsScalar()) return core::quote(n.Scalar());
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a mapping";
    return "nothing";
  }
  std::string file_;
};

// Generator config fields, visited by name for reading and writing alike.
template <class V>
void visitFields(PlacementConfig& p, V& v) {
  v("min_start_goal_distance", p.min_start_goal_distance);
  v("clearance_margin", p.clearance_margin);
  v("start_yaw", p.start_yaw);
  v("pedestrians", p.pedestrians);
  v("patrols", p.patrols);
  v("agent_radius", p.agent_radius);
  v("pedestrian_speed", p.pedestrian_speed);
  v("patrol_speed", p.patrol_speed);
  v("min_patrol_length", p.min_patrol_length);
  v("max_patrol_length", p.max_patrol_length);
  v("agent_keep_out", p.agent_keep_out);
  v("max_attempts", p.max_attempts);
}

template <class V>
void visitFields(RandomObstaclesConfig& c, V& v) {
  v("width", c.width);
  v("height", c.height);
  v("resolution", c.resolution);
  v("wall_thickness", c.wall_thickness);
  v("boxes", c.boxes);
  v("circles", c.circles);
  v("min_size", c.min_size);
  v("max_size", c.max_size);
  v("rotate_boxes", c.rotate_boxes);
  visitFields(c.placement, v);
}

template <class V>
void visitFields(MazeConfig& c, V& v) {
  v("cols", c.cols);
  v("rows", c.rows);
  v("corridor_width", c.corridor_width);
  v("wall_thickness", c.wall_thickness);
  v("resolution", c.resolution);
  v("braid", c.braid);
  visitFields(c.placement, v);
}

template <class V>
void visitFields(OfficeConfig& c, V& v) {
  v("width", c.width);
  v("height", c.height);
  v("resolution", c.resolution);
  v("wall_thickness", c.wall_thickness);
  v("corridor_width", c.corridor_width);
  v("min_rooms_per_side", c.min_rooms_per_side);
  v("max_rooms_per_side", c.max_rooms_per_side);
  v("min_room_width", c.min_room_width);
  v("door_width", c.door_width);
  v("door_clearance", c.door_clearance);
  v("min_furniture", c.min_furniture);
  v("max_furniture", c.max_furniture);
  v("min_furniture_size", c.min_furniture_size);
  v("max_furniture_size", c.max_furniture_size);
  v("round_table_probability", c.round_table_probability);
  visitFields(c.placement, v);
}

template <class V>
void visitFields(WarehouseConfig& c, V& v) {
  v("shelf_rows", c.shelf_rows);
  v("shelves_per_row", c.shelves_per_row);
  v("shelf_length", c.shelf_length);
  v("shelf_depth", c.shelf_depth);
  v("aisle_width", c.aisle_width);
  v("cross_aisle_width", c.cross_aisle_width);
  v("perimeter_aisle", c.perimeter_aisle);
  v("wall_thickness", c.wall_thickness);
  v("resolution", c.resolution);
  v("pallets", c.pallets);
  v("min_pallet_size", c.min_pallet_size);
  v("max_pallet_size", c.max_pallet_size);
  visitFields(c.placement, v);
}

template <class V>
void visitFields(CaveConfig& c, V& v) {
  v("cells_x", c.cells_x);
  v("cells_y", c.cells_y);
  v("cell_size", c.cell_size);
  v("resolution", c.resolution);
  v("fill", c.fill);
  v("smoothing_iterations", c.smoothing_iterations);
  v("birth_threshold", c.birth_threshold);
  v("death_threshold", c.death_threshold);
  visitFields(c.placement, v);
}

const char* yawName(StartYaw y) {
  return y == StartYaw::TowardGoal ? "toward_goal" : "random";
}

struct FieldReader {
  const Reader& r;
  const YAML::Node& block;
  std::vector<std::string> known;

  template <class T>
  void operator()(const char* key, T& value) {
    known.emplace_back(key);
    const YAML::Node n = block[key];
    if (!n) return;
    const std::string field = Reader::join("generator", key);
    if constexpr (std::is_same_v<T, double>) {
      value = r.number(n, field);
    } else if constexpr (std::is_same_v<T, int>) {
      value = r.integer<int>(n, field);
    } else if constexpr (std::is_same_v<T, bool>) {
      value = r.boolean(n, field);
    } else {
      static_assert(std::is_same_v<T, StartYaw>);
      const std::string s = r.text(n, field);
      if (s == yawName(StartYaw::TowardGoal))
        value = StartYaw::TowardGoal;
      else if (s == yawName(StartYaw::Random))
        value = StartYaw::Random;
      else
        r.fail(n, field, "must be toward_goal or random, got " + core::quote(s));
    }
  }
};

GeneratorSource readGenerator(const Reader& r, const YAML::Node& block) {
  r.requireMap(block, "generator");
  const YAML::Node type = r.required(block, "type", "generator");
  const std::string name = r.text(type, "generator.type");
  std::optional<GeneratorConfig> config = defaultGeneratorConfig(name);
  if (!config)
    r.fail(type, "generator.type",
           "must be one of random, maze, office, warehouse, cave; got " + core::quote(name));
  GeneratorSource source{*config, 0};
  source.seed = r.integer<std::uint64_t>(r.required(block, "seed", "generator"), "generator.seed");
  FieldReader reader{r, block, {"type", "seed"}};
  std::visit([&](auto& c) { visitFields(c, reader); }, source.config);
  r.requireKeys(block, "generator", reader.known);
  try {
    validate(source.config);
  } catch (const core::InputError& e) {
    r.rethrow(block, e);
  }
  return source;
}

RobotSpec readRobot(const Reader& r, const YAML::Node& n) {
  RobotSpec robot;
  r.requireMap(n, "robot");
  std::vector<std::string> keys{"footprint", "v_min", "v_max", "w_max", "a_max", "alpha_max"};
  if (const YAML::Node f = n["footprint"]) {
    const std::string kind = r.text(f, "robot.footprint");
    if (kind == "circle")
      robot.footprint.kind = Footprint::Kind::Circle;
    else if (kind == "rectangle")
      robot.footprint.kind = Footprint::Kind::Rectangle;
    else
      r.fail(f, "robot.footprint", "must be circle or rectangle, got " + core::quote(kind));
  }
  if (robot.footprint.kind == Footprint::Kind::Circle) {
    keys.emplace_back("radius");
    if (const YAML::Node v = n["radius"]) robot.footprint.radius = r.number(v, "robot.radius");
  } else {
    keys.insert(keys.end(), {"length", "width"});
    robot.footprint.length = r.number(r.required(n, "length", "robot"), "robot.length");
    robot.footprint.width = r.number(r.required(n, "width", "robot"), "robot.width");
  }
  r.requireKeys(n, "robot", keys);
  DiffDriveLimits& l = robot.limits;
  for (auto [key, value] : {std::pair{"v_min", &l.v_min},
                            {"v_max", &l.v_max},
                            {"w_max", &l.w_max},
                            {"a_max", &l.a_max},
                            {"alpha_max", &l.alpha_max}})
    if (const YAML::Node v = n[key]) *value = r.number(v, Reader::join("robot", key));
  try {
    robot.validate();
  } catch (const core::InputError& e) {
    r.rethrow(n, e);
  }
  return robot;
}

LidarSpec readLidar(const Reader& r, const YAML::Node& n) {
  LidarSpec lidar;
  r.requireKeys(n, "lidar", {"beams", "fov_deg", "min_range", "max_range", "mount"});
  if (const YAML::Node v = n["beams"]) lidar.beams = r.integer<int>(v, "lidar.beams");
  if (const YAML::Node v = n["fov_deg"]) lidar.fov = r.number(v, "lidar.fov_deg") / 180.0 * kPi;
  if (const YAML::Node v = n["min_range"]) lidar.min_range = r.number(v, "lidar.min_range");
  if (const YAML::Node v = n["max_range"]) lidar.max_range = r.number(v, "lidar.max_range");
  if (const YAML::Node v = n["mount"]) lidar.mount = r.pose(v, "lidar.mount");
  try {
    lidar.validate();
  } catch (const core::InputError& e) {
    r.rethrow(n, e);
  }
  return lidar;
}

double positive(const Reader& r, const YAML::Node& n, std::string_view field) {
  const double v = r.number(n, field);
  if (!(v > 0.0)) r.fail(n, field, "must be positive, got " + core::quote(n.Scalar()));
  return v;
}

double nonNegative(const Reader& r, const YAML::Node& n, std::string_view field) {
  const double v = r.number(n, field);
  if (!(v >= 0.0)) r.fail(n, field, "must be >= 0, got " + core::quote(n.Scalar()));
  return v;
}

UnseenObstaclesConfig readUnseen(const Reader& r, const YAML::Node& n) {
  r.requireMap(n, "unseen_obstacles");
  r.requireKeys(n, "unseen_obstacles",
                {"count", "min_size", "max_size", "box_fraction", "max_offset", "keep_out"});
  UnseenObstaclesConfig c;
  if (const YAML::Node v = n["count"]) c.count = r.integer<int>(v, "unseen_obstacles.count");
  const std::pair<const char*, double*> fields[] = {{"min_size", &c.min_size},
                                                    {"max_size", &c.max_size},
                                                    {"box_fraction", &c.box_fraction},
                                                    {"max_offset", &c.max_offset},
                                                    {"keep_out", &c.keep_out}};
  for (const auto& [key, out] : fields)
    if (const YAML::Node v = n[key]) *out = r.number(v, std::string("unseen_obstacles.") + key);
  try {
    c.validate();
  } catch (const core::InputError& e) {
    r.rethrow(n, e);
  }
  return c;
}

std::vector<Shape> readShapes(const Reader& r, const YAML::Node& list) {
  if (!list.IsSequence()) r.fail(list, "shapes", "must be a list");
  if (list.size() > kMaxShapes)
    r.fail(list, "shapes",
           "has " + std::to_string(list.size()) + " entries, more than the limit of " +
               std::to_string(kMaxShapes));
  std::vector<Shape> shapes;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const YAML::Node n = list[k];
    const std::string f = "shapes[" + std::to_string(k) + "]";
    r.requireMap(n, f);
    const std::string type = r.text(r.required(n, "type", f), f + ".type");
    if (type == "circle") {
      r.requireKeys(n, f, {"type", "center", "radius"});
      Circle c;
      c.center = r.vec2(r.required(n, "center", f), f + ".center");
      c.radius = positive(r, r.required(n, "radius", f), f + ".radius");
      shapes.emplace_back(c);
    } else if (type == "box") {
      r.requireKeys(n, f, {"type", "center", "size", "yaw"});
      Box b;
      b.center = r.vec2(r.required(n, "center", f), f + ".center");
      const YAML::Node size = r.required(n, "size", f);
      const Vec2 s = r.vec2(size, f + ".size");
      if (!(s.x > 0.0 && s.y > 0.0)) r.fail(size, f + ".size", "must be positive");
      b.half_extents = 0.5 * s;
      if (const YAML::Node yaw = n["yaw"]) b.yaw = wrapAngle(r.number(yaw, f + ".yaw"));
      shapes.emplace_back(b);
    } else {
      r.fail(n["type"], f + ".type", "must be circle or box, got " + core::quote(type));
    }
  }
  return shapes;
}

std::vector<AgentSpec> readAgents(const Reader& r, const YAML::Node& list) {
  if (!list.IsSequence()) r.fail(list, "agents", "must be a list");
  if (list.size() > static_cast<std::size_t>(kMaxAgents))
    r.fail(list, "agents",
           "has " + std::to_string(list.size()) + " entries, more than the limit of " +
               std::to_string(kMaxAgents));
  std::vector<AgentSpec> agents;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const YAML::Node n = list[k];
    const std::string f = "agents[" + std::to_string(k) + "]";
    r.requireMap(n, f);
    const std::string type = r.text(r.required(n, "type", f), f + ".type");
    AgentSpec a;
    if (type == "constant_velocity") {
      r.requireKeys(n, f, {"type", "position", "velocity", "radius"});
      a.kind = AgentKind::ConstantVelocity;
      a.position = r.vec2(r.required(n, "position", f), f + ".position");
      a.velocity = r.vec2(r.required(n, "velocity", f), f + ".velocity");
    } else if (type == "patrol") {
      r.requireKeys(n, f, {"type", "waypoints", "speed", "radius"});
      a.kind = AgentKind::Patrol;
      const YAML::Node w = r.required(n, "waypoints", f);
      if (!w.IsSequence() || w.size() < 2)
        r.fail(w, f + ".waypoints", "must be a list of at least two [x, y] points");
      for (std::size_t m = 0; m < w.size(); ++m)
        a.waypoints.push_back(r.vec2(w[m], f + ".waypoints[" + std::to_string(m) + "]"));
      a.position = a.waypoints.front();
    } else if (type == "pedestrian") {
      r.requireKeys(n, f, {"type", "position", "speed", "radius"});
      a.kind = AgentKind::Pedestrian;
      a.position = r.vec2(r.required(n, "position", f), f + ".position");
    } else {
      r.fail(n["type"], f + ".type",
             "must be constant_velocity, patrol or pedestrian, got " + core::quote(type));
    }
    if (const YAML::Node v = n["speed"]) a.speed = nonNegative(r, v, f + ".speed");
    if (const YAML::Node v = n["radius"]) a.radius = positive(r, v, f + ".radius");
    agents.push_back(std::move(a));
  }
  return agents;
}

void requireInside(const Reader& r, const OccupancyGrid& grid, const YAML::Node& node,
                   std::string_view field, Vec2 p) {
  if (grid.cellAt(p)) return;
  const Vec2 lo = grid.origin(), hi = grid.maxCorner();
  r.fail(node, field,
         "(" + num(p.x) + ", " + num(p.y) + ") lies outside the map [" + num(lo.x) + ", " +
             num(hi.x) + ") x [" + num(lo.y) + ", " + num(hi.y) + ")");
}

// ---- Writing ----

std::string yamlQuoted(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string vec(Vec2 p) {
  return "[" + num(p.x) + ", " + num(p.y) + "]";
}

std::string pose(const Pose2D& p) {
  return "[" + num(p.x) + ", " + num(p.y) + ", " + num(p.theta) + "]";
}

struct FieldWriter {
  std::string& out;
  template <class T>
  void operator()(const char* key, const T& value) {
    out += "  ";
    out += key;
    out += ": ";
    if constexpr (std::is_same_v<T, double>)
      out += num(value);
    else if constexpr (std::is_same_v<T, int>)
      out += std::to_string(value);
    else if constexpr (std::is_same_v<T, bool>)
      out += value ? "true" : "false";
    else
      out += yawName(value);
    out += '\n';
  }
};

YAML::Node loadYaml(std::string_view text, const fs::path& origin) {
  requireStrictYaml(text, origin.string());
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw core::InputError(origin.string() + ":" + std::to_string(e.mark.line + 1) +
                           ": malformed YAML: " + e.msg);
  }
}

}  // namespace

LoadedScene parseScene(std::string_view yaml_text, const fs::path& origin) {
  const Reader r(origin.string());
  const YAML::Node root = loadYaml(yaml_text, origin);
  if (!root.IsMap())
    throw core::InputError(origin.string() + ": a scene file must be a YAML mapping");
  r.requireKeys(root, "",
                {"name", "map", "generator", "robot", "lidar", "start", "goal", "goal_tolerance",
                 "time_limit", "reference_length", "shapes", "agents", "unseen_obstacles"});

  const RobotSpec robot = root["robot"] ? readRobot(r, root["robot"]) : RobotSpec{};
  const LidarSpec lidar = root["lidar"] ? readLidar(r, root["lidar"]) : LidarSpec{};
  const YAML::Node map = root["map"], generator = root["generator"];
  if (map && generator) r.fail(generator, "generator", "cannot be given together with 'map'");
  if (!map && !generator) r.fail(root, "map", "(or 'generator') is required");

  LoadedScene out;
  Scene& scene = out.scene;
  if (generator) {
    GeneratorSource source = readGenerator(r, generator);
    try {
      scene = generateScene(source.config, source.seed, robot, lidar);
    } catch (const core::InputError& e) {
      r.rethrow(generator, e);
    }
    out.map = std::move(source);
  } else {
    r.requireKeys(map, "map", {"file"});
    const YAML::Node file = r.required(map, "file", "map");
    fs::path path = r.text(file, "map.file");
    if (path.is_relative()) path = (origin.parent_path() / path).lexically_normal();
    try {
      scene.grid = std::make_shared<const OccupancyGrid>(loadMap(path));
    } catch (const core::InputError& e) {
      r.rethrow(file, "map.file", e);
    }
    scene.robot = robot;
    scene.lidar = lidar;
    for (const char* key : {"start", "goal"})
      if (!root[key]) r.fail(root, key, "is required with 'map' (only generators draw one)");
    out.map = MapFileSource{path};
  }
  scene.name = root["name"] ? r.text(root["name"], "name") : origin.stem().string();
  if (const YAML::Node n = root["start"]) scene.start = r.pose(n, "start");
  if (const YAML::Node n = root["goal"]) scene.goal = r.pose(n, "goal");
  if (const YAML::Node n = root["goal_tolerance"])
    scene.goal_tolerance = positive(r, n, "goal_tolerance");
  if (const YAML::Node n = root["time_limit"]) scene.time_limit = positive(r, n, "time_limit");
  if (const YAML::Node n = root["reference_length"])
    scene.reference_length = positive(r, n, "reference_length");
  if (const YAML::Node n = root["shapes"]) scene.shapes = readShapes(r, n);
  if (const YAML::Node n = root["agents"]) scene.agents = readAgents(r, n);
  if (const YAML::Node n = root["unseen_obstacles"]) scene.unseen_obstacles = readUnseen(r, n);

  const OccupancyGrid& grid = *scene.grid;
  requireInside(r, grid, root["start"] ? root["start"] : root, "start", scene.start.position());
  requireInside(r, grid, root["goal"] ? root["goal"] : root, "goal", scene.goal.position());
  for (std::size_t k = 0; k < scene.agents.size(); ++k) {
    const AgentSpec& a = scene.agents[k];
    const YAML::Node node = root["agents"] ? root["agents"][k] : root;
    const std::string f = "agents[" + std::to_string(k) + "]";
    requireInside(r, grid, node, f + ".position", a.position);
    for (std::size_t m = 0; m < a.waypoints.size(); ++m)
      requireInside(r, grid, node, f + ".waypoints[" + std::to_string(m) + "]", a.waypoints[m]);
  }
  try {
    scene.validate();
  } catch (const core::InputError& e) {
    r.rethrow(root, e);
  }
  return out;
}

LoadedScene loadSceneFile(const fs::path& yaml) {
  const fs::path found = findDataFile(yaml);
  return parseScene(core::readFile(found), found);
}

Scene loadScene(const fs::path& yaml) {
  return loadSceneFile(yaml).scene;
}

std::variant<Scene, OccupancyGrid> loadSceneOrMap(const fs::path& given) {
  const fs::path path = findDataFile(given);
  const std::string ext = path.extension().string();
  if (ext != ".yaml" && ext != ".yml") return loadMap(path);
  const std::string text = core::readFile(path);
  const YAML::Node root = loadYaml(text, path);
  if (root.IsMap() && root["image"] && !root["map"] && !root["generator"]) return loadMap(path);
  return parseScene(text, path).scene;
}

std::string formatScene(const Scene& scene, const MapSource& map, const fs::path& yaml) {
  std::string out = "# hybridnav scene (format: world/include/hybridnav/world/scene_io.hpp)\n";
  out += "name: " + yamlQuoted(scene.name) + "\n";
  if (const auto* file = std::get_if<MapFileSource>(&map)) {
    const fs::path base = fs::absolute(yaml).parent_path();
    const fs::path target = fs::absolute(file->file).lexically_normal();
    fs::path rel = target.lexically_relative(base);
    if (rel.empty()) rel = target;
    out += "map: {file: " + yamlQuoted(rel.generic_string()) + "}\n";
  } else {
    const auto& gen = std::get<GeneratorSource>(map);
    out += "generator:\n  type: " + generatorName(gen.config) + "\n";
    out += "  seed: " + std::to_string(gen.seed) + "\n";
    GeneratorConfig copy = gen.config;
    FieldWriter writer{out};
    std::visit([&](auto& c) { visitFields(c, writer); }, copy);
  }
  const Footprint& f = scene.robot.footprint;
  const DiffDriveLimits& l = scene.robot.limits;
  out += "robot: {footprint: ";
  out += f.kind == Footprint::Kind::Circle
             ? "circle, radius: " + num(f.radius)
             : "rectangle, length: " + num(f.length) + ", width: " + num(f.width);
  out += ", v_min: " + num(l.v_min) + ", v_max: " + num(l.v_max) + ", w_max: " + num(l.w_max) +
         ", a_max: " + num(l.a_max) + ", alpha_max: " + num(l.alpha_max) + "}\n";
  const LidarSpec& s = scene.lidar;
  out += "lidar: {beams: " + std::to_string(s.beams) + ", fov_deg: " + num(s.fov / kPi * 180.0) +
         ", min_range: " + num(s.min_range) + ", max_range: " + num(s.max_range) +
         ", mount: " + pose(s.mount) + "}\n";
  out += "start: " + pose(scene.start) + "\n";
  out += "goal: " + pose(scene.goal) + "\n";
  out += "goal_tolerance: " + num(scene.goal_tolerance) + "\n";
  out += "time_limit: " + num(scene.time_limit) + "\n";
  if (scene.reference_length) out += "reference_length: " + num(*scene.reference_length) + "\n";
  if (const auto& u = scene.unseen_obstacles)
    out += "unseen_obstacles: {count: " + std::to_string(u->count) +
           ", min_size: " + num(u->min_size) + ", max_size: " + num(u->max_size) +
           ", box_fraction: " + num(u->box_fraction) + ", max_offset: " + num(u->max_offset) +
           ", keep_out: " + num(u->keep_out) + "}\n";
  out += scene.shapes.empty() ? "shapes: []\n" : "shapes:\n";
  for (const Shape& shape : scene.shapes) {
    if (const auto* c = std::get_if<Circle>(&shape)) {
      out += "  - {type: circle, center: " + vec(c->center) + ", radius: " + num(c->radius) + "}\n";
    } else {
      const Box& b = std::get<Box>(shape);
      out += "  - {type: box, center: " + vec(b.center) + ", size: " + vec(2.0 * b.half_extents) +
             ", yaw: " + num(b.yaw) + "}\n";
    }
  }
  out += scene.agents.empty() ? "agents: []\n" : "agents:\n";
  for (const AgentSpec& a : scene.agents) {
    switch (a.kind) {
      case AgentKind::ConstantVelocity:
        out += "  - {type: constant_velocity, position: " + vec(a.position) +
               ", velocity: " + vec(a.velocity);
        break;
      case AgentKind::Patrol: {
        out += "  - {type: patrol, waypoints: [";
        for (std::size_t k = 0; k < a.waypoints.size(); ++k)
          out += (k ? ", " : "") + vec(a.waypoints[k]);
        out += "], speed: " + num(a.speed);
        break;
      }
      case AgentKind::Pedestrian:
        out += "  - {type: pedestrian, position: " + vec(a.position) + ", speed: " + num(a.speed);
        break;
    }
    out += ", radius: " + num(a.radius) + "}\n";
  }
  return out;
}

void saveScene(const Scene& scene, const fs::path& yaml, const MapSource& map) {
  core::writeFileAtomic(yaml, formatScene(scene, map, yaml));
}

}  // namespace hybridnav::world
