// Digital twin: the ADR-0028c rules, one test each.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "openral_hal/config_error.hpp"
#include "openral_sim/digital_twin.hpp"
#include "sim_test_util.hpp"

namespace openral::sim
{
namespace
{

using testing::ActionMaker;
using testing::k20Hz;
using testing::snap;

/// Ticks for some_q() to be reached from home at the joints' velocity limits (the furthest,
/// base_yaw 0.75 rad at 0.9 x 1.5 rad/s, takes 12 ticks at 20 Hz).
constexpr int kArrive = 40;

std::array<double, 11> some_q()
{
  return {0.5, -0.25, 0.75, 0.1, -0.5, 0.2, -2.0, 0.3, 1.8, 0.6, 0.05};
}

TEST(DigitalTwin, seven_wide_joint_targets_write_the_arm_qpos_only)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  DigitalTwin t(d, "", k20Hz);
  hal::TickCommand c = testing::joint_targets(some_q());
  ASSERT_TRUE(testing::run(t, make(c), kArrive));
  const Snapshot s = snap(t);
  for (std::size_t i = 3; i < 10; ++i) {
    EXPECT_DOUBLE_EQ(s.position[i], c.joints.q[i]);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(s.position[i], kTwinHomePosition[i]);
  }
  EXPECT_DOUBLE_EQ(s.position[10], 0.08);  // the layout default (open) through the gripper slot
}

TEST(DigitalTwin, ten_wide_joint_targets_write_base_and_arm_qpos)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  DigitalTwin t(d, "", k20Hz);
  hal::TickCommand c = testing::joint_targets(some_q(), 10);
  c.base_twist.twist = {0.3, 0, 0, 0, 0, 0.2};  // overridden: the pose is set this tick
  ASSERT_TRUE(testing::run(t, make(c), kArrive));
  const Snapshot s = snap(t);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_DOUBLE_EQ(s.position[i], c.joints.q[i]) << i;
  }
  EXPECT_DOUBLE_EQ(s.base_pose[2], 0.75);
}

TEST(DigitalTwin, eleven_wide_joint_targets_write_all_qpos_with_the_gripper_through_its_slot)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  DigitalTwin t(d, "", k20Hz);
  const hal::TickCommand c =
      testing::joint_targets(some_q(), 11);  // the 11th value travels in the gripper slot
  ASSERT_TRUE(testing::run(t, make(c), kArrive));
  const Snapshot s = snap(t);
  for (std::size_t i = 0; i < 11; ++i) {
    EXPECT_DOUBLE_EQ(s.position[i], c.joints.q[i]) << i;
  }
}

TEST(DigitalTwin, gripper_travels_to_its_target_at_its_velocity_limit_inside_its_range)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  DigitalTwin t(d, "", k20Hz);
  ASSERT_EQ(t.step(make.gripper(0.0314)), StepResult::kOk);
  EXPECT_NEAR(snap(t).position[10], 0.08 - 0.9 * 0.2 * 0.05, 1e-12);  // one tick at 0.9 x 0.2 m/s
  ASSERT_TRUE(testing::run(t, make.gripper(0.0314), 10));
  EXPECT_DOUBLE_EQ(snap(t).position[10], 0.0314);
  EXPECT_DOUBLE_EQ(snap(t).gripper_opening, 0.0314);
  // The safety envelope: even an opening the decoder would refuse stays inside [0, 0.08].
  ASSERT_TRUE(testing::run(t, make.gripper(0.09), 20));
  EXPECT_DOUBLE_EQ(snap(t).position[10], 0.08);
  ASSERT_TRUE(testing::run(t, make.gripper(-0.01), 20));
  EXPECT_DOUBLE_EQ(snap(t).position[10], 0.0);
}

TEST(DigitalTwin, cartesian_delta_is_recorded_and_does_not_move_the_arm)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  DigitalTwin t(d, "", k20Hz);
  const std::array<double, 6> delta{0.1, -0.2, 0.3, -0.4, 0.5, -0.6};
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(t.step(make.delta(delta)), StepResult::kOk);
  }
  const Snapshot s = snap(t);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(s.last_cartesian_delta[i], delta[i]);
  }
  for (std::size_t i = 0; i < 11; ++i) {
    EXPECT_DOUBLE_EQ(s.position[i], kTwinHomePosition[i]) << i;
  }
}

