// JOINT_POSITION: 7-wide arm targets, 10-wide base + arm, 11-wide base + arm + gripper.

#include <gtest/gtest.h>

#include <cmath>

#include "openral_sim/mujoco_backend.hpp"
#include "sim_test_util.hpp"

namespace openral::sim
{
namespace
{

using testing::ActionMaker;
using testing::k20Hz;
using testing::snap;

constexpr double kTwoDegrees = 2.0 * M_PI / 180.0;

std::array<double, 11> targets(const Snapshot & home)
{
  std::array<double, 11> q = home.position;
  const std::array<double, 7> offset{0.3, -0.2, 0.25, 0.3, -0.3, 0.3, 0.4};
  for (std::size_t k = 0; k < 7; ++k) {
    q[3 + k] += offset[k];
  }
  q[0] = 0.2;
  q[1] = -0.1;
  q[2] = 0.3;
  q[10] = 0.02;
  return q;
}

TEST(JointPosition, seven_wide_targets_converge_within_2_degrees_in_40_ticks)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  MujocoBackend b(d, "", k20Hz);
  const Snapshot home = snap(b);
  hal::TickCommand c = testing::joint_targets(targets(home));
  ASSERT_TRUE(testing::run(b, make(c), 40));
  const Snapshot s = snap(b);
  for (std::size_t i = 3; i < 10; ++i) {
    EXPECT_NEAR(s.position[i], c.joints.q[i], kTwoDegrees) << d.joints[i].name;
  }
  // 7-wide leaves the base alone and the gripper where it was.
  EXPECT_NEAR(s.base_pose[0], 0.0, 0.005);
  EXPECT_NEAR(s.base_pose[2], 0.0, 0.005);
  EXPECT_NEAR(s.gripper_opening, 0.08, 0.002);
}

TEST(JointPosition, ten_wide_targets_move_the_base_too)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  MujocoBackend b(d, "", k20Hz);
  hal::TickCommand c = testing::joint_targets(targets(snap(b)), 10);
  ASSERT_TRUE(testing::run(b, make(c), 40));
  const Snapshot s = snap(b);
  for (std::size_t i = 3; i < 10; ++i) {
    EXPECT_NEAR(s.position[i], c.joints.q[i], kTwoDegrees) << d.joints[i].name;
  }
  EXPECT_NEAR(s.base_pose[0], 0.2, 0.01);
  EXPECT_NEAR(s.base_pose[1], -0.1, 0.01);
  EXPECT_NEAR(s.base_pose[2], 0.3, 0.02);
}

TEST(JointPosition, eleven_wide_targets_move_base_arm_and_gripper)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  MujocoBackend b(d, "", k20Hz);
  const hal::TickCommand c =
      testing::joint_targets(targets(snap(b)), 11);  // the 11th value travels in the gripper slot
  ASSERT_TRUE(testing::run(b, make(c), 40));
  const Snapshot s = snap(b);
  for (std::size_t i = 3; i < 10; ++i) {
    EXPECT_NEAR(s.position[i], c.joints.q[i], kTwoDegrees) << d.joints[i].name;
  }
  EXPECT_NEAR(s.base_pose[0], 0.2, 0.01);
  EXPECT_NEAR(s.base_pose[2], 0.3, 0.02);
  EXPECT_NEAR(s.gripper_opening, 0.02, 0.003);
}

}  // namespace
}  // namespace openral::sim
