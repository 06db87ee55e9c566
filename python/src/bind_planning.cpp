// Bindings of the global planners (by registry name) and of the navigator (a method of the
// bench composition layer: planner, controller, policy, corruption, map mode).
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "convert.hpp"
#include "hybridnav/compose/navigation_method.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/planning/planner_registry.hpp"

namespace hybridnav::python {
namespace {

using core::InputError;

struct PlanOutput {
  std::string status;
  std::vector<world::Pose2D> path;
  double cost = 0.0;
  double solve_time = 0.0;
  bool solved = false;
};

PlanOutput plan(const py::object& map, const py::handle& start, const py::handle& goal,
                const std::string& planner, std::optional<double> robot_radius,
                double clearance_margin, double time_limit, std::uint32_t seed,
                bool unknown_is_free) {
  std::shared_ptr<const world::OccupancyGrid> grid;
  double radius = 0.0;
  if (py::isinstance<world::Scene>(map)) {
    const auto& scene = map.cast<const world::Scene&>();
    grid = scene.grid;
    radius = scene.robot.footprint.boundingRadius();
  } else if (py::isinstance<world::OccupancyGrid>(map)) {
    grid = map.cast<std::shared_ptr<world::OccupancyGrid>>();
  } else {
    throw InputError("plan: map must be an OccupancyGrid or a Scene");
  }
  if (robot_radius) radius = *robot_radius;
  const world::Pose2D s = poseFrom(start, "plan: start"), g = poseFrom(goal, "plan: goal");
  planning::PlannerOptions options;
  options.unknown_is_free = unknown_is_free;
  options.seed = seed;
  planning::PlanRequest request;
  request.time_limit = time_limit;
  request.robot_radius = radius;
  request.clearance_margin = clearance_margin;
  request.validate();
  auto p = planning::makePlanner(planner, grid, options);
  planning::PlanResult r;
  {
    py::gil_scoped_release release;
    r = p->plan(s, g, request);
  }
  return {std::string(planning::toString(r.status)), std::move(r.path), r.cost, r.solve_time_s,
          r.solved()};
}

struct NavigationRun {
  planning::NavigationResult result;
  compose::RunRow row;
};

compose::MethodSpec methodSpec(const std::string& planner, const std::string& controller,
                               const std::string& policy, const std::string& corruption,
                               const std::string& map, bool fill_dead_beams, bool track_obstacles,
                               double margin, bool safety_filter, const std::string& robot) {
  compose::MethodSpec spec;
  spec.planner = planner;
  spec.controller = controller;
  spec.policy = policy;
  spec.corruption = corruption;
  if (map == "known")
    spec.map = planning::MapMode::Known;
  else if (map == "unknown")
    spec.map = planning::MapMode::Unknown;
  else
    throw InputError("Navigator: map " + core::quote(map) + " (valid: known, unknown)");
  spec.fill_dead_beams = fill_dead_beams;
  spec.track_obstacles = track_obstacles;
  spec.margin = margin;
  spec.safety_filter = safety_filter;
  spec.robot = robot;
  spec.validate();
  return spec;
}

void bindNavigationRun(py::module_& m) {
  py::class_<NavigationRun>(m, "NavigationRun", "One navigation run and its FCL score.")
      .def_property_readonly("reached_goal",
                             [](const NavigationRun& r) { return r.result.reached_goal; })
      .def_property_readonly("timed_out", [](const NavigationRun& r) { return r.result.timed_out; })
      .def_property_readonly("collisions",
                             [](const NavigationRun& r) { return r.result.collisions; })
      .def_property_readonly("replans", [](const NavigationRun& r) { return r.result.replans; })
      .def_property_readonly("recoveries",
                             [](const NavigationRun& r) { return r.result.recoveries; })
      .def_property_readonly("first_plan_status",
                             [](const NavigationRun& r) {
                               return std::string(planning::toString(r.result.first_plan_status));
                             })
      .def_property_readonly(
          "trajectory",
          [](const NavigationRun& r) { return trajectoryToArray(r.result.trajectory); },
          "float64 (n, 4) [t, x, y, theta]")
      .def_property_readonly(
          "twists",
          [](const NavigationRun& r) {
            py::array_t<double> out(
                {static_cast<py::ssize_t>(r.result.twists.size()), py::ssize_t{2}});
            auto v = out.mutable_unchecked<2>();
            for (std::size_t k = 0; k < r.result.twists.size(); ++k) {
              v(static_cast<py::ssize_t>(k), 0) = r.result.twists[k].v;
              v(static_cast<py::ssize_t>(k), 1) = r.result.twists[k].w;
            }
            return out;
          })
      .def_property_readonly("path",
                             [](const NavigationRun& r) { return posesToArray(r.result.path); })
      .def_property_readonly(
          "first_path", [](const NavigationRun& r) { return posesToArray(r.result.first_path); })
      .def_property_readonly(
          "waypoints", [](const NavigationRun& r) { return posesToArray(r.result.waypoints); })
      .def_property_readonly("score", [](const NavigationRun& r) { return r.row.score; })
      .def_property_readonly("wall_time", [](const NavigationRun& r) { return r.row.wall_time_s; });
}

}  // namespace

void bindPlanning(py::module_& m) {
  py::class_<PlanOutput>(m, "PlanResult", "A planned path and how it was found.")
      .def_readonly("status", &PlanOutput::status,
                    "exact, approximate, start_occupied, goal_occupied, out_of_bounds, no_path, "
                    "timeout or cancelled")
      .def_property_readonly(
          "path", [](const PlanOutput& p) { return posesToArray(p.path); },
          "float64 (n, 3) [x, y, theta], start first")
      .def_readonly("cost", &PlanOutput::cost, "path length (m)")
      .def_readonly("solve_time", &PlanOutput::solve_time, "wall-clock time (s)")
      .def_readonly("solved", &PlanOutput::solved)
      .def("__bool__", [](const PlanOutput& p) { return p.solved; })
      .def("__repr__", [](const PlanOutput& p) {
        return "<hybridnav.PlanResult " + p.status + ", " + std::to_string(p.path.size()) +
               " poses, cost " + std::to_string(p.cost) + " m>";
      });
  m.def("plan", &plan, py::arg("map"), py::arg("start"), py::arg("goal"),
        py::arg("planner") = planning::kDefaultPlanner, py::arg("robot_radius") = py::none(),
        py::arg("clearance_margin") = 0.0, py::arg("time_limit") = 1.0, py::arg("seed") = 1,
        py::arg("unknown_is_free") = false,
        "Plans from start to goal ((x, y[, theta]), m) on an OccupancyGrid or a Scene with a "
        "planner of the registry (planner_names()). The path keeps robot_radius (default: the "
        "scene's robot, 0 on a bare grid) plus clearance_margin free. Expected failures are "
        "statuses; an unknown planner name raises InputError.");
  m.def("planner_names", &planning::plannerNames, "Every name plan() accepts.");
  m.def("controller_names", &compose::controllerNames, "Every local controller Navigator accepts.");

  bindNavigationRun(m);

  // The keyword defaults of Navigator: the one table of method defaults (compose::MethodSpec).
  const compose::MethodSpec kMethod;
  py::class_<compose::MethodSpec>(m, "Navigator",
                                  "A navigation method: global planner, local controller (with "
                                  "its policy), sensor damage, map mode, dead-beam repair. "
                                  "run(scene, seed) drives the scene as `hybridnav navigate` does.")
      .def(py::init(&methodSpec), py::arg("planner") = kMethod.planner,
           py::arg("controller") = kMethod.controller, py::arg("policy") = "",
           py::arg("corruption") = kMethod.corruption, py::arg("map") = "known",
           py::arg("fill_dead_beams") = kMethod.fill_dead_beams,
           py::arg("track_obstacles") = kMethod.track_obstacles, py::arg("margin") = kMethod.margin,
           py::arg("safety_filter") = kMethod.safety_filter, py::arg("robot") = kMethod.robot,
           "controller 'policy' runs the learned policy in the file whatever trained it; 'td3' "
           "and 'ppo' refuse a file of the other algorithm. policy '' takes the robot's shipped "
           "default (data/policies/td3_clean.safetensors; with robot 'jackal' "
           "td3_jackal, or ppo_jackal_conv for 'ppo'); map 'known' or 'unknown'.")
      .def_readonly("planner", &compose::MethodSpec::planner)
      .def_readonly("controller", &compose::MethodSpec::controller)
      .def_readonly("corruption", &compose::MethodSpec::corruption)
      .def(
          "run",
          [](const compose::MethodSpec& spec, const world::Scene& scene, std::uint64_t seed) {
            NavigationRun run;
            py::gil_scoped_release release;
            compose::runNavigation(
                {{scene, seed}}, spec,
                [&](std::size_t, const world::Scene&, const planning::NavigationResult& result,
                    const compose::RunRow& row) {
                  run.result = result;
                  run.row = row;
                });
            return run;
          },
          py::arg("scene"), py::arg("seed") = 0,
          "Drives the scene from start to goal; returns the run with its FCL score.");
}

}  // namespace hybridnav::python
