#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "hybridnav/nn/network.hpp"
#include "hybridnav/nn/worker_pool.hpp"

namespace hybridnav::nn {

/// \brief Adam hyperparameters; defaults are torch.optim.Adam's. Double like Python floats, so
/// that 1 - beta is formed before rounding to float, as PyTorch does.
struct AdamConfig {
  double lr = 1e-3;      ///< learning rate (step size), parameter units per step
  double beta1 = 0.9;    ///< decay of the first-moment estimate, in [0, 1)
  double beta2 = 0.999;  ///< decay of the second-moment estimate, in [0, 1)
  double eps = 1e-8;     ///< added to the bias-corrected sqrt of the second moment, > 0

  /// \brief Throws InputError naming the field when a value is out of range.
  void validate() const;
};

/// \brief Adam (Kingma & Ba 2015) exactly as torch.optim.Adam (no weight decay, no amsgrad):
/// m += (1 - beta1)(g - m); v = beta2 v + (1 - beta2) g^2;
/// p -= lr / (1 - beta1^t) * m / (sqrt(v) / sqrt(1 - beta2^t) + eps).
///
/// One instance per network: it owns the moment vectors of that network's flat parameters.
class Adam {
 public:
  Adam() = default;
  /// \brief State for `num_params` parameters; throws InputError on a bad config.
  explicit Adam(Eigen::Index num_params, const AdamConfig& config = {});

  /// \brief One update of `params` with gradient `grads` (same size as the state). With a
  /// pool of several threads the elementwise update is split into ranges of whole 8-float
  /// blocks, each computed exactly as without the pool: the result is the same bits.
  void step(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grads,
            WorkerPool* pool = nullptr);
  /// \brief One update of a network from its last backward().
  void step(Mlp& net) { step(net.params(), net.grads()); }

  const AdamConfig& config() const { return config_; }
  void setLearningRate(double lr) { config_.lr = lr; }
  /// \brief Updates taken so far (PyTorch's `step`).
  std::int64_t steps() const { return steps_; }
  const Eigen::VectorXf& firstMoment() const { return m_; }
  const Eigen::VectorXf& secondMoment() const { return v_; }
  /// \brief Restores a saved state (e.g. from a checkpoint); throws InputError on a size mismatch.
  void setState(Eigen::VectorXf first_moment, Eigen::VectorXf second_moment, std::int64_t steps);

 private:
  AdamConfig config_;
  Eigen::VectorXf m_;
  Eigen::VectorXf v_;
  std::int64_t steps_ = 0;
};

/// \brief Polyak averaging target <- tau * source + (1 - tau) * target, tau in [0, 1]; split
/// over the pool's threads like Adam::step (elementwise, so the same bits).
void polyak(Eigen::Ref<Eigen::VectorXf> target, const Eigen::Ref<const Eigen::VectorXf>& source,
            float tau, WorkerPool* pool = nullptr);
/// \brief Polyak averaging of two networks of the same shape.
void polyak(Mlp& target, const Mlp& source, float tau, WorkerPool* pool = nullptr);

}  // namespace hybridnav::nn
