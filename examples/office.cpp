// Office: cross a generated office floor (rooms, doors, furniture) with the shipped TD3 policy
// tracking a Theta* path, the LiDAR missing a quarter of its field of view.
#include <exception>
#include <iostream>

#include "example_support.hpp"
#include "hybridnav/world/scene_io.hpp"

int main(int argc, char** argv) try {
  using namespace hybridnav;
  const world::Scene scene = world::loadScene(examples::dataDir() / "scenes" / "office_01.yaml");
  learning::Td3Controller td3 = examples::shippedController(scene);
  world::SimulatorConfig sim;
  sim.collision_mode = world::CollisionMode::StopAndCount;
  sim.corruption = "sectors:fraction=25%,k=2";
  planning::NavigatorConfig nav;
  nav.waypoints = {1.5, 0.6};
  return examples::driveAndReport(scene, td3, sim, nav, argc > 1 ? argv[1] : "office.png");
} catch (const std::exception& e) {
  std::cerr << "office: " << e.what() << '\n';
  return 2;
}
