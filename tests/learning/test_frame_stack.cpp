#include <gtest/gtest.h>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/envs/frame_stack.hpp"

using namespace hybridnav::learning;

TEST(FrameStack, ResetFillsEverySlotAndPushShiftsOldestOut) {
  FrameStack stack(2, 3);
  stack.reset(Eigen::Vector2f(1, 2));
  EXPECT_EQ(stack.stacked(), (Eigen::VectorXf(6) << 1, 2, 1, 2, 1, 2).finished());
  stack.push(Eigen::Vector2f(3, 4));
  stack.push(Eigen::Vector2f(5, 6));
  EXPECT_EQ(stack.stacked(), (Eigen::VectorXf(6) << 1, 2, 3, 4, 5, 6).finished());
  stack.push(Eigen::Vector2f(7, 8));
  EXPECT_EQ(stack.stacked(), (Eigen::VectorXf(6) << 3, 4, 5, 6, 7, 8).finished());
}

TEST(FrameStack, SingleFrameIsTheFrame) {
  FrameStack stack(3, 1);
  stack.reset(Eigen::Vector3f(1, 2, 3));
  stack.push(Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(stack.stacked(), Eigen::Vector3f(4, 5, 6));
}

TEST(FrameStack, RejectsWrongSizes) {
  EXPECT_THROW(FrameStack(0, 2), hybridnav::core::InputError);
  FrameStack stack(2, 2);
  EXPECT_THROW(stack.push(Eigen::Vector3f(1, 2, 3)), hybridnav::core::InputError);
}
