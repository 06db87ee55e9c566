// Private: one layout of a NavEnv scene pool.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "hybridnav/learning/envs/nav_env.hpp"
#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/world/simulator.hpp"

namespace hybridnav::learning {

/// One layout with its simulator and the cells where the robot fits.
struct NavEnv::Pooled {
  world::Scene scene;
  std::unique_ptr<world::Simulator> sim;
  std::unique_ptr<planning::GridPlanner> planner;
  std::vector<std::uint32_t> free_cells;  // cells whose centre keeps radius + margin free
  std::vector<int> component;             // 8-connected component of each free cell, or -1
  world::SimulatorConfig sim_config;      // to rebuild sim with unseen obstacles
  std::vector<world::Shape> shapes;       // the scene's own static shapes
};

}  // namespace hybridnav::learning
