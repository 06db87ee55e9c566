// `hybridnav env-bench`: NavEnv steps per second on one core, the rate the Python bindings'
// VecNavEnv is measured against.
#include <chrono>
#include <ctime>
#include <iostream>

#include "commands.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
#include "hybridnav/learning/training/train_config.hpp"
#include "json.hpp"
#include "limits.hpp"
#include "table.hpp"

namespace hybridnav::cli {

int runEnvBench(int argc, char** argv) {
  Args args;
  args.option("config", "training config whose env: block gives the environment")
      .option("steps", "environment steps to time", "20000")
      .option("warmup", "steps before the timing (each layout's planner caches build on first use)",
              "20000")
      .option("seed", "seed of the actions and of the first episode", "1")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  args.parse(argc, argv, 1);
  if (args.has("help")) {
    std::cout
        << "usage: hybridnav env-bench --config FILE [--steps 20000] [--warmup 20000] [--seed S] "
           "[--json]\n\n"
           "Steps the config's training environment (NavEnv: simulator, LiDAR, "
           "observation, reward)\nwith uniform random actions on this thread; an episode "
           "that ends restarts with the next\nseed (resets are timed too). Prints steps "
           "per second after --warmup untimed steps.\n\n"
        << args.help();
    return 0;
  }
  const long steps = args.getInt("steps", 1, kMaxBenchIterations);
  const long warmup = args.getInt("warmup", 0, kMaxBenchIterations);
  const std::uint64_t seed = args.getSeed("seed");
  const learning::TrainingConfig config = learning::loadTrainingConfig(args.require("config"));
  learning::EnvironmentHandle env;
  try {
    env = learning::makeEnvironment(config.env_yaml, config.base_dir);
  } catch (const core::InputError& e) {
    throw core::InputError(config.source + ": " + e.what());
  }
  learning::Environment& e = *env.train;
  core::Rng rng(seed);
  std::uint64_t episode_seed = seed;
  long episodes = 0;
  Eigen::VectorXf action(e.actionDim());
  auto run = [&](long count) {
    for (long k = 0; k < count; ++k) {
      for (Eigen::Index i = 0; i < action.size(); ++i)
        action[i] = static_cast<float>(rng.uniform(-1.0, 1.0));
      const learning::StepResult r = e.step(action);
      if (r.terminated || r.truncated) {
        e.reset(++episode_seed);
        ++episodes;
      }
    }
  };
  e.reset(episode_seed);
  run(warmup);
  episodes = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  run(steps);
  // Processor time of this (single-threaded) process: what other programs on a shared machine
  // take away from the wall-clock rate does not count.
  const double cpu_seconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (args.has("json")) {
    std::cout << Json::object()
                     .set("steps", steps)
                     .set("episodes", episodes)
                     .set("seconds", seconds)
                     .set("steps_per_s", steps / seconds)
                     .set("cpu_seconds", cpu_seconds)
                     .set("steps_per_cpu_s", steps / cpu_seconds)
                     .report()
              << '\n';
    return 0;
  }
  std::cout << "NavEnv of " << config.source << ", " << steps << " steps, " << episodes
            << " episodes ended\n";
  Table t({"what", "value", "unit"});
  t.add({"environment step", fmt("%.0f", steps / seconds), "steps/s"});
  t.add({"environment step, processor time", fmt("%.0f", steps / cpu_seconds), "steps/s"});
  t.print();
  return 0;
}

}  // namespace hybridnav::cli
