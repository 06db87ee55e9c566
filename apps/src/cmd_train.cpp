// `hybridnav train`, `hybridnav eval` and `hybridnav train-predictor`: training runs, evaluation
// of policy files, and the damaged-sector predictor.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/buffers/mpi_rollouts.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
#include "hybridnav/learning/envs/sector_predictor.hpp"
#include "hybridnav/learning/limits.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/learning/training/evaluation.hpp"
#include "hybridnav/learning/training/td3_trainer.hpp"
#include "hybridnav/learning/training/train_config.hpp"
#include "hybridnav/learning/training/training_run.hpp"
#include "hybridnav/nn/blas.hpp"
#include "json.hpp"
#include "limits.hpp"
#include "table.hpp"

namespace hybridnav::cli {
namespace {

using learning::Evaluation;

Json evaluationJson(const Evaluation& e) {
  return Json::object()
      .set("episodes", e.episodes)
      .set("mean_return", e.mean_return)
      .set("std_return", e.std_return)
      .set("success_rate", e.success_rate)
      .set("collision_rate", e.collision_rate)
      .set("timeout_rate", e.timeout_rate)
      .set("mean_length", e.mean_length);
}

void printEvaluation(const Evaluation& e) {
  Table t({"episodes", "mean return", "std", "success", "collision", "timeout", "mean length"});
  t.add({std::to_string(e.episodes), fmt("%.2f", e.mean_return), fmt("%.2f", e.std_return),
         fmt("%.1f %%", 100 * e.success_rate), fmt("%.1f %%", 100 * e.collision_rate),
         fmt("%.1f %%", 100 * e.timeout_rate), fmt("%.1f", e.mean_length)});
  t.print();
}

/// The training run's progress (steps, ETA from the pace after the warm-up) with the last
/// episode statistics and evaluation appended.
class TrainProgress {
 public:
  TrainProgress(long total, long warmup) : progress_("train", total, "steps") {
    progress_.setWarmup(warmup);
  }

  void operator()(const learning::TrainerStatus& s) {
    std::string detail;
    if (s.mean_return)
      detail = fmt(" | %lld episodes, return %.1f, success %.0f %%, collision %.0f %%",
                   static_cast<long long>(s.episodes), *s.mean_return, 100 * s.success_rate,
                   100 * s.collision_rate);
    if (s.evaluation)
      last_eval_ = fmt(" | eval return %.1f, success %.0f %%", s.evaluation->mean_return,
                       100 * s.evaluation->success_rate);
    progress_.update(static_cast<long>(s.step), detail + last_eval_);
    if (s.step >= s.total_steps) progress_.finish();
  }

