// Bindings of hybridnav::world: grids, scenes and their loaders, the LiDAR and its corruption,
// the simulator, trajectory scoring.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "convert.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/world/barn.hpp"
#include "hybridnav/world/corruption.hpp"
#include "hybridnav/world/lidar.hpp"
#include "hybridnav/world/map_io.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "hybridnav/world/scoring.hpp"
#include "hybridnav/world/simulator.hpp"

namespace hybridnav::python {
namespace {

using core::InputError;
using world::OccupancyGrid;
using world::Scene;

using GridPtr = std::shared_ptr<OccupancyGrid>;

/// The scene's grid as the Python object (the scene keeps it immutable; Python sees no setter).
GridPtr gridOf(const Scene& scene) {
  if (!scene.grid) throw InputError("scene has no grid");
  return std::const_pointer_cast<OccupancyGrid>(scene.grid);
}

GridPtr gridFromArray(const py::array& cells, double resolution, const py::handle& origin) {
  const auto a =
      py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(cells);
  if (!a || a.ndim() != 2)
    throw InputError(
        "OccupancyGrid: cells must be a 2-D array (height, width) of 0 free, "
        "1 occupied, 2 unknown");
  const world::Pose2D o = poseFrom(origin, "OccupancyGrid: origin");
  auto grid =
      std::make_shared<OccupancyGrid>(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)),
                                      resolution, world::Vec2{o.x, o.y});
  const auto v = a.unchecked<2>();
  for (py::ssize_t j = 0; j < a.shape(0); ++j)
    for (py::ssize_t i = 0; i < a.shape(1); ++i) {
      const std::uint8_t c = v(j, i);
      if (c > 2)
        throw InputError("OccupancyGrid: cell (" + std::to_string(i) + ", " + std::to_string(j) +
                         ") is " + std::to_string(c) + " (valid: 0 free, 1 occupied, 2 unknown)");
      grid->set(static_cast<int>(i), static_cast<int>(j), static_cast<world::CellState>(c));
    }
  return grid;
}

/// The cells as a read-only uint8 view (height, width) on the grid's own storage.
py::array cellsView(const GridPtr& grid, py::handle owner) {
  static_assert(sizeof(world::CellState) == 1);
  py::array view(py::dtype::of<std::uint8_t>(), {grid->height(), grid->width()},
                 {static_cast<py::ssize_t>(grid->width()), py::ssize_t{1}},
                 reinterpret_cast<const std::uint8_t*>(grid->cells().data()), owner);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return view;
}

void bindGrid(py::module_& m) {
  py::class_<OccupancyGrid, GridPtr>(m, "OccupancyGrid",
                                     "A 2-D occupancy grid: cell (i, j) = column, row from the "
                                     "lower-left origin.")
      .def(py::init(&gridFromArray), py::arg("cells"), py::arg("resolution"),
           py::arg("origin") = py::make_tuple(0.0, 0.0),
           "A grid from an array (height, width) of 0 free, 1 occupied, 2 unknown; row j of the "
           "array is grid row j (y up). Resolution in m/cell, origin = lower-left corner (m).")
      .def_property_readonly("width", &OccupancyGrid::width)
      .def_property_readonly("height", &OccupancyGrid::height)
      .def_property_readonly("resolution", &OccupancyGrid::resolution)
      .def_property_readonly(
          "origin",
          [](const OccupancyGrid& g) { return py::make_tuple(g.origin().x, g.origin().y); })
      .def_property_readonly(
          "cells", [](py::object self) { return cellsView(self.cast<GridPtr>(), self); },
          "Read-only uint8 view (height, width) of the cells, no copy: 0 free, 1 occupied, "
          "2 unknown; [j, i] is cell (i, j).")
      .def(
          "counts",
          [](const OccupancyGrid& g) {
            const world::CellCounts c = g.counts();
            return py::dict(py::arg("free") = c.free, py::arg("occupied") = c.occupied,
                            py::arg("unknown") = c.unknown);
          },
          "Cell counts by state: {'free', 'occupied', 'unknown'}.")
      .def("__repr__", [](const OccupancyGrid& g) {
        return "<hybridnav.OccupancyGrid " + std::to_string(g.width()) + " x " +
               std::to_string(g.height()) + " at " + std::to_string(g.resolution()) + " m>";
      });
}

