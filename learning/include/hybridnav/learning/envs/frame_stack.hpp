#pragma once

#include <Eigen/Core>

namespace hybridnav::learning {

/// \brief The last K frames of a fixed-size observation part (e.g. LiDAR bins), oldest first.
///
/// stacked() holds frame k (k = 0 oldest) at rows [k * frameDim(), (k + 1) * frameDim()): the
/// channel-major layout a Conv1d with in_channels = K reads, or simply a K times wider MLP input.
class FrameStack {
 public:
  /// \brief Room for `frames` frames of `frame_dim` values; throws InputError on a size < 1.
  FrameStack(int frame_dim, int frames);

  /// \brief Starts an episode: every slot holds `frame`.
  void reset(const Eigen::Ref<const Eigen::VectorXf>& frame);
  /// \brief Drops the oldest frame and appends `frame` as the newest.
  void push(const Eigen::Ref<const Eigen::VectorXf>& frame);

  const Eigen::VectorXf& stacked() const { return stacked_; }
  int frameDim() const { return frame_dim_; }
  int frames() const { return frames_; }

 private:
  int frame_dim_;
  int frames_;
  Eigen::VectorXf stacked_;
};

}  // namespace hybridnav::learning
