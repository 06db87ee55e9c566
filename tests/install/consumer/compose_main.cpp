// The README's C++ quick start, as it stands there: one run of a scene under the defaults
// `hybridnav navigate` uses, a quarter of the LiDAR's view dead.
#include <cstdio>

#include "hybridnav/compose/navigation_method.hpp"
#include "hybridnav/world/scene_io.hpp"

int main(int argc, char** argv) {
  using namespace hybridnav;
  const world::Scene scene = world::loadScene(argc > 1 ? argv[1] : "data/scenes/office_01.yaml");
  compose::MethodSpec method;  // the defaults `hybridnav navigate` uses
  method.corruption = "sectors:fraction=25%,k=2";
  for (const compose::RunRow& row : compose::runNavigation({{scene, 1}}, method))
    std::printf("success %d, %.2f m driven\n", row.score.success, row.score.distance);
}