void bindLidarSpec(py::module_& m) {
  py::class_<world::LidarSpec>(m, "LidarSpec", "A planar scanning range finder (m, rad).")
      .def(py::init([](int beams, double fov, double min_range, double max_range) {
             world::LidarSpec s{beams, fov, min_range, max_range, {}};
             s.validate();
             return s;
           }),
           py::arg("beams") = 360, py::arg("fov") = 2.0 * world::kPi, py::arg("min_range") = 0.1,
           py::arg("max_range") = 10.0)
      .def_readonly("beams", &world::LidarSpec::beams)
      .def_readonly("fov", &world::LidarSpec::fov)
      .def_readonly("min_range", &world::LidarSpec::min_range)
      .def_readonly("max_range", &world::LidarSpec::max_range)
      .def(
          "angles",
          [](const world::LidarSpec& s) {
            py::array_t<double> out(s.beams);
            auto v = out.mutable_unchecked<1>();
            for (int k = 0; k < s.beams; ++k) v(k) = s.beamAngle(k);
            return out;
          },
          "Beam angles in the sensor frame (rad).")
      .def("__repr__", [](const world::LidarSpec& s) {
        return "<hybridnav.LidarSpec " + std::to_string(s.beams) + " beams, max range " +
               std::to_string(s.max_range) + " m>";
      });
}

void bindScene(py::module_& m) {
  py::class_<Scene>(m, "Scene",
                    "The true world of one navigation task (map, shapes, agents, "
                    "robot, LiDAR, start, goal).")
      .def(py::init([](const GridPtr& grid, const py::handle& start, const py::handle& goal,
                       double robot_radius, const world::LidarSpec& lidar, double goal_tolerance,
                       double time_limit, const std::string& name) {
             Scene s;
             s.name = name;
             s.grid = grid;
             s.start = poseFrom(start, "Scene: start");
             s.goal = poseFrom(goal, "Scene: goal");
             s.robot.footprint.radius = robot_radius;
             s.lidar = lidar;
             s.goal_tolerance = goal_tolerance;
             s.time_limit = time_limit;
             s.validate();
             return s;
           }),
           py::arg("grid"), py::arg("start"), py::arg("goal"), py::arg("robot_radius") = 0.2,
           py::arg("lidar") = world::LidarSpec{}, py::arg("goal_tolerance") = 0.3,
           py::arg("time_limit") = 100.0, py::arg("name") = "scene",
           "A scene over a grid with a disc robot (the library's default limits).")
      .def_readwrite("name", &Scene::name)
      .def_property_readonly("grid", &gridOf)
      .def_property(
          "start", [](const Scene& s) { return poseTuple(s.start); },
          [](Scene& s, const py::handle& p) { s.start = poseFrom(p, "Scene.start"); })
      .def_property(
          "goal", [](const Scene& s) { return poseTuple(s.goal); },
          [](Scene& s, const py::handle& p) { s.goal = poseFrom(p, "Scene.goal"); })
      .def_readwrite("goal_tolerance", &Scene::goal_tolerance)
      .def_readwrite("time_limit", &Scene::time_limit)
      .def_readwrite("reference_length", &Scene::reference_length)
      .def_readonly("lidar", &Scene::lidar)
      .def_property_readonly(
          "robot_radius", [](const Scene& s) { return s.robot.footprint.boundingRadius(); },
          "Radius of the disc that holds the robot's footprint (m).")
      .def_property_readonly("shape_count", [](const Scene& s) { return s.shapes.size(); })
      .def_property_readonly("agent_count", [](const Scene& s) { return s.agents.size(); })
      .def("validate", &Scene::validate)
      .def("__repr__", [](const Scene& s) { return "<hybridnav.Scene '" + s.name + "'>"; });

  m.def("load_scene", &world::loadScene, py::arg("path"),
        "Reads a scene YAML file (docs/cli.md: the scene format).");
  m.def(
      "parse_scene",
      [](const std::string& text, const std::string& origin) {
        return world::parseScene(text, origin).scene;
      },
      py::arg("text"), py::arg("origin") = "scene.yaml",
      "A scene from YAML (or JSON) text; `origin` names it in messages and is the base of "
      "relative map paths.");
  m.def(
      "load_map",
      [](const std::string& path) { return std::make_shared<OccupancyGrid>(world::loadMap(path)); },
      py::arg("path"), "A bare map: map_server .yaml, MovingAI .map or BARN grid .npy.");
  m.def(
      "load_barn_scene",
      [](const std::string& barn_dir, int index, double resolution) {
        world::BarnSceneConfig config;
        config.resolution = resolution;
        config.validate();
        return world::loadBarnScene(barn_dir, index, config);
      },
      py::arg("barn_dir"), py::arg("index"), py::arg("resolution") = 0.05,
      "BARN world `index` (0..299) of a BARN folder as a scene (cylinders, walls, the "
      "challenge's start and goal, reference length L).");
  m.def(
      "barn_worlds", [](const std::string& spec) { return world::parseBarnWorlds(spec); },
      py::arg("spec"), "BARN world indices of 'test', 'train', 'all' or a list 'N,M,A-B'.");
}

