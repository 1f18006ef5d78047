// The joint envelope in both backends: joint targets rate-limited to the declared
// velocities and kept inside the declared ranges, OSC saturated in joint space, the watchdog
// hold latched at the measured position, MJCF-wider limits refused.

#include <gtest/gtest.h>

#include <cmath>

#include "openral_hal/config_error.hpp"
#include "openral_sim/digital_twin.hpp"
#include "openral_sim/mujoco_backend.hpp"
#include "random_commands.hpp"
#include "sim_test_util.hpp"

namespace openral::sim
{
namespace
{

using testing::ActionMaker;
using testing::k20Hz;
using testing::snap;

struct Worst
{
  double ratio{0.0};         ///< |qd| / velocity limit, every joint
  double past{0.0};          ///< distance outside [lower, upper], base and arm joints
  double gripper_past{0.0};  ///< the same for the opening [m]
  void add(const hal::RobotDescription & d, const Snapshot & s)
  {
    for (std::size_t i = 0; i < hal::kJointCount; ++i) {
      ratio = std::max(ratio, std::abs(s.velocity[i]) / d.joints[i].velocity);
      double & worst = i + 1 < hal::kJointCount ? past : gripper_past;
      worst =
          std::max({worst, d.joints[i].lower - s.position[i], s.position[i] - d.joints[i].upper});
    }
  }
};

/// The fingers' joint stops are MuJoCo soft constraints: a hand shaken or pressed by contact
/// pushes them a few millimetres in, whatever the servo target (which stays 0.5 mm inside).
constexpr double kFingerSoftStop = 0.005;  // [m]

/// Seeds 5, 9 and 11 are the ones that broke the envelope before the base-acceleration
/// feed-forward and the free-space commands (bench/bench_safety_envelope.cpp checks 32).
class RandomCommandsSeed : public ::testing::TestWithParam<std::uint64_t>
{
};

TEST_P(RandomCommandsSeed, ten_thousand_ticks_of_random_commands_never_leave_the_envelope)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  MujocoBackend b(d, "", k20Hz);
  DigitalTwin twin(d, "", k20Hz);
  bench::RandomCommands gen(d, GetParam());
  Worst mujoco;
  Worst kinematic;
  double travel = 0.0;  // arm joint-space path length [rad]: the commands do move the arm
  for (int t = 0; t < 10000; ++t) {
    const Snapshot before = snap(b);
    const hal::EnvAction a = make(gen.next(before));
    ASSERT_EQ(b.step(a), StepResult::kOk) << "tick " << t;
    ASSERT_EQ(twin.step(a), StepResult::kOk);
    const Snapshot after = snap(b);
    for (std::size_t i = 3; i < 10; ++i) travel += std::abs(after.position[i] - before.position[i]);
    mujoco.add(d, after);
    kinematic.add(d, snap(twin));
  }
  EXPECT_LE(mujoco.ratio, 1.05);
  EXPECT_GT(mujoco.ratio, 0.8);  // some joint ran at its cap: the envelope was exercised
  EXPECT_GT(travel, 1000.0);
  EXPECT_LE(mujoco.past, 0.0);
  EXPECT_LE(mujoco.gripper_past, kFingerSoftStop);
  EXPECT_LE(kinematic.ratio, 1.0);
  EXPECT_LE(kinematic.past, 0.0);
  EXPECT_LE(kinematic.gripper_past, 0.0);
  std::printf(
      "seed %llu mujoco: peak %.3fx velocity limit, %.4f past a limit, opening %.4f m past, arm "
      "travel "
      "%.0f rad; twin: %.3fx, %.4f\n",
      static_cast<unsigned long long>(GetParam()), mujoco.ratio, mujoco.past, mujoco.gripper_past,
      travel, kinematic.ratio, kinematic.past);
}

INSTANTIATE_TEST_SUITE_P(JointEnvelope, RandomCommandsSeed, ::testing::Values(5u, 9u, 11u, 2026u));

TEST(JointEnvelope, one_radian_step_on_joint1_peaks_at_most_at_1_05x_its_velocity_limit)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  for (const double step : {1.0, 2.5}) {
    MujocoBackend b(d, "", k20Hz);
    hal::TickCommand c;
    c.joints.arm = true;
    c.joints.q = snap(b).position;
    c.joints.q[3] += step;
    double peak = 0.0;
    for (int t = 0; t < 60; ++t) {
      ASSERT_EQ(b.step(make(c)), StepResult::kOk);
      peak = std::max(peak, std::abs(snap(b).velocity[3]));
    }
    EXPECT_LE(peak, 1.05 * d.joints[3].velocity) << step << " rad";
    EXPECT_GT(peak, 0.8 * d.joints[3].velocity) << step << " rad: the step is not crawling";
    EXPECT_NEAR(snap(b).position[3], c.joints.q[3], 0.01) << step << " rad: it still gets there";
  }
}

