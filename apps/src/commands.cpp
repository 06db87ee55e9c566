#include "commands.hpp"

namespace hybridnav::cli {

std::vector<Command> allCommands() {
  return {
      {"scene", "summary of a scene or bare map (size, free fraction, obstacles, clearance)",
       runScene},
      {"render", "picture of a scene with one LiDAR scan (PNG and/or SVG)", runRender},
      {"sim-bench", "simulator and LiDAR throughput against OctoMap castRay", runSimBench},
      {"plan", "one global plan on a scene or map: status, length, time, picture", runPlan},
      {"plan-bench", "planners x MovingAI or BARN scenarios: success, time, length ratio",
       runPlanBench},
      {"navigate", "plan, track with a local controller, score what was driven", runNavigate},
      {"score", "score any trajectory CSV against a scene with FCL", runScore},
  };
}

}  // namespace hybridnav::cli