void bindLidar(py::module_& m) {
  py::class_<world::Lidar>(m, "Lidar", "Exact raycasting against a grid and static shapes.")
      .def(py::init([](const Scene& scene) {
             return world::Lidar(scene.lidar, scene.grid, scene.shapes);
           }),
           py::arg("scene"), "The scene's LiDAR over its grid and shapes.")
      .def(py::init([](const GridPtr& grid, const world::LidarSpec& spec) {
             return world::Lidar(spec, grid);
           }),
           py::arg("grid"), py::arg("spec") = world::LidarSpec{})
      .def_property_readonly("spec", &world::Lidar::spec)
      .def(
          "scan",
          [](const world::Lidar& lidar, const py::handle& pose) {
            const world::Pose2D p = poseFrom(pose, "Lidar.scan: pose");
            py::array_t<float> out(lidar.spec().beams);
            {
              py::gil_scoped_release release;
              lidar.scan(p, {}, std::span<float>(out.mutable_data(), out.size()));
            }
            return out;
          },
          py::arg("pose"), "Ranges (m, float32, one per beam) from the robot pose (x, y, theta).")
      .def(
          "cast_ray",
          [](const world::Lidar& lidar, const py::handle& origin, double angle) {
            const world::Pose2D o = poseFrom(origin, "Lidar.cast_ray: origin");
            return lidar.castRay({o.x, o.y}, angle);
          },
          py::arg("origin"), py::arg("angle"), "Range (m) of one ray from a world point.");

  py::class_<world::Corruption>(m, "Corruption",
                                "A seeded pipeline of sensor corruption models, from a spec "
                                "such as 'sectors:fraction=25%,k=2+noise:sigma=0.02'.")
      .def(py::init([](const std::string& spec) { return world::Corruption::parse(spec); }),
           py::arg("spec") = "")
      .def("reset", &world::Corruption::reset, py::arg("seed"),
           "Starts an episode: reseeds every stage and redraws persistent damage.")
      .def(
          "apply",
          [](world::Corruption& c, py::array_t<float, py::array::c_style> ranges,
             const world::LidarSpec& spec) {
            if (ranges.ndim() != 1 || ranges.shape(0) != spec.beams)
              throw InputError("Corruption.apply: ranges must be a float32 array of " +
                               std::to_string(spec.beams) + " beams");
            c.apply(std::span<float>(ranges.mutable_data(), ranges.size()), spec);
          },
          py::arg("ranges").noconvert(), py::arg("spec"),
          "Corrupts a float32 scan in place (no copy); dead beams read 0.")
      .def("damaged_mask", &world::Corruption::damagedMask, py::arg("spec"),
           "Beams dead this episode from episode-mode damage.")
      .def_property_readonly("empty", &world::Corruption::empty)
      .def("__str__", &world::Corruption::toString);
}

py::dict stateDict(const world::StepResult& s) {
  py::dict d;
  d["pose"] = poseTuple(s.pose);
  d["twist"] = py::make_tuple(s.twist.v, s.twist.w);
  d["scan"] = floatArray(s.scan);
  d["clean_scan"] = floatArray(s.clean_scan);
  d["collided"] = s.collided;
  d["collisions"] = s.collisions;
  d["reached_goal"] = s.reached_goal;
  d["timed_out"] = s.timed_out;
  d["done"] = s.done;
  d["time"] = s.time;
  return d;
}

