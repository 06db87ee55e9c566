// Crowd: cross an open hall among walking pedestrians (social force) and patrolling carts
// with the shipped TD3 policy; the agents are not on the map, the policy sees them on its LiDAR.
#include <exception>
#include <iostream>

#include "example_support.hpp"
#include "hybridnav/world/scene_io.hpp"

int main(int argc, char** argv) try {
  using namespace hybridnav;
  const world::Scene scene = world::loadScene(examples::dataDir() / "scenes" / "crowd_01.yaml");
  return examples::driveAndReport(scene, examples::shippedMethod(),
                                  argc > 1 ? argv[1] : "crowd.png");
} catch (const std::exception& e) {
  std::cerr << "crowd: " << e.what() << '\n';
  return 2;
}
