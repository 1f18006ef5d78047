// The demo's pick, scripted and closed-loop on snapshot data only, through the MuJoCo backend
// with the default (ADR) layout at 20 Hz: drive to the table, hover over the handle, descend,
// close, lift >= 10 cm and hold.

#include <gtest/gtest.h>

#include <cstdio>

#include "openral_sim/mujoco_backend.hpp"
#include "openral_sim/scripted_pick.hpp"
#include "sim_test_util.hpp"

namespace openral::sim
{
namespace
{

using testing::ActionMaker;
using testing::snap;

TEST(ScriptedPick, picks_the_kettle_by_its_handle_and_holds_it_10_cm_up)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  MujocoBackend b(d, "", testing::k20Hz);
  ScriptedPick script;
  const Snapshot start = snap(b);
  const double table_z = start.object_position[2];
  PickPhase last = script.phase();
  int ticks = 0;
  double min_lift_during_hold = 1e9;
  while (script.phase() != PickPhase::kDone && script.phase() != PickPhase::kFailed &&
         ticks < 1500) {
    const Snapshot s = snap(b);
    const hal::TickCommand cmd = script.next(s);
    if (script.phase() != last) {
      std::printf(
          "tick %4d  %-8s -> %-8s ee (%.3f %.3f %.3f) obj (%.3f %.3f %.3f) open %.4f base %.3f\n",
          ticks, pick_phase_name(last), pick_phase_name(script.phase()), s.ee_position[0],
          s.ee_position[1], s.ee_position[2], s.object_position[0], s.object_position[1],
          s.object_position[2], s.gripper_opening, s.base_pose[0]);
      last = script.phase();
    }
    ASSERT_EQ(b.step(make(cmd)), StepResult::kOk) << "tick " << ticks;
    if (script.phase() == PickPhase::kHold) {
      min_lift_during_hold = std::min(min_lift_during_hold, snap(b).object_position[2] - table_z);
    }
    ++ticks;
  }
  const Snapshot end = snap(b);
  std::printf("done after %d ticks (%.2f s): object lifted %.3f m, opening %.4f m\n", ticks,
              static_cast<double>(end.sim_time_ns) * 1e-9, end.object_position[2] - table_z,
              end.gripper_opening);
  ASSERT_EQ(script.phase(), PickPhase::kDone) << pick_phase_name(script.phase());
  EXPECT_GE(end.object_position[2] - table_z, 0.10);
  EXPECT_GE(min_lift_during_hold, 0.10);
  EXPECT_EQ(b.budget_overflows(), 0u);  // the contact budget held throughout the grasp
  // Holding something: the fingers stop on the 2 cm handle instead of closing.
  EXPECT_GT(end.gripper_opening, 0.015);
  EXPECT_LT(end.gripper_opening, 0.03);
}

TEST(ScriptedPick, tolerates_one_tick_of_observation_latency_as_over_dds)
{
  // The demo client sees the snapshot published after tick k while tick k+1 is already under
  // way: feed the script the snapshot from one tick earlier.
  const auto d = testing::description();
  const testing::ActionMaker make(d);
  MujocoBackend b(d, "", testing::k20Hz);
  ScriptedPick script;
  const double table_z = testing::snap(b).object_position[2];
  Snapshot delayed = testing::snap(b);
  int ticks = 0;
  while (script.phase() != PickPhase::kDone && script.phase() != PickPhase::kFailed &&
         ticks < 1500) {
    const hal::TickCommand cmd = script.next(delayed);
    delayed = testing::snap(b);
    ASSERT_EQ(b.step(make(cmd)), StepResult::kOk);
    ++ticks;
  }
  ASSERT_EQ(script.phase(), PickPhase::kDone) << pick_phase_name(script.phase());
  EXPECT_GE(testing::snap(b).object_position[2] - table_z, 0.10);
}

}  // namespace
}  // namespace openral::sim
