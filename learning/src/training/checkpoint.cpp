// Td3Trainer checkpoints (save, exact resume) and fine-tuning from a policy or checkpoint.
#include <bit>
#include <cstring>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/learning/training/td3_trainer.hpp"
#include "hybridnav/learning/training/train_config.hpp"
#include "hybridnav/nn/json.hpp"
#include "hybridnav/nn/network_io.hpp"
#include "hybridnav/nn/safetensors.hpp"
#include "training/checkpoint_io.hpp"
#include "training/trainer_support.hpp"

namespace hybridnav::learning {

using core::InputError;

using detail::addAdam;
using detail::addRng;
using detail::addScalar;
using detail::readAdam;
using detail::readRng;
using detail::readScalar;
using detail::stringOf;

namespace {

std::string critic(int k) {
  return "critic" + std::to_string(k);
}

/// The first n columns of a column-major matrix as an [n, rows] row-major tensor.
void addColumns(nn::SafeTensors& st, const std::string& name, const Eigen::MatrixXf& m,
                std::int64_t n) {
  st.add<float>(name, {n, m.rows()},
                std::span<const float>(m.data(), static_cast<std::size_t>(n * m.rows())));
}

Eigen::MatrixXf readColumns(const nn::SafeTensors& st, const std::string& name, Eigen::Index rows,
                            std::int64_t n, std::int64_t capacity) {
  const std::vector<float> v = st.read<float>(name, {n, rows});
  Eigen::MatrixXf m = Eigen::MatrixXf::Zero(rows, capacity);
  m.leftCols(n) = Eigen::Map<const Eigen::MatrixXf>(v.data(), rows, n);
  return m;
}

}  // namespace

void Td3Trainer::saveCheckpoint(const std::filesystem::path& path) const {
  nn::SafeTensors st;
  nn::addNetwork(st, "actor", agent_.actor());
  nn::addNetwork(st, "actor_target", agent_.actorTarget());
  for (int k = 0; k < agent_.numCritics(); ++k) {
    nn::addNetwork(st, critic(k), agent_.critic(k));
    nn::addNetwork(st, critic(k) + "_target", agent_.criticTarget(k));
  }
  addAdam(st, "adam.actor", agent_.actorOptimizer());
  for (int k = 0; k < agent_.numCritics(); ++k)
    addAdam(st, "adam." + critic(k), agent_.criticOptimizer(k));
  addScalar<std::int64_t>(st, "agent.updates", agent_.updates());
  addRng(st, "rng.agent", agent_.rng());
  addRng(st, "rng.sample", sample_rng_);

  const std::int64_t n = buffer_.size();
  addColumns(st, "buffer.obs", buffer_.observations(), n);
  addColumns(st, "buffer.action", buffer_.actions(), n);
  st.add<float>("buffer.reward", {n},
                std::span<const float>(buffer_.rewards().data(), static_cast<std::size_t>(n)));
  addColumns(st, "buffer.next_obs", buffer_.nextObservations(), n);
  st.add<std::uint8_t>(
      "buffer.terminated", {n},
      std::span<const std::uint8_t>(buffer_.terminatedFlags().data(), static_cast<std::size_t>(n)));
  st.add<std::uint8_t>(
      "buffer.truncated", {n},
      std::span<const std::uint8_t>(buffer_.truncatedFlags().data(), static_cast<std::size_t>(n)));
  addScalar<std::int64_t>(st, "buffer.position", buffer_.position());
  addScalar<std::int64_t>(st, "buffer.capacity", buffer_.capacity());

  addScalar<std::int64_t>(st, "trainer.step", step_);
  addScalar<std::int64_t>(st, "trainer.episodes", episodes_);
  addScalar<std::uint8_t>(st, "trainer.from_policy", from_policy_ ? 1 : 0);
  slots_.save(st);
  detail::addRunState(st, *env_.eval, window_);
  st.add<double>("log.sums", {3},
                 std::vector<double>{log_sums_.q, log_sums_.critic_loss, log_sums_.actor_loss});
  st.add<std::int64_t>("log.counts", {2},
                       std::vector<std::int64_t>{log_sums_.updates, log_sums_.actor_updates});

  st.setMetadata("format", "pt");
  st.setMetadata("kind", "checkpoint");
  st.setMetadata("architecture", nn::architectureJson(agent_.actor()));
  st.setMetadata("critic_architecture", nn::architectureJson(agent_.critic(0)));
  st.setMetadata("spec", env_.spec_json);
  st.setMetadata("config", trainingConfigJson(config_));
  st.setMetadata("td3", td3ConfigJson(config_.td3));
  st.save(path);
}

void Td3Trainer::resume(const std::filesystem::path& path) {
  const nn::SafeTensors st = nn::SafeTensors::load(path);
  const std::string where = path.string();
  if (st.metadataValue("kind") != "checkpoint")
    throw InputError(where + ": not a training checkpoint (metadata 'kind' is not 'checkpoint')");
  detail::requireSameJson(st.requireMetadata("spec"), env_.spec_json, where, "environment", "spec",
                          "checkpoint", "environment");
  detail::requireSameJson(st.requireMetadata("td3"), td3ConfigJson(config_.td3), where,
                          "td3 configuration", "td3", "checkpoint", "config");

  nn::readNetwork(st, "actor", agent_.actor());
  nn::readNetwork(st, "actor_target", agent_.actorTarget());
  for (int k = 0; k < agent_.numCritics(); ++k) {
    nn::readNetwork(st, critic(k), agent_.critic(k));
    nn::readNetwork(st, critic(k) + "_target", agent_.criticTarget(k));
  }
  readAdam(st, "adam.actor", agent_.actorOptimizer());
  for (int k = 0; k < agent_.numCritics(); ++k)
    readAdam(st, "adam." + critic(k), agent_.criticOptimizer(k));
  agent_.setUpdates(readScalar<std::int64_t>(st, "agent.updates"));
  readRng(st, "rng.agent", agent_.rng());
  readRng(st, "rng.sample", sample_rng_);

  const std::int64_t capacity = buffer_.capacity();
  if (readScalar<std::int64_t>(st, "buffer.capacity") != capacity)
    throw InputError(where + ": replay buffer capacity differs from td3.buffer_size");
  const std::vector<std::int64_t>& obs_shape = st.require("buffer.obs").shape;
  const std::int64_t n = obs_shape.empty() ? -1 : obs_shape[0];
  if (n < 0 || n > capacity)
    throw InputError(where + ": tensor 'buffer.obs' has shape " + nn::shapeText(obs_shape));
  const int obs_dim = agent_.observationDim(), act_dim = agent_.actionDim();
  Eigen::RowVectorXf reward = Eigen::RowVectorXf::Zero(capacity);
  const std::vector<float> r = st.read<float>("buffer.reward", {n});
  reward.head(n) = Eigen::Map<const Eigen::RowVectorXf>(r.data(), n);
  std::vector<std::uint8_t> terminated = st.read<std::uint8_t>("buffer.terminated", {n});
  std::vector<std::uint8_t> truncated = st.read<std::uint8_t>("buffer.truncated", {n});
  terminated.resize(static_cast<std::size_t>(capacity), 0);
  truncated.resize(static_cast<std::size_t>(capacity), 0);
  try {
    buffer_.restore(readColumns(st, "buffer.obs", obs_dim, n, capacity),
                    readColumns(st, "buffer.action", act_dim, n, capacity), std::move(reward),
                    readColumns(st, "buffer.next_obs", obs_dim, n, capacity), std::move(terminated),
                    std::move(truncated), n, readScalar<std::int64_t>(st, "buffer.position"));
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }

  step_ = readScalar<std::int64_t>(st, "trainer.step");
  episodes_ = readScalar<std::int64_t>(st, "trainer.episodes");
  from_policy_ = readScalar<std::uint8_t>(st, "trainer.from_policy") != 0;
  detail::readRunState(st, where, *env_.eval, window_);
  slots_.restore(st, obs_dim, act_dim);
  const std::vector<double> sums = st.read<double>("log.sums", {3});
  const std::vector<std::int64_t> counts = st.read<std::int64_t>("log.counts", {2});
  log_sums_ = {sums[0], sums[1], sums[2], counts[0], counts[1]};
}

void Td3Trainer::init(const std::filesystem::path& path) {
  const std::string where = path.string();
  if (step_ != 0 || agent_.updates() != 0)
    throw InputError(where + ": init() must come before training starts");
  const LoadedPolicy policy = loadPolicy(path);
  requireSpec(policy, env_.spec_json);
  detail::requireSameJson(nn::architectureJson(policy.actor), nn::architectureJson(agent_.actor()),
                          where, "actor network (td3.actor_hidden, td3.encoder)", "architecture",
                          "file", "config");
  agent_.actor().params() = policy.actor.params();
  agent_.actorTarget().params() = policy.actor.params();
  if (policy.metadata.count("kind") && policy.metadata.at("kind") == "checkpoint") {
    const nn::SafeTensors st = nn::SafeTensors::load(path);
    for (int k = 0; k < agent_.numCritics(); ++k) {
      nn::readNetwork(st, critic(k), agent_.critic(k));
      nn::readNetwork(st, critic(k) + "_target", agent_.criticTarget(k));
    }
  }
  from_policy_ = true;
}

}  // namespace hybridnav::learning
