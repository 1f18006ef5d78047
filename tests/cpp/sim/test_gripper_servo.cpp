// Finger position servo: close and open without an object.

#include <gtest/gtest.h>

#include "backend_at_20hz.hpp"
#include "openral_sim/mujoco_backend.hpp"
#include "sim_test_util.hpp"

namespace openral::sim
{
namespace
{

using GripperServo = testing::BackendAt20Hz;
using testing::snap;

TEST_F(GripperServo, close_then_open_reaches_the_commanded_width_within_10_ticks)
{
  ASSERT_NEAR(snap(b).gripper_opening, 0.08, 1e-6);
  ASSERT_TRUE(testing::run(b, make.gripper(0.0), 10));
  EXPECT_LT(snap(b).gripper_opening, 0.005);
  ASSERT_TRUE(testing::run(b, make.gripper(0.08), 10));
  EXPECT_GT(snap(b).gripper_opening, 0.075);
  ASSERT_TRUE(testing::run(b, make.gripper(0.04), 10));
  EXPECT_NEAR(snap(b).gripper_opening, 0.04, 0.005);
}

TEST_F(GripperServo, an_uncommanded_gripper_holds_in_a_layout_without_a_default_change)
{
  ASSERT_TRUE(testing::run(b, make.gripper(0.03), 10));
  // The accumulator re-sends the held opening every tick; the backend keeps it while arm / base
  // move.
  hal::TickCommand c;
  c.gripper_commanded = true;
  c.gripper_opening = 0.03;
  c.base_twist.twist[0] = 0.2;
  c.cartesian.delta[2] = 0.3;
  ASSERT_TRUE(testing::run(b, make(c), 10));
  EXPECT_NEAR(snap(b).gripper_opening, 0.03, 0.003);
}

}  // namespace
}  // namespace openral::sim