void bindSimulator(py::module_& m) {
  py::class_<world::Simulator>(m, "Simulator",
                               "The headless world: kinematics, agents, corrupted LiDAR, FCL "
                               "contacts. reset/step return the state as a dict.")
      .def(py::init([](const Scene& scene, double dt, const std::string& corruption,
                       const std::string& collision_mode, bool end_at_goal) {
             world::SimulatorConfig c;
             c.dt = dt;
             c.corruption = corruption;
             c.end_at_goal = end_at_goal;
             if (collision_mode == "end_episode")
               c.collision_mode = world::CollisionMode::EndEpisode;
             else if (collision_mode == "stop_and_count")
               c.collision_mode = world::CollisionMode::StopAndCount;
             else
               throw InputError("Simulator: collision_mode " + core::quote(collision_mode) +
                                " (valid: end_episode, stop_and_count)");
             c.validate();
             return std::make_unique<world::Simulator>(scene, c);
           }),
           py::arg("scene"), py::arg("dt") = 0.1, py::arg("corruption") = "",
           py::arg("collision_mode") = "end_episode", py::arg("end_at_goal") = true)
      .def(
          "reset",
          [](world::Simulator& sim, std::uint64_t seed, const py::object& start) {
            std::optional<world::Pose2D> s;
            if (!start.is_none()) s = poseFrom(start, "Simulator.reset: start");
            return stateDict(sim.reset(seed, s));
          },
          py::arg("seed") = 0, py::arg("start") = py::none(),
          "Starts an episode at the scene's start (or `start`); returns the state.")
      .def(
          "step",
          [](world::Simulator& sim, double v, double w) {
            return stateDict(sim.step({v, w}));
          },
          py::arg("v"), py::arg("w"), "Applies the twist (m/s, rad/s) for dt; returns the state.")
      .def_property_readonly("scene", &world::Simulator::scene)
      .def_property_readonly("dt", [](const world::Simulator& s) { return s.config().dt; });
}

void bindScoring(py::module_& m) {
  using world::TrajectoryScore;
  py::class_<TrajectoryScore>(m, "TrajectoryScore", "FCL's findings along a trajectory.")
      .def_readonly("collisions", &TrajectoryScore::collisions)
      .def_property_readonly(
          "contacts",
          [](const TrajectoryScore& s) {
            py::array_t<double> out({static_cast<py::ssize_t>(s.contacts.size()), py::ssize_t{2}});
            auto v = out.mutable_unchecked<2>();
            for (std::size_t k = 0; k < s.contacts.size(); ++k) {
              v(static_cast<py::ssize_t>(k), 0) = s.contacts[k].x;
              v(static_cast<py::ssize_t>(k), 1) = s.contacts[k].y;
            }
            return out;
          })
      .def_readonly("min_clearance", &TrajectoryScore::min_clearance)
      .def_readonly("mean_clearance", &TrajectoryScore::mean_clearance)
      .def_readonly("distance", &TrajectoryScore::distance)
      .def_readonly("time", &TrajectoryScore::time)
      .def_readonly("goal_reached", &TrajectoryScore::goal_reached)
      .def_readonly("success", &TrajectoryScore::success)
      .def_readonly("timed_out", &TrajectoryScore::timed_out)
      .def_readonly("reference_length", &TrajectoryScore::reference_length)
      .def_readonly("length_ratio", &TrajectoryScore::length_ratio)
      .def_readonly("spl", &TrajectoryScore::spl)
      .def_readonly("navigation_score", &TrajectoryScore::navigation_score)
      .def_readonly("barn_score_k2", &TrajectoryScore::barn_score_k2)
      .def_readonly("barn_score_k4", &TrajectoryScore::barn_score_k4)
      .def("__repr__", [](const TrajectoryScore& s) {
        return "<hybridnav.TrajectoryScore distance " + std::to_string(s.distance) +
               " m, collisions " + std::to_string(s.collisions) + ", score " +
               std::to_string(s.navigation_score) + " %>";
      });

  m.def(
      "score",
      [](const Scene& scene, const py::array_t<double, py::array::forcecast>& trajectory,
         std::optional<double> reference) {
        const auto samples = trajectoryFrom(trajectory, "score: trajectory");
        py::gil_scoped_release release;
        return world::scoreTrajectory(scene, samples, reference);
      },
      py::arg("scene"), py::arg("trajectory"), py::arg("reference") = py::none(),
      "Scores an executed trajectory (n, 3) [t, x, y] or (n, 4) [t, x, y, theta] against the "
      "true scene with FCL; `reference` overrides the scene's optimal length (m).");
  m.def(
      "load_trajectory_csv",
      [](const std::string& path) { return trajectoryToArray(world::loadTrajectoryCsv(path)); },
      py::arg("path"), "A trajectory CSV (t, x, y[, theta]) as an array (n, 4).");
}

}  // namespace

void bindWorld(py::module_& m) {
  bindGrid(m);
  bindLidarSpec(m);
  bindScene(m);
  bindLidar(m);
  bindSimulator(m);
  bindScoring(m);
}

}  // namespace hybridnav::python
