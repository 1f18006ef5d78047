// JOINT_POSITION: 7-wide arm targets, 10-wide base + arm, 11-wide base + arm + gripper.

#include <gtest/gtest.h>

#include <cmath>

#include "backend_at_20hz.hpp"
#include "openral_sim/mujoco_backend.hpp"
#include "sim_test_util.hpp"

namespace openral::sim
{
namespace
{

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

/// The servo tests' backend, driven to targets() of its home pose.
class JointPosition : public testing::BackendAt20Hz
{
protected:
  /// targets(), `width` wide, for 40 ticks: the snapshot after them, each arm joint checked to be
  /// within 2 degrees of its target.
  Snapshot run_targets(int width)
  {
    const hal::TickCommand c = testing::joint_targets(targets(snap(b)), width);
    EXPECT_TRUE(testing::run(b, make(c), 40));
    const Snapshot s = snap(b);
    for (std::size_t i = 3; i < 10; ++i) {
      EXPECT_NEAR(s.position[i], c.joints.q[i], kTwoDegrees) << d.joints[i].name;
    }
    return s;
  }
};

TEST_F(JointPosition, seven_wide_targets_converge_within_2_degrees_in_40_ticks)
{
  const Snapshot s = run_targets(7);
  // 7-wide leaves the base alone and the gripper where it was.
  EXPECT_NEAR(s.base_pose[0], 0.0, 0.005);
  EXPECT_NEAR(s.base_pose[2], 0.0, 0.005);
  EXPECT_NEAR(s.gripper_opening, 0.08, 0.002);
}

TEST_F(JointPosition, ten_wide_targets_move_the_base_too)
{
  const Snapshot s = run_targets(10);
  EXPECT_NEAR(s.base_pose[0], 0.2, 0.01);
  EXPECT_NEAR(s.base_pose[1], -0.1, 0.01);
  EXPECT_NEAR(s.base_pose[2], 0.3, 0.02);
}

TEST_F(JointPosition, eleven_wide_targets_move_base_arm_and_gripper)
{
  const Snapshot s = run_targets(11);  // the 11th value travels in the gripper slot
  EXPECT_NEAR(s.base_pose[0], 0.2, 0.01);
  EXPECT_NEAR(s.base_pose[2], 0.3, 0.02);
  EXPECT_NEAR(s.gripper_opening, 0.02, 0.003);
}

}  // namespace
}  // namespace openral::sim
