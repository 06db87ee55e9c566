// Office: cross a generated office floor (rooms, doors, furniture) with the shipped TD3 policy
// tracking a path of the default planner (RRT-Connect guided by A*), the LiDAR missing a quarter
// of its field of view.
#include <exception>
#include <iostream>

#include "example_support.hpp"

int main(int argc, char** argv) try {
  return hybridnav::examples::runDamagedSensorExample("office_01", argc, argv);
} catch (const std::exception& e) {
  std::cerr << "office: " << e.what() << '\n';
  return 2;
}
