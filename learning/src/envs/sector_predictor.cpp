// The learned damaged-sector predictor: inputs, supervised training, filling dead beams.
#include "hybridnav/learning/envs/sector_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
#include "hybridnav/learning/envs/nav_env.hpp"
#include "hybridnav/nn/network_io.hpp"
#include "hybridnav/nn/safetensors.hpp"

namespace hybridnav::learning {

using core::InputError;

namespace {

/// Minimum over each bin's beams of `scan` (dead beams skipped unless `all`), / range_scale.
void binMinimum(const NavSpec& spec, std::span<const float> scan, bool all, float* out,
                float* live_fraction) {
  const int n = spec.bins, beams = static_cast<int>(scan.size());
  const float inv = static_cast<float>(1.0 / spec.range_scale);
  for (int b = 0; b < n; ++b) {
    const int k0 = b * beams / n, k1 = (b + 1) * beams / n;
    float lo = 1.0f;
    int live = 0;
    for (int k = k0; k < k1; ++k) {
      const float r = scan[static_cast<std::size_t>(k)];
      if (r > 0.0f) ++live;
      if (r > 0.0f || all) lo = std::min(lo, std::max(r, 0.0f) * inv);
    }
    out[b] = std::clamp(lo, 0.0f, 1.0f);
    if (live_fraction) live_fraction[b] = k1 > k0 ? float(live) / float(k1 - k0) : 0.0f;
  }
}

void requireScan(const NavSpec& spec, std::size_t beams, const char* what) {
  if (static_cast<int>(beams) != spec.lidar_beams)
    throw InputError(std::string("sector predictor: ") + what + " has " + std::to_string(beams) +
                     " beams, the spec " + std::to_string(spec.lidar_beams));
}

}  // namespace

Eigen::VectorXf predictorInput(const NavSpec& spec, std::span<const float> scan,
                               std::span<const float> memory_filled) {
  requireScan(spec, scan.size(), "the scan");
  requireScan(spec, memory_filled.size(), "the memory-filled scan");
  Eigen::VectorXf in(3 * spec.bins);
  binMinimum(spec, scan, false, in.data(), in.data() + spec.bins);
  binMinimum(spec, memory_filled, false, in.data() + 2 * spec.bins, nullptr);
  return in;
}

Eigen::VectorXf predictorTarget(const NavSpec& spec, std::span<const float> clean_scan) {
  requireScan(spec, clean_scan.size(), "the clean scan");
  Eigen::VectorXf out(spec.bins);
  binMinimum(spec, clean_scan, true, out.data(), nullptr);
  return out;
}

void SectorPredictorConfig::validate() const {
  for (int w : hidden)
    if (w < 1 || w > 4096) throw InputError("predictor.hidden widths must be in [1, 4096]");
  if (!(learning_rate > 0.0 && learning_rate < 1.0))
    throw InputError("predictor.learning_rate must be in (0, 1)");
  if (batch_size < 1 || batch_size > 65'536 || epochs < 1 || epochs > 10'000)
    throw InputError("predictor: batch_size must be in [1, 65536] and epochs in [1, 10000]");
}

SectorPredictor::SectorPredictor(const NavSpec& spec, const SectorPredictorConfig& config,
                                 std::uint64_t seed)
    : spec_(spec), config_(config) {
  spec_.validate();
  config_.validate();
  core::Rng rng(seed);
  net_ = nn::Mlp(3 * spec_.bins, nn::mlpLayers(config_.hidden, spec_.bins), rng);
  adam_ = nn::Adam(net_.numParams(), nn::AdamConfig{config_.learning_rate});
}

SectorPredictor::SectorPredictor(const NavSpec& spec, nn::Mlp network)
    : spec_(spec), net_(std::move(network)) {
  if (net_.inputDim() != 3 * spec_.bins || net_.outputDim() != spec_.bins)
    throw InputError("sector predictor: the network maps " + std::to_string(net_.inputDim()) +
                     " -> " + std::to_string(net_.outputDim()) + ", the spec needs " +
                     std::to_string(3 * spec_.bins) + " -> " + std::to_string(spec_.bins));
  adam_ = nn::Adam(net_.numParams(), nn::AdamConfig{config_.learning_rate});
}

Eigen::VectorXf SectorPredictor::predict(const Eigen::VectorXf& input) {
  return net_.forward(input).col(0).cwiseMax(0.0f).cwiseMin(1.0f);
}

double SectorPredictor::loss(const Eigen::MatrixXf& inputs, const Eigen::MatrixXf& targets,
                             std::optional<int> baseline_block) {
  const int n = spec_.bins;
  const Eigen::MatrixXf guess =
      baseline_block ? Eigen::MatrixXf(inputs.middleRows(*baseline_block * n, n))
                     : Eigen::MatrixXf(net_.forward(inputs).cwiseMax(0.0f).cwiseMin(1.0f));
  double sum = 0.0;
  long count = 0;
  for (Eigen::Index j = 0; j < inputs.cols(); ++j)
    for (int b = 0; b < n; ++b)
      if (inputs(n + b, j) < 1.0f) {
        const double e = guess(b, j) - targets(b, j);
        sum += e * e;
        ++count;
      }
  return count ? sum / double(count) : std::numeric_limits<double>::quiet_NaN();
}

double SectorPredictor::trainEpoch(const Eigen::MatrixXf& inputs, const Eigen::MatrixXf& targets,
                                   core::Rng& rng) {
  const Eigen::Index total = inputs.cols();
  const int n = spec_.bins;
  std::vector<Eigen::Index> order(static_cast<std::size_t>(total));
  std::iota(order.begin(), order.end(), Eigen::Index(0));
  for (Eigen::Index i = total - 1; i > 0; --i)
    std::swap(order[static_cast<std::size_t>(i)],
              order[rng.uniformIndex(static_cast<std::uint64_t>(i + 1))]);
  double loss_sum = 0.0;
  int batches = 0;
  Eigen::MatrixXf x, y, dy;
  for (Eigen::Index start = 0; start < total; start += config_.batch_size) {
    const Eigen::Index m = std::min<Eigen::Index>(config_.batch_size, total - start);
    x.resize(inputs.rows(), m);
    y.resize(n, m);
    for (Eigen::Index j = 0; j < m; ++j) {
      x.col(j) = inputs.col(order[static_cast<std::size_t>(start + j)]);
      y.col(j) = targets.col(order[static_cast<std::size_t>(start + j)]);
    }
    const Eigen::MatrixXf& out = net_.forward(x);
    // MSE over the damaged bins (live fraction below 1) of the batch.
    dy = Eigen::MatrixXf::Zero(n, m);
    long count = 0;
    double loss = 0.0;
    for (Eigen::Index j = 0; j < m; ++j)
      for (int b = 0; b < n; ++b)
        if (x(n + b, j) < 1.0f) {
          const float e = out(b, j) - y(b, j);
          dy(b, j) = e;
          loss += double(e) * e;
          ++count;
        }
    if (count == 0) continue;
    dy *= 2.0f / float(count);
    net_.backward(dy);
    adam_.step(net_);
    loss_sum += loss / double(count);
    ++batches;
  }
  return batches ? loss_sum / batches : 0.0;
}

void SectorPredictor::fill(std::span<float> scan, const Eigen::VectorXf& prediction) const {
  const int n = spec_.bins, beams = static_cast<int>(scan.size());
  for (int b = 0; b < n; ++b) {
    const int k0 = b * beams / n, k1 = (b + 1) * beams / n;
    // A bin predicted free reads max range; otherwise its minimum, at the range scale.
    const float range = prediction[b] >= 1.0f
                            ? static_cast<float>(spec_.lidar_max_range)
                            : static_cast<float>(prediction[b] * spec_.range_scale);
    for (int k = k0; k < k1; ++k)
      if (scan[static_cast<std::size_t>(k)] == 0.0f)
        scan[static_cast<std::size_t>(k)] = std::max(range, 1e-3f);
  }
}

void SectorPredictor::save(const std::filesystem::path& path) const {
  nn::SafeTensors st;
  nn::addNetwork(st, "predictor", net_);
  st.setMetadata("format", "pt");
  st.setMetadata("kind", "sector_predictor");
  st.setMetadata("architecture", nn::architectureJson(net_));
  st.setMetadata("spec", spec_.toJson());
  st.save(path);
}

SectorPredictor SectorPredictor::load(const std::filesystem::path& path, const NavSpec& spec) {
  const nn::SafeTensors st = nn::SafeTensors::load(path);
  const std::string where = path.string();
  if (st.metadataValue("kind") != "sector_predictor")
    throw InputError(where + ": not a sector predictor (metadata 'kind')");
  const NavSpec saved = NavSpec::fromJson(st.requireMetadata("spec"));
  if (saved.bins != spec.bins || saved.range_scale != spec.range_scale ||
      saved.lidar_beams != spec.lidar_beams)
    throw InputError(where + ": a predictor for " + std::to_string(saved.bins) + " bins of " +
                     std::to_string(saved.lidar_beams) + " beams, the policy has " +
                     std::to_string(spec.bins) + " of " + std::to_string(spec.lidar_beams));
  nn::Mlp net = nn::networkFromArchitecture(st.requireMetadata("architecture"),
                                            where + ": metadata 'architecture'");
  nn::readNetwork(st, "predictor", net);
  return SectorPredictor(spec, std::move(net));
}

namespace {

/// Drives `policy` in `env` until `steps` damaged scans are collected (episodes from `seed`).
std::pair<Eigen::MatrixXf, Eigen::MatrixXf> collect(nn::Mlp& policy, NavEnv& env,
                                                    std::int64_t steps, std::uint64_t seed) {
  env.collectPredictorSamples(true);
  std::vector<std::pair<Eigen::MatrixXf, Eigen::MatrixXf>> parts;
  std::int64_t have = 0, taken = 0;
  for (std::uint64_t e = 0; have < steps && taken < 50 * steps; ++e) {
    Eigen::VectorXf obs = env.reset(seed + e);
    for (;;) {
      const StepResult s = env.step(policy.forward(obs).col(0));
      ++taken;
      if (s.terminated || s.truncated) break;
      obs = s.obs;
    }
    parts.push_back(env.takePredictorSamples());
    have += parts.back().first.cols();
  }
  env.collectPredictorSamples(false);
  const Eigen::Index n = std::min<Eigen::Index>(have, steps);
  if (n == 0)
    throw InputError(
        "sector predictor: no damaged scan in the episodes driven; the env block "
        "needs corruption with a probability above 0");
  Eigen::MatrixXf in(parts.front().first.rows(), n), out(parts.front().second.rows(), n);
  Eigen::Index at = 0;
  for (const auto& [x, y] : parts) {
    const Eigen::Index m = std::min<Eigen::Index>(x.cols(), n - at);
    in.middleCols(at, m) = x.leftCols(m);
    out.middleCols(at, m) = y.leftCols(m);
    at += m;
    if (at == n) break;
  }
  return {std::move(in), std::move(out)};
}

}  // namespace

SectorPredictor trainSectorPredictor(nn::Mlp policy, const std::string& env_yaml,
                                     const std::filesystem::path& base_dir, std::int64_t steps,
                                     const SectorPredictorConfig& config, std::uint64_t seed,
                                     PredictorReport* report) {
  if (steps < 1 || steps > 100'000'000)
    throw InputError("sector predictor: steps must be in [1, 1e8], got " + std::to_string(steps));
  EnvironmentHandle h = makeEnvironment(env_yaml, base_dir);
  auto* train = dynamic_cast<NavEnv*>(h.train.get());
  auto* eval = dynamic_cast<NavEnv*>(h.eval.get());
  if (!train || !eval) throw InputError("sector predictor: needs a navigation environment");
  if (policy.inputDim() != train->observationDim())
    throw InputError("sector predictor: the policy takes " + std::to_string(policy.inputDim()) +
                     " inputs, the environment gives " + std::to_string(train->observationDim()));
  core::Rng rng(seed);
  const auto [x, y] = collect(policy, *train, steps, rng.uniformIndex(kFirstHeldOutSeed / 2));
  const auto [tx, ty] =
      collect(policy, *eval, steps, kFirstHeldOutSeed + rng.uniformIndex(1 << 20));
  SectorPredictor p(train->config().spec, config, rng.fork());
  PredictorReport r;
  r.train_samples = x.cols();
  r.test_samples = tx.cols();
  for (int e = 0; e < config.epochs; ++e) r.epoch_losses.push_back(p.trainEpoch(x, y, rng));
  r.live_only_mse = p.loss(tx, ty, 0);
  r.memory_mse = p.loss(tx, ty, 2);
  r.predictor_mse = p.loss(tx, ty);
  if (report) *report = r;
  return p;
}

}  // namespace hybridnav::learning
