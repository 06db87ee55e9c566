#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/lidar_spec.hpp"
#include "hybridnav/world/occupancy_grid.hpp"
#include "hybridnav/world/robot.hpp"
#include "hybridnav/world/scene.hpp"

/// Seeded scene generators.
///
/// Every generator draws a map from the seed, rasterises all obstacles into the occupancy
/// grid (no Shapes: one truth, and the LiDAR casts against the grid only), surrounds it with
/// border walls, samples start and goal, and accepts the draw only when start and goal are
/// connected for the robot's bounding radius (see `connected`). A rejected draw is redrawn
/// from a child stream of the same seed; after `PlacementConfig::max_attempts` draws the
/// generator throws InputError. The same seed and config give the same scene bit for bit.
///
/// Every map has its lower-left corner at the world origin (0, 0).
namespace hybridnav::world {

/// \brief How the start heading is chosen.
enum class StartYaw {
  TowardGoal,  ///< start and goal headings both point along the straight line start -> goal
  Random,      ///< start and goal headings uniform in (-pi, pi]
};

/// \brief Start, goal and moving-agent placement, and the redraw budget; shared by every
/// generator.
///
/// Start and goal are cell centres with clearance >= robot bounding radius +
/// clearance_margin, in the same component of the robot's traversable space. Agents start
/// in that component too, away from start and goal; patrols go back and forth along one
/// straight, obstacle-free segment.
struct PlacementConfig {
  double min_start_goal_distance = 5.0;  ///< straight-line start-goal distance (m)
  double clearance_margin = 0.1;         ///< start/goal clearance beyond the robot radius (m)
  StartYaw start_yaw = StartYaw::TowardGoal;
  int pedestrians = 0;             ///< number of AgentKind::Pedestrian agents
  int patrols = 0;                 ///< number of AgentKind::Patrol agents
  double agent_radius = 0.25;      ///< disc radius of every generated agent (m)
  double pedestrian_speed = 1.0;   ///< preferred walking speed (m/s)
  double patrol_speed = 0.8;       ///< patrol speed (m/s)
  double min_patrol_length = 2.0;  ///< shortest patrol segment (m)
  double max_patrol_length = 8.0;  ///< longest patrol segment (m)
  double agent_keep_out = 1.0;     ///< free gap between an agent and the robot at start/goal (m)
  int max_attempts = 50;           ///< map draws before generation gives up (throws)

  /// \brief Throws InputError naming `<prefix>.<field>` on a bad value.
  void validate(std::string_view prefix) const;
  friend bool operator==(const PlacementConfig&, const PlacementConfig&) = default;
};

/// \brief Boxes (random yaw) and circles scattered uniformly in a walled rectangle.
struct RandomObstaclesConfig {
  double width = 10.0;          ///< map extent along x (m)
  double height = 10.0;         ///< map extent along y (m)
  double resolution = 0.05;     ///< (m/cell)
  double wall_thickness = 0.1;  ///< border wall (m)
  int boxes = 10;               ///< number of boxes
  int circles = 10;             ///< number of circles
  double min_size = 0.3;        ///< smallest box side / circle diameter (m)
  double max_size = 1.2;        ///< largest box side / circle diameter (m)
  bool rotate_boxes = true;     ///< uniform random box yaw; axis-aligned otherwise
  PlacementConfig placement{};

  void validate() const;
  friend bool operator==(const RandomObstaclesConfig&, const RandomObstaclesConfig&) = default;
};

/// \brief A maze on a cols x rows lattice of square cells: a perfect maze (randomised
/// depth-first search, i.e. a uniform-ish spanning tree of the lattice), optionally braided.
///
/// Layout in grid cells, with k = round(corridor_width / resolution) and
/// w = round(wall_thickness / resolution): maze cell (c, r) is free over columns
/// [w + c (k + w), w + c (k + w) + k) and the same rows for r; the walls between cells are
/// w cells thick and the outer wall is the border. Grid size: cols k + (cols + 1) w by
/// rows k + (rows + 1) w cells. Braiding (Buck, "Mazes for Programmers") visits the dead ends
/// of the perfect maze in random order and, with probability `braid`, opens a wall toward a
/// random neighbour it is not yet connected to (braid = 1: no dead end is left).
struct MazeConfig {
  int cols = 10;                ///< maze cells along x
  int rows = 10;                ///< maze cells along y
  double corridor_width = 1.0;  ///< free width of a maze cell (m)
  double wall_thickness = 0.1;  ///< (m)
  double resolution = 0.05;     ///< (m/cell)
  double braid = 0.0;           ///< probability that a dead end is opened, [0, 1]
  PlacementConfig placement{};

