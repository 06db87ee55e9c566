// FrameStack: a shift register of observation frames.
#include "hybridnav/learning/envs/frame_stack.hpp"

#include <string>

#include "hybridnav/core/error.hpp"

namespace hybridnav::learning {

namespace {
void requireSize(const Eigen::Ref<const Eigen::VectorXf>& frame, int frame_dim) {
  if (frame.size() != frame_dim)
    throw core::InputError("frame stack: frame has " + std::to_string(frame.size()) +
                           " values, expected " + std::to_string(frame_dim));
}
}  // namespace

FrameStack::FrameStack(int frame_dim, int frames) : frame_dim_(frame_dim), frames_(frames) {
  if (frame_dim < 1 || frames < 1)
    throw core::InputError("frame stack: frame_dim and frames must be >= 1, got " +
                           std::to_string(frame_dim) + " and " + std::to_string(frames));
  stacked_ = Eigen::VectorXf::Zero(Eigen::Index(frame_dim) * frames);
}

void FrameStack::reset(const Eigen::Ref<const Eigen::VectorXf>& frame) {
  requireSize(frame, frame_dim_);
  for (int k = 0; k < frames_; ++k)
    stacked_.segment(Eigen::Index(k) * frame_dim_, frame_dim_) = frame;
}

void FrameStack::push(const Eigen::Ref<const Eigen::VectorXf>& frame) {
  requireSize(frame, frame_dim_);
  const Eigen::Index keep = Eigen::Index(frames_ - 1) * frame_dim_;
  for (Eigen::Index i = 0; i < keep; ++i) stacked_[i] = stacked_[i + frame_dim_];
  stacked_.tail(frame_dim_) = frame;
}

}  // namespace hybridnav::learning
