#include "commands.hpp"

#include "hybridnav/compose/navigation_method.hpp"

namespace hybridnav::cli {

std::string joinedControllerNames() {
  std::string list;
  for (const std::string& n : compose::controllerNames()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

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
      {"explore", "map an unknown scene from frontier to frontier, write the OctoMap", runExplore},
      {"train", "train a TD3 or PPO policy (config file or built-in pendulum), checkpoints, resume",
       runTrain},
      {"eval", "evaluate a policy file on a config's environment (held-out seeds)", runEval},
      {"train-predictor", "train a damaged-sector predictor by supervision in NavEnv",
       runTrainPredictor},
      {"td3-bench", "TD3 gradient updates per second at given network sizes", runTd3Bench},
      {"gemm-bench", "the float GEMM kernels on the TD3 update's products, GFLOP/s", runGemmBench},
      {"env-bench", "navigation environment steps per second on one core", runEnvBench},
      {"study", "the papers' experiments, one command each with a table (and a picture)", runStudy},
      {"plot", "a training curve from a training log, or navigation summaries as bars", runPlot},
      {"soak", "long simulator and navigation runs, resident memory start/peak/end", runSoak},
  };
}

}  // namespace hybridnav::cli
