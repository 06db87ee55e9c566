#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/envs/observation.hpp"
#include "hybridnav/nn/adam.hpp"
#include "hybridnav/nn/network.hpp"

namespace hybridnav::learning {

/// \brief The predictor's input for one scan, at the policy's binning (spec.bins over the field
/// of view, ranges capped at spec.range_scale and divided by it): [live bins (the minimum over a
/// bin's live beams; 1 with none) ; live fraction per bin ; memory bins (the bin minimum of the
/// scan with its dead beams filled from a ScanMemory; 1 where it knows nothing)], 3 x bins.
Eigen::VectorXf predictorInput(const NavSpec& spec, std::span<const float> scan,
                               std::span<const float> memory_filled);
/// \brief The training target: the bins of the clean scan.
Eigen::VectorXf predictorTarget(const NavSpec& spec, std::span<const float> clean_scan);

/// \brief Settings of SectorPredictor.
struct SectorPredictorConfig {
  std::vector<int> hidden{128, 128};  ///< ReLU widths
  double learning_rate = 1e-3;        ///< Adam step size
  int batch_size = 256;               ///< samples per step
  int epochs = 20;                    ///< passes over the collected samples
  void validate() const;
};

/// \brief A learned damaged-sector predictor (the imperfect-sensor study's future work): a small
/// MLP from predictorInput() to the clean bins, trained by supervision on scans collected in
/// NavEnv (their clean twin is known there). Its loss is the mean squared error over the bins
/// that hold a dead beam; fill() writes the prediction into the dead beams, so the policy sees
/// a scan as if the sector were alive.
class SectorPredictor {
 public:
  SectorPredictor(const NavSpec& spec, const SectorPredictorConfig& config, std::uint64_t seed);
  /// \brief A trained network (as load() gives it).
  SectorPredictor(const NavSpec& spec, nn::Mlp network);

  /// \brief The predicted clean bins (in [0, 1]) of one input.
  Eigen::VectorXf predict(const Eigen::VectorXf& input);
  /// \brief Mean squared error over the damaged bins of the samples (columns); NaN when none
  /// is damaged. With `baseline_block` = 0 (the live bins) or 2 (the memory bins) it scores that
  /// block as the guess instead.
  double loss(const Eigen::MatrixXf& inputs, const Eigen::MatrixXf& targets,
              std::optional<int> baseline_block = std::nullopt);
  /// \brief One epoch of Adam steps over shuffled minibatches; returns the mean batch loss.
  double trainEpoch(const Eigen::MatrixXf& inputs, const Eigen::MatrixXf& targets, core::Rng& rng);
  /// \brief Fills the dead beams (0) of `scan` from `prediction`: each gets its bin's range.
  void fill(std::span<float> scan, const Eigen::VectorXf& prediction) const;

  void save(const std::filesystem::path& path) const;
  /// \brief Reads a predictor file; InputError when it is none or its spec differs from `spec`.
  static SectorPredictor load(const std::filesystem::path& path, const NavSpec& spec);

  const NavSpec& spec() const { return spec_; }
  nn::Mlp& network() { return net_; }

 private:
  NavSpec spec_;
  SectorPredictorConfig config_;
  nn::Mlp net_;
  nn::Adam adam_;
};

/// \brief What trainSectorPredictor measured on held-out episodes: the mean squared error over
/// damaged bins of the prediction and of two baselines (live beams only, the scan memory).
struct PredictorReport {
  std::int64_t train_samples = 0, test_samples = 0;
  double live_only_mse = 0.0;  ///< dead beams ignored (what a masked bin shows)
  double memory_mse = 0.0;     ///< dead beams from the scan memory
  double predictor_mse = 0.0;  ///< dead beams from the predictor
  std::vector<double> epoch_losses;
};

/// \brief Collects `steps` damaged scans by driving `policy` (deterministically) in the
/// training environment of `env_yaml` (which must damage some episodes), trains the predictor
/// on them and scores it on as many held-out steps of the evaluation environment.
SectorPredictor trainSectorPredictor(nn::Mlp policy, const std::string& env_yaml,
                                     const std::filesystem::path& base_dir, std::int64_t steps,
                                     const SectorPredictorConfig& config, std::uint64_t seed,
                                     PredictorReport* report = nullptr);

}  // namespace hybridnav::learning