TEST(JointEnvelope, joints_sent_to_their_limits_stop_inside_them)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  MujocoBackend b(d, "", k20Hz);
  hal::TickCommand c;
  c.joints.arm = true;
  Worst w;
  for (const bool upper : {true, false}) {
    for (std::size_t i = 3; i < 10; ++i)
      c.joints.q[i] = upper ? d.joints[i].upper : d.joints[i].lower;
    for (int t = 0; t < 80; ++t) {
      ASSERT_EQ(b.step(make(c)), StepResult::kOk);
      w.add(d, snap(b));
    }
  }
  EXPECT_LE(w.past, 0.0);
  EXPECT_LE(w.ratio, 1.05);
}

TEST(JointEnvelope, osc_held_toward_the_workspace_edge_is_saturated_in_joint_space)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  for (const std::array<double, 6> delta :
       {std::array<double, 6>{1, 0, 0, 0, 0, 0}, std::array<double, 6>{0, 0, -1, 0, 0, 0},
        std::array<double, 6>{0, 0, 0, 0, 0, 1}}) {
    MujocoBackend b(d, "", k20Hz);
    Worst w;
    for (int t = 0; t < 200; ++t) {
      ASSERT_NE(b.step(make.delta(delta)), StepResult::kRejectedAction);
      w.add(d, snap(b));
    }
    EXPECT_LE(w.ratio, 1.05);
    EXPECT_LE(w.past, 0.0);
    EXPECT_LE(w.gripper_past, kFingerSoftStop);
  }
}

TEST(JointEnvelope, watchdog_hold_latches_the_measured_position_not_the_target)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  MujocoBackend b(d, "", k20Hz);
  hal::TickCommand c = testing::joint_targets(snap(b).position);
  c.joints.q[3] += 1.5;  // far ahead: the arm is still on its way after 5 ticks
  ASSERT_TRUE(testing::run(b, make(c), 5));
  const double at_trip = snap(b).position[3];
  ASSERT_LT(at_trip, c.joints.q[3] - 0.5);
  c.joints.hold_arm = true;  // what the accumulator sends once the watchdog trips
  ASSERT_TRUE(testing::run(b, make(c), 40));
  EXPECT_NEAR(snap(b).position[3], at_trip, 0.15);  // it brakes where it was, no further
  EXPECT_LT(std::abs(snap(b).velocity[3]), 0.01);

  DigitalTwin twin(d, "", k20Hz);
  c.joints.hold_arm = false;
  ASSERT_TRUE(testing::run(twin, make(c), 3));
  const double twin_at_trip = snap(twin).position[3];
  c.joints.hold_arm = true;
  ASSERT_TRUE(testing::run(twin, make(c), 10));
  EXPECT_DOUBLE_EQ(snap(twin).position[3], twin_at_trip);
}

TEST(JointEnvelope, description_limits_wider_than_the_mjcf_are_refused_naming_the_joint)
{
  auto d = testing::description();
  d.joints[5].upper = 3.0;  // panda_joint3: MJCF range is ±2.8973
  try {
    MujocoBackend b(d, "", k20Hz);
    FAIL() << "expected ConfigError";
  } catch (const hal::ConfigError & e) {
    EXPECT_NE(std::string(e.what()).find("joints[5]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("panda_joint3"), std::string::npos) << e.what();
  }
  auto g = testing::description();
  g.joints[10].upper = 0.1;  // two 0.04 m fingers open 0.08 m at most
  EXPECT_THROW(MujocoBackend(g, "", k20Hz), hal::ConfigError);
}

}  // namespace
}  // namespace openral::sim