TEST(DigitalTwin, body_twist_integrates_the_base_pose_in_the_base_frame)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  DigitalTwin t(d, "", k20Hz);
  for (int i = 0; i < 40; ++i) {
    ASSERT_EQ(t.step(make.twist(0.3, 0.0, 0.0)), StepResult::kOk);
  }
  EXPECT_NEAR(snap(t).base_pose[0], 0.6, 1e-12);
  EXPECT_NEAR(snap(t).base_pose[1], 0.0, 1e-12);
  EXPECT_NEAR(snap(t).velocity[0], 0.3, 1e-9);
  // Turn 90 degrees in place, then forward moves along world +y.
  for (int i = 0; i < 40; ++i) {
    ASSERT_EQ(t.step(make.twist(0.0, 0.0, M_PI / 4)), StepResult::kOk);
  }
  EXPECT_NEAR(snap(t).base_pose[2], M_PI / 2, 1e-12);
  for (int i = 0; i < 40; ++i) {
    ASSERT_EQ(t.step(make.twist(0.3, 0.0, 0.0)), StepResult::kOk);
  }
  const Snapshot s = snap(t);
  EXPECT_NEAR(s.base_pose[0], 0.6, 1e-9);
  EXPECT_NEAR(s.base_pose[1], 0.6, 1e-9);
  // Base-frame vy is world -x at yaw 90 degrees.
  ASSERT_EQ(t.step(make.twist(0.0, 0.2, 0.0)), StepResult::kOk);
  EXPECT_NEAR(snap(t).base_pose[0], 0.6 - 0.01, 1e-9);
  // A constant twist with yaw rate follows the arc: a full circle returns to the start.
  DigitalTwin c(d, "", k20Hz);
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(c.step(make.twist(0.5, 0.0, M_PI / 2.5)), StepResult::kOk);  // 5 s at 2 pi / 5 rad/s
  }
  EXPECT_NEAR(snap(c).base_pose[0], 0.0, 1e-9);
  EXPECT_NEAR(snap(c).base_pose[1], 0.0, 1e-9);
}

TEST(DigitalTwin, sim_time_is_exactly_ticks_times_period)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  DigitalTwin t(d, "", 2'000'000);
  hal::EnvAction bad = make.idle();
  bad.size = 1;
  for (int i = 0; i < 1001; ++i) {
    (void)t.step(i % 7 == 0 ? bad : make.twist(0.1, 0, 0.1));
  }
  EXPECT_EQ(snap(t).sim_time_ns, 1001 * 2'000'000LL);
  EXPECT_EQ(snap(t).ticks, 1001u);
  EXPECT_EQ(snap(t).physics_steps, 1001u);
  EXPECT_STREQ(t.name(), "twin");
  EXPECT_THROW(DigitalTwin(d, "", 0), hal::ConfigError);
  EXPECT_THROW(DigitalTwin(d, "no_such_layout", k20Hz), hal::ConfigError);
}

TEST(DigitalTwin, bad_action_is_refused_and_writes_nothing)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  DigitalTwin t(d, "", k20Hz);
  hal::TickCommand c = testing::joint_targets(some_q());
  c.joints.q[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(t.step(make(c)), StepResult::kRejectedAction);
  hal::EnvAction wrong = make.gripper(0.01);
  wrong.size = 12;
  EXPECT_EQ(t.step(wrong), StepResult::kRejectedAction);
  const Snapshot s = snap(t);
  EXPECT_TRUE(testing::all_finite(s));
  for (std::size_t i = 0; i < 11; ++i) {
    EXPECT_DOUBLE_EQ(s.position[i], kTwinHomePosition[i]) << i;
  }
}

TEST(DigitalTwin, robosuite_layout_is_read_back_through_its_linear_maps)
{
  const auto d = testing::description();
  const ActionMaker make(d, "robosuite_panda_omron");
  DigitalTwin t(d, "robosuite_panda_omron", k20Hz);
  ASSERT_TRUE(testing::run(t, make.gripper(0.02), 10));
  EXPECT_NEAR(snap(t).position[10], 0.02, 1e-12);
  ASSERT_EQ(t.step(make.twist(0.0, 0.0, 1.0)),
            StepResult::kOk);  // 1 rad/s: under the 0.9 x 1.5 rad/s cap
  EXPECT_NEAR(snap(t).base_pose[2], 1.0 * 0.05, 1e-12);
}

}  // namespace
}  // namespace openral::sim
