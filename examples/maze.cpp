// Maze: thread a perfect maze of 1.2 m corridors with the shipped TD3 policy tracking a
// path of the default planner (RRT-Connect guided by A*), the LiDAR missing a quarter of its
// field of view.
#include <exception>
#include <iostream>

#include "example_support.hpp"

int main(int argc, char** argv) try {
  return hybridnav::examples::runDamagedSensorExample("maze_01", argc, argv);
} catch (const std::exception& e) {
  std::cerr << "maze: " << e.what() << '\n';
  return 2;
}