  void validate() const;
  friend bool operator==(const MazeConfig&, const MazeConfig&) = default;
};

/// \brief An office floor: one straight corridor along x through the middle, rooms on both
/// sides, each with one door onto the corridor, and furniture (desks as rectangles, round
/// tables as discs) inside the rooms.
///
/// The corridor spans the full width at y = height / 2. Each side gets a random number of
/// rooms in [min_rooms_per_side, max_rooms_per_side] (fewer if they do not fit) with random
/// widths >= min_room_width. A furniture-free zone `door_clearance` deep and extending
/// door_clearance beyond each door jamb keeps every door usable; every room is reachable from
/// the corridor in an accepted draw.
struct OfficeConfig {
  double width = 20.0;                   ///< (m)
  double height = 14.0;                  ///< (m)
  double resolution = 0.05;              ///< (m/cell)
  double wall_thickness = 0.1;           ///< border and interior walls (m)
  double corridor_width = 2.0;           ///< (m)
  int min_rooms_per_side = 2;            ///< rooms above and below the corridor, each side
  int max_rooms_per_side = 4;            ///<
  double min_room_width = 3.0;           ///< room extent along the corridor (m)
  double door_width = 0.9;               ///< must be >= 2 (robot radius + clearance_margin) (m)
  double door_clearance = 0.8;           ///< furniture-free zone in front of each door (m)
  int min_furniture = 1;                 ///< furniture pieces per room
  int max_furniture = 3;                 ///<
  double min_furniture_size = 0.5;       ///< smallest desk side / table diameter (m)
  double max_furniture_size = 1.6;       ///< largest desk side / table diameter (m)
  double round_table_probability = 0.3;  ///< a piece is a disc instead of a rectangle
  PlacementConfig placement{.min_start_goal_distance = 10.0};

  void validate() const;
  friend bool operator==(const OfficeConfig&, const OfficeConfig&) = default;
};

/// \brief A warehouse: `shelf_rows` rows of shelves along x separated by aisles, each row
/// split into `shelves_per_row` blocks by cross aisles, a perimeter aisle inside the outer
/// walls, and `pallets` square pallets dropped at random in the free floor.
///
/// The size follows from the layout: width = 2 (wall_thickness + perimeter_aisle) +
/// shelves_per_row shelf_length + (shelves_per_row - 1) cross_aisle_width, height =
/// 2 (wall_thickness + perimeter_aisle) + shelf_rows shelf_depth + (shelf_rows - 1)
/// aisle_width. Shelves and pallets are occupied cells; the pallets are what the seed varies
/// besides start and goal.
struct WarehouseConfig {
  int shelf_rows = 5;              ///< rows of shelves, stacked along y
  int shelves_per_row = 3;         ///< shelf blocks per row (cross aisles = this - 1)
  double shelf_length = 7.0;       ///< one block along x (m)
  double shelf_depth = 1.0;        ///< one row along y (m)
  double aisle_width = 2.4;        ///< between shelf rows (m)
  double cross_aisle_width = 2.5;  ///< between blocks of a row (m)
  double perimeter_aisle = 2.0;    ///< between the outer walls and the shelves (m)
  double wall_thickness = 0.2;     ///< (m)
  double resolution = 0.05;        ///< (m/cell)
  int pallets = 8;                 ///< pallets on the floor
  double min_pallet_size = 0.8;    ///< pallet side (m)
  double max_pallet_size = 1.2;    ///< (m)
  PlacementConfig placement{.min_start_goal_distance = 12.0};

