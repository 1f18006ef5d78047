// OSC_POSE through the MuJoCo backend: translations along each axis, rotation about z, hold.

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

struct AxisCase
{
  int axis;
  double sign;
};

class OscTranslation : public ::testing::TestWithParam<AxisCase>
{
};

TEST_P(OscTranslation, full_delta_for_20_ticks_moves_at_least_15_cm_along_the_axis)
{
  const auto [axis, sign] = GetParam();
  const auto d = testing::description();
  const ActionMaker make(d);
  MujocoBackend b(d, "", k20Hz);
  const Snapshot s0 = snap(b);
  std::array<double, 6> delta{};
  delta[static_cast<std::size_t>(axis)] = sign;
  ASSERT_TRUE(testing::run(b, make.delta(delta), 20));
  const Snapshot s1 = snap(b);
  double off_axis = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double moved =
        s1.ee_position[static_cast<std::size_t>(i)] - s0.ee_position[static_cast<std::size_t>(i)];
    if (i == axis) {
      EXPECT_GE(sign * moved, 0.15) << "axis " << axis;
    } else {
      off_axis = std::max(off_axis, std::abs(moved));
    }
  }
  EXPECT_LT(off_axis, 0.03);
}

INSTANTIATE_TEST_SUITE_P(AllAxes, OscTranslation,
                         ::testing::Values(AxisCase{0, 1.0}, AxisCase{0, -1.0}, AxisCase{1, 1.0},
                                           AxisCase{1, -1.0}, AxisCase{2, 1.0}, AxisCase{2, -1.0}),
                         [](const ::testing::TestParamInfo<AxisCase> & info) {
                           const char * names = "xyz";
                           return std::string(info.param.sign > 0 ? "plus_" : "minus_") +
                                  names[info.param.axis];
                         });

TEST(OscController, rotation_delta_about_z_turns_the_end_effector_in_the_commanded_sense)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  for (const double sign : {1.0, -1.0}) {
    MujocoBackend b(d, "", k20Hz);
    const Snapshot s0 = snap(b);
    ASSERT_TRUE(testing::run(b, make.delta({0, 0, 0, 0, 0, 0.5 * sign}), 6));
    const Snapshot s1 = snap(b);
    const auto r = testing::rotation_between(s0.ee_orientation, s1.ee_orientation);
    EXPECT_GT(sign * r[2], 0.3) << "sign " << sign;  // 6 ticks x 0.25 rad commanded
    EXPECT_LT(std::abs(r[0]), 0.1);
    EXPECT_LT(std::abs(r[1]), 0.1);
    double moved = 0.0;
    for (int i = 0; i < 3; ++i) {
      moved = std::max(moved, std::abs(s1.ee_position[static_cast<std::size_t>(i)] -
                                       s0.ee_position[static_cast<std::size_t>(i)]));
    }
    EXPECT_LT(moved, 0.02);
  }
}

TEST(OscController, zero_delta_holds_the_pose_within_2_mm_over_100_ticks)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  MujocoBackend b(d, "", k20Hz);
  // Also after a motion (the goal is re-anchored to the achieved pose each tick).
  ASSERT_TRUE(testing::run(b, make.delta({0.5, 0.3, -0.4, 0, 0, 0}), 5));
  ASSERT_TRUE(testing::run(b, make.idle(), 10));
  const Snapshot s0 = snap(b);
  double worst = 0.0;
  for (int t = 0; t < 100; ++t) {
    ASSERT_EQ(b.step(make.idle()), StepResult::kOk);
    const Snapshot s = snap(b);
    double e = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double di =
          s.ee_position[static_cast<std::size_t>(i)] - s0.ee_position[static_cast<std::size_t>(i)];
      e += di * di;
    }
    worst = std::max(worst, std::sqrt(e));
  }
  EXPECT_LT(worst, 0.002);
}

TEST(OscController, goal_rides_with_the_base_in_the_arm_mount_frame)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  MujocoBackend b(d, "", k20Hz);
  const Snapshot s0 = snap(b);
  // Base drives forward; the arm holds relative to its mount, so the EE follows the base.
  ASSERT_TRUE(testing::run(b, make.twist(0.3, 0.0, 0.0), 20));
  ASSERT_TRUE(testing::run(b, make.idle(), 5));
  const Snapshot s1 = snap(b);
  const double base_dx = s1.base_pose[0] - s0.base_pose[0];
  EXPECT_NEAR(s1.ee_position[0] - s0.ee_position[0], base_dx, 0.02);  // lag while accelerating
  EXPECT_NEAR(s1.ee_position[2], s0.ee_position[2], 0.01);
}

}  // namespace
}  // namespace openral::sim
