// Backend::reset(InitialState) on both backends: the state is honoured, time carries on, and
// the same state and actions give the same episode bit for bit whatever ran before.

#include <gtest/gtest.h>

#include <vector>

#include "openral_hal/episode.hpp"
#include "openral_sim/digital_twin.hpp"
#include "openral_sim/mujoco_backend.hpp"
#include "sim_test_util.hpp"

namespace openral::sim
{
namespace
{

using testing::ActionMaker;
using testing::k20Hz;
using testing::snap;

InitialState some_state()
{
  InitialState s;
  s.base_pose = {0.04, -0.03, 0.08};
  s.arm = {0.05, -0.7, -0.05, -2.3, 0.08, 1.6, 0.7};
  const double yaw = 0.2;
  s.object_pose = {0.94, 0.03, 0.60, 0.0, 0.0, std::sin(0.5 * yaw), std::cos(0.5 * yaw)};
  return s;
}

/// Drive `b` for a while so the next reset has a history to erase.
void wander(Backend & b, const ActionMaker & make, int ticks)
{
  for (int i = 0; i < ticks; ++i) {
    (void)b.step(i % 2 ? make.delta({0.4, -0.2, 0.3, 0.1, 0.0, -0.2}) : make.twist(0.3, -0.1, 0.4));
    (void)b.step(make.gripper(0.01));
  }
}

/// An episode: reset to `s`, then `ticks` steps of a fixed action script. @return the snapshots.
std::vector<Snapshot> episode(Backend & b, const ActionMaker & make, const InitialState & s,
                              int ticks)
{
  EXPECT_TRUE(b.reset(s));
  std::vector<Snapshot> out;
  for (int i = 0; i < ticks; ++i) {
    const hal::EnvAction a =
        i < ticks / 2 ? make.delta({0.3, 0.1, -0.2, 0.0, 0.1, 0.0}) : make.twist(0.2, 0.1, -0.3);
    (void)b.step(a);
    Snapshot sn = snap(b);
    sn.sim_time_ns = 0;  // the episodes run at different sim times; everything else must match
    sn.ticks = sn.physics_steps = 0;
    out.push_back(sn);
  }
  return out;
}

void expect_identical(const std::vector<Snapshot> & a, const std::vector<Snapshot> & b)
{
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].position, b[k].position) << "tick " << k;
    ASSERT_EQ(a[k].velocity, b[k].velocity) << "tick " << k;
    ASSERT_EQ(a[k].effort, b[k].effort) << "tick " << k;
    ASSERT_EQ(a[k].object_position, b[k].object_position) << "tick " << k;
    ASSERT_EQ(a[k].ee_position, b[k].ee_position) << "tick " << k;
  }
}

class MujocoEpisodeReset : public ::testing::Test
{
protected:
  hal::RobotDescription d_ = testing::description();
  ActionMaker make_{d_};
};

TEST_F(MujocoEpisodeReset, sets_the_state_and_keeps_the_clock)
{
  MujocoBackend b(d_, "", k20Hz);
  ASSERT_TRUE(b.can_reset());
  wander(b, make_, 20);
  const Snapshot before = snap(b);
  const double mujoco_before = b.mujoco_time();
  const InitialState s = some_state();
  ASSERT_TRUE(b.reset(s));
  const Snapshot after = snap(b);
  EXPECT_EQ(after.sim_time_ns, before.sim_time_ns);
  EXPECT_EQ(after.ticks, before.ticks);
  EXPECT_EQ(b.mujoco_time(), mujoco_before);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(after.position[i], s.base_pose[i]);
  for (std::size_t k = 0; k < 7; ++k) EXPECT_EQ(after.position[3 + k], s.arm[k]);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(after.velocity[i], 0.0);
  EXPECT_NEAR(after.gripper_opening, 0.08, 1e-12);  // the hand opens again
  ASSERT_TRUE(after.has_object);
  EXPECT_EQ(after.object_position, (std::array<double, 3>{0.94, 0.03, 0.60}));
  EXPECT_DOUBLE_EQ(after.object_orientation[2], s.object_pose[5]);
  EXPECT_DOUBLE_EQ(after.object_orientation[3], s.object_pose[6]);
  ASSERT_EQ(b.step(make_.idle()), StepResult::kOk);
  EXPECT_EQ(snap(b).sim_time_ns, before.sim_time_ns + k20Hz);
  EXPECT_GT(b.mujoco_time(), mujoco_before);
}

TEST_F(MujocoEpisodeReset, same_state_and_actions_give_the_same_episode_whatever_came_before)
{
  MujocoBackend fresh(d_, "", k20Hz);
  const std::vector<Snapshot> first = episode(fresh, make_, some_state(), 30);
  MujocoBackend used(d_, "", k20Hz);
  wander(used, make_, 60);
  const std::vector<Snapshot> second = episode(used, make_, some_state(), 30);
  expect_identical(first, second);
  const std::vector<Snapshot> third = episode(used, make_, some_state(), 30);  // back to back
  expect_identical(first, third);
}

TEST_F(MujocoEpisodeReset, a_drawn_state_starts_a_calm_episode)
{
  // Every seed's kettle must rest on the table and the arm hold, not start with a collision.
  const hal::EpisodeRules rules(d_);
  MujocoBackend b(d_, "", k20Hz);
  hal::TickCommand hold;
  hold.joints.hold_arm = true;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    const InitialState s = rules.draw(seed);
    ASSERT_TRUE(b.reset(s));
    for (int i = 0; i < 20; ++i) ASSERT_EQ(b.step(make_(hold)), StepResult::kOk);
    const Snapshot sn = snap(b);
    EXPECT_NEAR(sn.object_position[2], 0.60, 0.01) << "seed " << seed;
    EXPECT_NEAR(sn.object_position[0], s.object_pose[0], 0.01) << "seed " << seed;
    for (std::size_t k = 0; k < 7; ++k) {
      EXPECT_NEAR(sn.position[3 + k], s.arm[k], 0.02) << "seed " << seed << " joint " << k;
    }
  }
}

TEST(TwinEpisodeReset, sets_the_state_keeps_the_clock_and_repeats_exactly)
{
  const hal::RobotDescription d = testing::description();
  const ActionMaker make(d);
  DigitalTwin twin(d, "", k20Hz);
  ASSERT_TRUE(twin.can_reset());
  wander(twin, make, 20);
  const Snapshot before = snap(twin);
  const InitialState s = some_state();
  ASSERT_TRUE(twin.reset(s));
  const Snapshot after = snap(twin);
  EXPECT_EQ(after.sim_time_ns, before.sim_time_ns);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(after.position[i], s.base_pose[i]);
  for (std::size_t k = 0; k < 7; ++k) EXPECT_EQ(after.position[3 + k], s.arm[k]);
  EXPECT_EQ(after.position[10], kTwinHomePosition[10]);
  EXPECT_EQ(after.last_cartesian_delta, (std::array<double, 6>{}));

  DigitalTwin fresh(d, "", k20Hz);
  expect_identical(episode(fresh, make, s, 30), episode(twin, make, s, 30));
}

}  // namespace
}  // namespace openral::sim
