// BARN: one world of the BARN benchmark (Perille et al. 2020) under the challenge protocol
// (start, goal 10 m ahead, 1 m success radius, 100 s), with the shipped TD3 policy tracking a
// path of the default planner (RRT-Connect guided by A*). Usage: barn [INDEX [BARN_DIR [PNG]]];
// BARN_DIR defaults to ../shared/data/barn.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "example_support.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/world/barn.hpp"

int main(int argc, char** argv) try {
  using namespace hybridnav;
  int index = 0;
  if (argc > 1) {
    const std::vector<int> worlds = world::parseBarnWorlds(argv[1], "INDEX");
    if (worlds.size() != 1)
      throw core::InputError(std::string("INDEX: one BARN world, got '") + argv[1] + "'");
    index = worlds.front();
  }
  const std::filesystem::path dir = argc > 2 ? argv[2] : HYBRIDNAV_SHARED_DATA_DIR "/barn";
  const world::Scene scene = world::loadBarnScene(dir, index);
  compose::MethodSpec method = examples::shippedMethod();
  method.margin = 0.05;  // BARN's gaps are narrow
  return examples::driveAndReport(scene, method,
                                  argc > 3 ? argv[3] : "barn_" + std::to_string(index) + ".png");
} catch (const std::exception& e) {
  std::cerr << "barn: " << e.what() << '\n';
  return 2;
}