  /// \brief Map extent along x implied by the layout (m).
  double width() const;
  /// \brief Map extent along y implied by the layout (m).
  double height() const;
  void validate() const;
  friend bool operator==(const WarehouseConfig&, const WarehouseConfig&) = default;
};

/// \brief A BARN-like obstacle field from a cellular automaton (Perille et al., "Benchmarking
/// Metric Ground Navigation", SSRR 2020): a coarse cells_x x cells_y lattice filled at
/// random with probability `fill`, smoothed `smoothing_iterations` times, then rasterised
/// at `resolution`.
///
/// Smoothing (BARN's rule): a cell with at least birth_threshold of its 8 neighbours occupied
/// becomes occupied, one with fewer than death_threshold becomes free, others keep their
/// state; all cells update at once. Cells outside the lattice count as occupied. The outer
/// ring of lattice cells is the border wall and never changes. At BARN's sparse fills the rule
/// mostly removes isolated cells, so the occupied fraction ends up below `fill`.
/// Lattice cell (ci, cj) covers [ci, ci + 1) x [cj, cj + 1) cell_size metres; a grid cell is
/// occupied when its centre lies in an occupied lattice cell.
struct CaveConfig {
  int cells_x = 30;              ///< lattice cells along x, including the border ring
  int cells_y = 30;              ///< lattice cells along y, including the border ring
  double cell_size = 0.15;       ///< lattice cell side (m); BARN: 0.15
  double resolution = 0.05;      ///< (m/cell)
  double fill = 0.25;            ///< initial occupied probability; BARN: 0.15 .. 0.35
  int smoothing_iterations = 4;  ///< BARN: 4
  int birth_threshold = 5;       ///< occupied neighbours that make a cell occupied
  int death_threshold = 2;       ///< fewer occupied neighbours than this free a cell
  PlacementConfig placement{.min_start_goal_distance = 3.0};

  void validate() const;
  friend bool operator==(const CaveConfig&, const CaveConfig&) = default;
};

/// \brief Any generator's configuration; the alternative picks the generator.
using GeneratorConfig =
    std::variant<RandomObstaclesConfig, MazeConfig, OfficeConfig, WarehouseConfig, CaveConfig>;

/// \brief Draws a scene; start and goal are connected for robot.footprint.boundingRadius().
/// Throws InputError on a bad config, or when max_attempts draws all fail.
Scene generateScene(const GeneratorConfig& config, std::uint64_t seed, const RobotSpec& robot = {},
                    const LidarSpec& lidar = {});

/// \brief "random", "maze", "office", "warehouse" or "cave".
std::string generatorName(const GeneratorConfig& config);

/// \brief The default config of the generator called `name`, if there is one.
std::optional<GeneratorConfig> defaultGeneratorConfig(std::string_view name);

/// \brief Validates whichever config the variant holds.
void validate(const GeneratorConfig& config);

/// \brief The placement settings of whichever config the variant holds.
const PlacementConfig& placementOf(const GeneratorConfig& config);
PlacementConfig& placementOf(GeneratorConfig& config);

/// \brief An axis-aligned rectangle [min.x, max.x) x [min.y, max.y) (m).
struct Rect {
  Vec2 min{};
  Vec2 max{};
  Vec2 center() const { return 0.5 * (min + max); }
  bool contains(Vec2 p) const { return p.x >= min.x && p.x < max.x && p.y >= min.y && p.y < max.y; }
  friend bool operator==(const Rect&, const Rect&) = default;
};

/// \brief One office room: its free interior (inside the walls) and its door opening.
struct OfficeRoom {
  Rect interior;
  Rect door;  ///< the opening cut through the corridor wall
};

/// \brief An office scene together with its layout.
struct OfficeScene {
  Scene scene;
  Rect corridor;
  std::vector<OfficeRoom> rooms;
};

/// \brief generateScene for an office, also returning the rooms and doors of the draw.
OfficeScene generateOffice(const OfficeConfig& config, std::uint64_t seed,
                           const RobotSpec& robot = {}, const LidarSpec& lidar = {});

// ---- Traversability: shared by the generators, planners and tests. ----

/// \brief The robot-centre configuration space of a disc: a cell is Free when its centre is
/// at least `radius` (m) from every blocking cell (as a square, not its centre) and from the
/// grid's outer edge; all other cells are Occupied. Occupied cells block; Unknown cells block
/// unless unknown_is_free. Same size, resolution and origin as `grid`.
OccupancyGrid inflate(const OccupancyGrid& grid, double radius, bool unknown_is_free = false);

/// \brief Distance (m) from p to the nearest blocking cell square or the grid edge, capped at
/// max_distance; 0 inside a blocking cell or outside the grid.
double clearance(const OccupancyGrid& grid, Vec2 p, double max_distance,
                 bool unknown_is_free = false);

/// \brief True when a disc of robot_radius (m) centred at a can slide to b: the cells of a and
/// b are Free in inflate(grid, robot_radius) and joined by a 4-connected path of such cells.
/// (Between 4-adjacent free centres the disc's clearance is >= radius all along the segment.)
bool connected(const OccupancyGrid& grid, Vec2 a, Vec2 b, double robot_radius,
               bool unknown_is_free = false);

}  // namespace hybridnav::world