 private:
  Progress progress_;
  std::string last_eval_;
};

/// Output paths of the config file (trainer.checkpoint, trainer.log) are checked like the
/// options before the run, so no training is lost to an unwritable path at its end.
void requireConfigOutput(const std::filesystem::path& file, const std::string& field,
                         const std::string& source) {
  if (file.empty()) return;
  if (const auto problem = outputFileProblem(file))
    throw core::InputError(source + ": " + field + ": " + *problem);
}

}  // namespace

namespace {

Args trainArgs() {
  Args args;
  args.option("config", "training config YAML (td3:, trainer:, env: blocks)")
      .option("env",
              "built-in config instead of --config: pendulum (RL Zoo settings: TD3 20000 "
              "steps, or PPO 100000 steps with --algo ppo)")
      .option("algo",
              "td3, ppo or appo (default: the config's; with --env pendulum: td3; appo runs "
              "the PPO settings on a worker per environment copy)")
      .option("out", "policy file to write (safetensors); required with --config")
      .option("steps", "total environment steps (overrides trainer.steps)")
      .option("seed", "seed of the run (overrides trainer.seed)")
      .option("resume", "continue exactly from this checkpoint")
      .option("init", "fine-tune from this policy (actor) or checkpoint (actor and critics)")
      .option("checkpoint", "checkpoint file to write (default with --resume: that file)")
      .option("checkpoint-every",
              "steps between checkpoints (overrides trainer.checkpoint_every; 0: at the end)")
      .option("log", "CSV training log (overrides trainer.log)")
      .option("workers",
              "threads that step the environment copies (trainer.envs) and compute the "
              "gradient chunks (td3.gradient_chunks); the result is the same for any number "
              "(overrides trainer.workers). 'mpi': the copies on ranks 1..K-1 of "
              "mpirun -n K, the learner on rank 0 (the same result as threads)")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  args.exclusive("resume", "init");
  return args;
}

/// The run's config: --config or the built-in --env, with the command line's overrides.
learning::TrainingConfig trainingConfigOf(const Args& args) {
  if (args.has("config") == args.has("env"))
    throw UsageError("give exactly one of --config or --env");
  learning::TrainingConfig config;
  std::optional<learning::Algorithm> algo;
  if (args.has("algo")) {
    try {
      algo = learning::parseAlgorithm(args.get("algo"), "--algo");
    } catch (const core::InputError& e) {
      throw UsageError(e.what());
    }
  }
  if (args.has("config")) {
    if (!args.has("out")) throw UsageError("missing required option --out (the policy file)");
    config = learning::loadTrainingConfig(args.get("config"));
    if (algo && *algo != config.algorithm)
      throw UsageError("--algo " + args.get("algo") + ": the config trains " +
                       learning::algorithmName(config.algorithm));
  } else {
    if (args.get("env") != "pendulum")
      throw UsageError("--env: unknown built-in environment " + core::quote(args.get("env")) +
                       " (built-in: pendulum; other environments need --config)");
    config = algo && *algo != learning::Algorithm::Td3 ? learning::pendulumPpoTrainingConfig()
                                                       : learning::pendulumTrainingConfig();
    if (algo) config.algorithm = *algo;
  }
  if (args.has("steps")) config.trainer.steps = args.getInt("steps", 1, learning::kMaxTrainSteps);
  if (args.has("seed")) config.trainer.seed = args.getSeed("seed");
  if (args.has("log")) config.trainer.log = args.get("log");
  const bool mpi = args.get("workers") == "mpi";
  if (args.has("workers") && !mpi)
    config.trainer.workers = static_cast<int>(args.getInt("workers", 1, learning::kMaxWorkers));
  if (args.has("checkpoint")) {
    config.trainer.checkpoint = args.get("checkpoint");
  } else if (args.has("resume")) {
    config.trainer.checkpoint = args.get("resume");
  }
  requireConfigOutput(config.trainer.checkpoint, "trainer.checkpoint", config.source);
  requireConfigOutput(config.trainer.log, "trainer.log", config.source);
  if (args.has("checkpoint-every"))
    config.trainer.checkpoint_every = args.getInt("checkpoint-every", 0, 1'000'000'000);
  removeStaleTemporaries(args, {"out"});  // the trainer cleans up its checkpoint and log
  if (config.algorithm == learning::Algorithm::Td3 &&
      config.trainer.steps <= config.td3.warmup_steps)
    std::cerr << "hybridnav train: warning: " << config.trainer.steps
              << " steps do not pass the TD3 warm-up of " << config.td3.warmup_steps
              << " random-action steps (td3.warmup_steps): no gradient update will run, and the "
                 "policy written is the untrained actor\n";

  return config;
}

Json trainJson(const Args& args, const learning::TrainingConfig& config,
               const learning::TrainerResult& result) {
  const Evaluation& e = result.final_eval;
  return Json::object()
      .set("policy", args.has("out") ? Json(args.get("out")) : Json())
      .set("steps", static_cast<long>(result.steps))
      .set("updates", static_cast<long>(result.updates))
      .set("episodes", static_cast<long>(result.episodes))
      .set("algorithm", learning::algorithmName(config.algorithm))
      .set("seed", static_cast<unsigned long long>(config.trainer.seed))
      .set("seconds", result.seconds)
      .set("mean_return", e.mean_return)
      .set("std_return", e.std_return)
      .set("eval_episodes", e.episodes)
      .set("final_eval", evaluationJson(e));
}

}  // namespace

int runTrain(int argc, char** argv) {
  Args args = trainArgs();
  args.parse(argc, argv, 1);
  args.requireOutputFolders({"out", "checkpoint", "log"});
  if (args.has("help")) {
    std::cout << "usage: hybridnav train --config FILE --out POLICY [--steps N] [--seed S]\n"
                 "           [--resume CKPT | --init POLICY] [--checkpoint CKPT] "
                 "[--checkpoint-every N]\n           [--log CSV] [--json]\n"
                 "       hybridnav train --env pendulum [--steps 20000] [--seed S] [--json]\n\n"
                 "Trains a policy with TD3 (or PPO / asynchronous PPO: --algo, the config's "
                 "algorithm:).\nTD3: warm-up with random actions, then exploration noise and "
                 "gradient\nupdates; deterministic evaluations on held-out seeds; progress on "
                 "stderr. Prints the final\nevaluation (mean return of trainer.eval_episodes "
                 "deterministic episodes).\n\n"
              << args.help();
    return 0;
  }
  const learning::TrainingConfig config = trainingConfigOf(args);
  const bool mpi = args.get("workers") == "mpi";
  std::optional<learning::MpiSession> session;
  std::unique_ptr<learning::Rollouts> rollouts;
  if (mpi) {
    if (config.algorithm == learning::Algorithm::Appo)
      throw UsageError("--workers mpi: asynchronous PPO runs its workers on threads");
    session.emplace(nullptr, nullptr);
    if (session->size() < 2)
      throw UsageError("--workers mpi needs mpirun -n K with K >= 2 (rollouts on ranks 1..K-1)");
    if (session->rank() > 0) {  // a rollout rank: serve rank 0 until it is done
      learning::EnvironmentHandle env = learning::makeEnvironment(config.env_yaml, config.base_dir);
      learning::serveMpiRollouts(config.trainer.envs, env.make_train);
      return 0;
    }
    const learning::EnvironmentDims dims = learning::environmentDims(config.env_yaml);
    rollouts =
        std::make_unique<learning::MpiRollouts>(config.trainer.envs, dims.observation, dims.action);
  }
  const std::unique_ptr<learning::TrainingRun> trainer =
      learning::makeTrainingRun(config, std::move(rollouts));
  if (args.has("init")) trainer->init(args.get("init"));
  if (args.has("resume")) trainer->resume(args.get("resume"));
  TrainProgress progress(static_cast<long>(config.trainer.steps),
                         config.algorithm == learning::Algorithm::Td3
                             ? static_cast<long>(config.td3.warmup_steps)
                             : 0);
  const learning::TrainerResult result = trainer->run(std::ref(progress));
  if (args.has("out")) trainer->savePolicy(args.get("out"));

  if (args.has("json")) {
    std::cout << trainJson(args, config, result).report() << '\n';
    return 0;
  }
  const Evaluation& e = result.final_eval;
  std::cout << fmt("trained %lld steps (%lld updates, %lld episodes) in %.1f s, seed %llu\n",
                   static_cast<long long>(result.steps), static_cast<long long>(result.updates),
                   static_cast<long long>(result.episodes), result.seconds,
                   static_cast<unsigned long long>(config.trainer.seed))
            << "final evaluation on held-out seeds:\n";
  printEvaluation(e);
  if (args.has("out")) std::cout << "policy: " << args.get("out") << '\n';
  return 0;
}

int runEval(int argc, char** argv) {
  Args args;
  args.option("policy", "policy file (or a training checkpoint)")
      .option("config", "training config whose env: block gives the evaluation environment")
      .option("episodes", "deterministic episodes", "100")
      .option("seed", "seed of the first episode (episode e uses seed + e; held out from 1e9)",
              "1000000000")
      .option("corruption",
              "damage every episode's sensor with this spec (none: never), "
              "instead of the config's corruption block")
      .option("predictor", "with --fill predictor: the sector predictor file (train-predictor)")
      .option("fill",
              "dead beams reach the policy as 0 (none), filled from the episode's earlier "
              "scans (memory) or by a sector predictor (predictor); default: the config's "
              "env.corruption.fill")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  args.parse(argc, argv, 1);
  if (args.has("help")) {
    std::cout << "usage: hybridnav eval --policy P --config FILE [--episodes N] [--seed S] "
                 "[--corruption SPEC] [--fill none|memory|predictor] [--predictor FILE] "
                 "[--json]\n\nRuns the policy's "
                 "deterministic action on the evaluation environment of the config's env:\n"
                 "block; the policy's observation/action spec must match it.\n\n"
              << args.help();
    return 0;
  }
  const std::string policy_path = args.require("policy");
  const long episodes = args.getInt("episodes", 1, learning::kMaxEvalEpisodes);
  const std::uint64_t seed = args.getSeed("seed");
  if (args.has("predictor") && args.get("fill") != "predictor")
    throw UsageError("option --predictor needs --fill predictor (it is read only then)");
  const learning::TrainingConfig config = learning::loadTrainingConfig(args.require("config"));
  learning::EnvironmentHandle env;
  try {
    std::string env_yaml = args.has("corruption")
                               ? learning::withCorruption(config.env_yaml, args.get("corruption"))
                               : config.env_yaml;
    if (args.has("fill"))
      env_yaml = learning::withDeadBeamFill(env_yaml, args.get("fill"), args.get("predictor"));
    env = learning::makeEnvironment(env_yaml, config.base_dir);
  } catch (const core::InputError& e) {
    throw core::InputError(config.source + ": " + e.what());
  }
  learning::LoadedPolicy policy = learning::loadPolicy(policy_path);
  learning::requireSpec(policy, env.spec_json);
  Progress progress("eval", static_cast<long>(episodes), "episodes");
  const Evaluation e = learning::evaluate(policy.actor, *env.eval, static_cast<int>(episodes), seed,
                                          [&progress](int done, int total) {
                                            progress.update(done, static_cast<long>(total));
                                            if (done == total) progress.finish();
                                          });
  if (args.has("json")) {
    std::cout << evaluationJson(e)
                     .set("policy", policy_path)
                     .set("seed", static_cast<unsigned long long>(seed))
                     .set("corruption", args.has("corruption") ? args.get("corruption") : "config")
                     .set("fill", args.has("fill") ? args.get("fill") : "config")
                     .report()
              << '\n';
    return 0;
  }
  std::cout << "policy " << policy_path << ", seeds " << seed << ".." << seed + episodes - 1
            << '\n';
  printEvaluation(e);
  return 0;
}

int runTrainPredictor(int argc, char** argv) {
  Args args;
  args.option("config", "training config whose env: block damages some episodes")
      .option("policy", "the policy that drives while the scans are collected")
      .option("out", "predictor file to write (safetensors)")
      .option("steps", "damaged scans to collect for training (and as many held out)", "60000")
      .option("epochs", "passes over the collected scans", "20")
      .option("seed", "seed of the collection and the training", "1")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  args.parse(argc, argv, 1);
  args.requireOutputFolders({"out"});
  if (args.has("help")) {
    std::cout << "usage: hybridnav train-predictor --config FILE --policy P --out PREDICTOR "
                 "[--steps N] [--json]\n\nTrains a damaged-sector predictor by supervision: "
                 "drives the policy in the config's\nenvironment, collects every damaged scan "
                 "with its clean twin, fits a small MLP from the live\nbeams and the scan "
                 "memory to the clean bins, and scores it against the memory on held-out\n"
                 "episodes. Use it with eval --fill predictor --predictor FILE or "
                 "env.corruption.fill: predictor.\n\n"
              << args.help();
    return 0;
  }
  const std::string out = args.require("out");
  args.requireOutputFolders({"out"});
  const learning::TrainingConfig config = learning::loadTrainingConfig(args.require("config"));
  learning::LoadedPolicy policy = learning::loadPolicy(args.require("policy"));
  learning::SectorPredictorConfig pc;
  pc.epochs = static_cast<int>(args.getInt("epochs", 1, 10'000));
  learning::PredictorReport report;
  const learning::SectorPredictor p = learning::trainSectorPredictor(
      policy.actor, config.env_yaml, config.base_dir, args.getInt("steps", 1, 100'000'000), pc,
      args.getSeed("seed"), &report);
  p.save(out);
  if (args.has("json")) {
    std::cout << Json::report(nlohmann::json{{"predictor", out},
                                             {"train_samples", report.train_samples},
                                             {"test_samples", report.test_samples},
                                             {"live_only_mse", report.live_only_mse},
                                             {"memory_mse", report.memory_mse},
                                             {"predictor_mse", report.predictor_mse}})
              << '\n';
    return 0;
  }
  std::cout << "trained on " << report.train_samples << " damaged scans, scored on "
            << report.test_samples << " held out\n";
  Table t({"dead bins from", "mean squared error (range / range_scale)"});
  t.add({"live beams only", fmt("%.4f", report.live_only_mse)});
  t.add({"scan memory", fmt("%.4f", report.memory_mse)});
  t.add({"predictor", fmt("%.4f", report.predictor_mse)});
  t.print();
  std::cout << "predictor: " << out << '\n';
  return 0;
}

}  // namespace hybridnav::cli
