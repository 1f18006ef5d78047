// Base velocity servo: twist in the base frame.

#include <gtest/gtest.h>

#include <cmath>

#include "backend_at_20hz.hpp"
#include "openral_sim/mujoco_backend.hpp"
#include "sim_test_util.hpp"

namespace openral::sim
{
namespace
{

using BaseServo = testing::BackendAt20Hz;
using testing::snap;

TEST_F(BaseServo, forward_0_3_m_per_s_for_40_ticks_moves_0_6_m_within_10_percent)
{
  ASSERT_TRUE(testing::run(b, make.twist(0.3, 0, 0), 40));
  const Snapshot s = snap(b);
  EXPECT_NEAR(s.base_pose[0], 0.6, 0.06);
  EXPECT_NEAR(s.base_pose[1], 0.0, 0.01);
  EXPECT_NEAR(s.base_pose[2], 0.0, 0.01);
  // Uncommanded: the base stops.
  ASSERT_TRUE(testing::run(b, make.idle(), 10));
  EXPECT_LT(std::abs(snap(b).velocity[0]), 0.01);
}

TEST_F(BaseServo, yaw_twist_turns_the_base)
{
  ASSERT_TRUE(testing::run(b, make.twist(0, 0, 0.5), 20));
  const Snapshot s = snap(b);
  EXPECT_NEAR(s.base_pose[2], 0.5, 0.05);
  EXPECT_NEAR(s.base_pose[0], 0.0, 0.01);
  EXPECT_NEAR(s.base_pose[1], 0.0, 0.01);
  ASSERT_TRUE(testing::run(b, make.twist(0, 0, -0.5), 20));
  // The base velocity ramps at 5 rad/s² (JointLimiterParams::base_acceleration): starting at
  // 0.5 rad/s costs 0.5²/10 = 0.025 rad, reversing by 1 rad/s costs 1²/10 = 0.1 rad.
  EXPECT_NEAR(snap(b).base_pose[2], 0.5 - 0.025 - (0.5 - 0.1), 0.03);
}

TEST_F(BaseServo, forward_after_a_90_degree_turn_moves_along_the_new_heading)
{
  ASSERT_TRUE(testing::run(b, make.twist(0, 0, M_PI / 4), 40));
  ASSERT_TRUE(testing::run(b, make.idle(), 5));
  const Snapshot s0 = snap(b);
  ASSERT_NEAR(s0.base_pose[2], M_PI / 2, 0.08);
  ASSERT_TRUE(testing::run(b, make.twist(0.3, 0, 0), 40));
  const Snapshot s1 = snap(b);
  EXPECT_NEAR(s1.base_pose[1] - s0.base_pose[1], 0.6, 0.06);
  EXPECT_LT(std::abs(s1.base_pose[0] - s0.base_pose[0]), 0.06);
  // Sideways (vy) in the base frame is now world -x.
  ASSERT_TRUE(testing::run(b, make.twist(0, 0.3, 0), 20));
  EXPECT_NEAR(snap(b).base_pose[0] - s1.base_pose[0], -0.3, 0.04);
}

}  // namespace
}  // namespace openral::sim
