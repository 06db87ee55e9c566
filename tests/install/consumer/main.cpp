#include <cmath>
#include <cstdio>

#include "hybridnav/world/diff_drive.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

int main() {
  using namespace hybridnav::world;
  const OccupancyGrid grid(20, 10, 0.5);
  const Pose2D p = integrateUnicycle({0, 0, 0}, {1.0, 1.0}, kPi / 2);
  const bool ok = grid.counts().free == 200 && std::abs(p.x - 1.0) < 1e-9;
  std::printf("consumer: %s\n", ok ? "ok" : "wrong");
  return ok ? 0 : 1;
}
