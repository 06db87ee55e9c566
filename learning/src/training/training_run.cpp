// The trainer of a config's algorithm.
#include "hybridnav/learning/training/training_run.hpp"

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/training/appo_trainer.hpp"
#include "hybridnav/learning/training/ppo_trainer.hpp"
#include "hybridnav/learning/training/td3_trainer.hpp"
#include "training/trainer_support.hpp"

namespace hybridnav::learning {

using core::InputError;

std::unique_ptr<TrainingRun> makeTrainingRun(const TrainingConfig& config,
                                             std::unique_ptr<Rollouts> rollouts) {
  detail::validated(config);
  EnvironmentHandle env = detail::buildEnvironment(config);
  switch (config.algorithm) {
    case Algorithm::Td3:
      return std::make_unique<Td3Trainer>(config, std::move(env), std::move(rollouts));
    case Algorithm::Ppo:
      return std::make_unique<PpoTrainer>(config, std::move(env), std::move(rollouts));
    case Algorithm::Appo:
      if (rollouts)
        throw InputError(config.source + ": asynchronous PPO runs its workers on threads");
      return std::make_unique<AppoTrainer>(config, std::move(env));
  }
  throw InputError(config.source + ": unknown algorithm");
}

}  // namespace hybridnav::learning
