#include "openral_hal/accumulator.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "hal_fixtures.hpp"
#include "openral_hal/config_error.hpp"

namespace openral::hal
{
namespace
{

using testing::cartesian_chunk;
using testing::gripper_chunk;
using testing::joint_chunk;
using testing::twist_chunk;

std::vector<Refusal> drops(Accumulator & acc)
{
  std::vector<Refusal> out;
  acc.drain_drops([&out](const Refusal & r) { out.push_back(r); });
  return out;
}

class AccumulatorTest : public ::testing::Test
{
protected:
  AccumulatorConfig config_{};
  std::unique_ptr<Accumulator> acc_ = std::make_unique<Accumulator>(config_);
  void reset(const AccumulatorConfig & c) { acc_ = std::make_unique<Accumulator>(c); }
};

TEST_F(AccumulatorTest, complete_trace_becomes_one_merged_command)
{
  acc_->offer(cartesian_chunk(1, 3, {0.5}));
  acc_->offer(twist_chunk(1, 3, {0.3}));
  acc_->offer(gripper_chunk(1, 3, {0.02}));
  const TickCommand cmd = acc_->resolve();
  EXPECT_EQ(cmd.trace_id, 1u);
  EXPECT_DOUBLE_EQ(cmd.cartesian.delta[0], 0.5);
  EXPECT_DOUBLE_EQ(cmd.base_twist.twist[0], 0.3);
  EXPECT_TRUE(cmd.gripper_commanded);
  EXPECT_DOUBLE_EQ(cmd.gripper_opening, 0.02);
  EXPECT_FALSE(cmd.watchdog_tripped);
  EXPECT_EQ(acc_->counters().applied, 3u);
  EXPECT_EQ(acc_->counters().partial_flushes, 0u);
  EXPECT_TRUE(acc_->counters().conserved());
}

TEST_F(AccumulatorTest, incomplete_trace_waits_until_max_wait_then_flushes_partial)
{
  AccumulatorConfig c;
  c.max_wait_ticks = 2;
  reset(c);
  acc_->offer(cartesian_chunk(1, 3, {0.5}));
  acc_->offer(twist_chunk(1, 3, {0.3}));
  EXPECT_EQ(acc_->resolve().trace_id, 0u);  // waited 0 ticks
  EXPECT_EQ(acc_->resolve().trace_id, 0u);  // waited 1 tick
  EXPECT_EQ(acc_->counters().pending, 2u);
  const TickCommand cmd = acc_->resolve();  // waited 2 ticks = max_wait
  EXPECT_EQ(cmd.trace_id, 1u);
  EXPECT_DOUBLE_EQ(cmd.cartesian.delta[0], 0.5);
  EXPECT_EQ(acc_->counters().partial_flushes, 1u);
  EXPECT_EQ(acc_->counters().applied, 2u);
  EXPECT_EQ(acc_->counters().pending, 0u);
  EXPECT_TRUE(acc_->counters().conserved());
}

TEST_F(AccumulatorTest, chunks_split_across_a_tick_boundary_still_merge_within_max_wait)
{
  acc_->offer(cartesian_chunk(1, 2, {0.5}));
  EXPECT_EQ(acc_->resolve().trace_id, 0u);
  acc_->offer(twist_chunk(1, 2, {0.3}));
  const TickCommand cmd = acc_->resolve();
  EXPECT_EQ(cmd.trace_id, 1u);
  EXPECT_EQ(acc_->counters().partial_flushes, 0u);
  EXPECT_EQ(acc_->counters().applied, 2u);
}

TEST_F(AccumulatorTest, newer_trace_chunk_flushes_the_older_partial_trace)
{
  AccumulatorConfig c;
  c.max_wait_ticks = 100;
  reset(c);
  acc_->offer(cartesian_chunk(1, 2, {0.5}));
  acc_->offer(cartesian_chunk(2, 2, {0.7}));
  const TickCommand cmd = acc_->resolve();
  EXPECT_EQ(cmd.trace_id, 1u);
  EXPECT_EQ(acc_->counters().partial_flushes, 1u);
  EXPECT_EQ(acc_->counters().pending, 1u);
  EXPECT_TRUE(acc_->counters().conserved());
}

TEST_F(AccumulatorTest, newest_complete_trace_wins_and_older_ones_are_superseded)
{
  acc_->offer(cartesian_chunk(1, 1, {0.1}));
  acc_->offer(cartesian_chunk(2, 1, {0.2}));
  acc_->offer(cartesian_chunk(3, 1, {0.3}));
  const TickCommand cmd = acc_->resolve();
  EXPECT_EQ(cmd.trace_id, 3u);
  EXPECT_DOUBLE_EQ(cmd.cartesian.delta[0], 0.3);
  EXPECT_EQ(acc_->counters().dropped[static_cast<std::size_t>(DropReason::kSuperseded)], 2u);
  const auto events = drops(*acc_);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].reason, DropReason::kSuperseded);
  EXPECT_TRUE(acc_->counters().conserved());
}

TEST_F(AccumulatorTest, trace_id_not_newer_than_last_applied_is_stale)
{
  acc_->offer(cartesian_chunk(5, 1, {0.1}));
  (void)acc_->resolve();
  acc_->offer(cartesian_chunk(5, 1, {0.1}));
  acc_->offer(cartesian_chunk(4, 1, {0.1}));
  EXPECT_EQ(acc_->counters().dropped[static_cast<std::size_t>(DropReason::kStale)], 2u);
  const auto events = drops(*acc_);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].trace_id, 4u);
  EXPECT_EQ(events[1].reason, DropReason::kStale);
  EXPECT_TRUE(acc_->counters().conserved());
}

TEST_F(AccumulatorTest, same_trace_and_mode_twice_is_duplicate)
{
  acc_->offer(cartesian_chunk(1, 2, {0.1}));
  acc_->offer(cartesian_chunk(1, 2, {0.9}));
  EXPECT_EQ(acc_->counters().dropped[static_cast<std::size_t>(DropReason::kDuplicate)], 1u);
  acc_->offer(twist_chunk(1, 2, {0.2}));
  const TickCommand cmd = acc_->resolve();
  EXPECT_DOUBLE_EQ(cmd.cartesian.delta[0], 0.1);  // the first one stands
  EXPECT_TRUE(acc_->counters().conserved());
}

TEST_F(AccumulatorTest, repeating_a_chunk_of_a_complete_trace_is_duplicate_not_inconsistent)
{
  acc_->offer(cartesian_chunk(5, 1, {0.1}));
  acc_->offer(cartesian_chunk(5, 1, {0.1}));
  EXPECT_EQ(acc_->counters().dropped[static_cast<std::size_t>(DropReason::kDuplicate)], 1u);
  EXPECT_EQ(acc_->counters().dropped[static_cast<std::size_t>(DropReason::kInconsistent)], 0u);
}

TEST_F(AccumulatorTest, chunk_without_rows_is_refused_as_bad_horizon)
{
  acc_->offer(gripper_chunk(1, 1, {}));
  EXPECT_EQ(acc_->counters().dropped[static_cast<std::size_t>(DropReason::kBadHorizon)], 1u);
  EXPECT_EQ(acc_->pending_traces(), 0u);
  for (int i = 0; i < 70; ++i) EXPECT_FALSE(acc_->resolve().gripper_commanded);
}

TEST_F(AccumulatorTest, header_disagreement_inside_a_trace_is_inconsistent)
{
  acc_->offer(cartesian_chunk(1, 2, {0.1}));
  acc_->offer(twist_chunk(1, 3, {0.2}));  // chunk_count differs
  AnyChunk other_stamp = gripper_chunk(1, 2, {0.04});
  std::get<GripperPositionChunk>(other_stamp).header.stamp_ns = 99;
  acc_->offer(other_stamp);
  EXPECT_EQ(acc_->counters().dropped[static_cast<std::size_t>(DropReason::kInconsistent)], 2u);
  EXPECT_TRUE(acc_->counters().conserved());
}

TEST_F(AccumulatorTest, more_distinct_modes_than_chunk_count_is_inconsistent)
{
  acc_->offer(cartesian_chunk(1, 1, {0.1}));
  acc_->offer(twist_chunk(1, 1, {0.2}));
  EXPECT_EQ(acc_->counters().dropped[static_cast<std::size_t>(DropReason::kInconsistent)], 1u);
}

TEST_F(AccumulatorTest, more_pending_traces_than_capacity_drops_the_oldest_as_overflow)
{
  AccumulatorConfig c;
  c.pending_capacity = 2;
  reset(c);
  acc_->offer(cartesian_chunk(1, 2, {0.1}));
  acc_->offer(twist_chunk(1, 2, {0.1}));
  acc_->offer(cartesian_chunk(2, 2, {0.2}));
  acc_->offer(cartesian_chunk(3, 2, {0.3}));
  EXPECT_EQ(acc_->counters().dropped[static_cast<std::size_t>(DropReason::kOverflow)], 2u);
  const auto events = drops(*acc_);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].trace_id, 1u);
  EXPECT_EQ(acc_->pending_traces(), 2u);
  EXPECT_TRUE(acc_->counters().conserved());
}

TEST_F(AccumulatorTest, overflow_never_lets_an_older_newcomer_beat_a_pending_newer_trace)
{
  AccumulatorConfig c;
  c.pending_capacity = 2;
  c.max_wait_ticks = 100;
  reset(c);
  acc_->offer(cartesian_chunk(10, 2, {0.1}));
  acc_->offer(cartesian_chunk(11, 2, {0.1}));
  acc_->offer(cartesian_chunk(8, 2, {0.1}));  // older than both: it is the one that overflows
  const auto events = drops(*acc_);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].trace_id, 8u);
  EXPECT_EQ(events[0].reason, DropReason::kOverflow);
  EXPECT_EQ(acc_->resolve().trace_id, 10u);  // flushed by the newer 11, never 8
}

TEST_F(AccumulatorTest, row_k_drives_the_kth_tick_and_exhausted_velocities_zero)
{
  acc_->offer(cartesian_chunk(1, 2, {0.1, 0.2, 0.3}));
  acc_->offer(twist_chunk(1, 2, {0.5, 0.6}));
  std::vector<double> dx, vx;
  for (int i = 0; i < 4; ++i) {
    const TickCommand cmd = acc_->resolve();
    dx.push_back(cmd.cartesian.delta[0]);
    vx.push_back(cmd.base_twist.twist[0]);
  }
  EXPECT_EQ(dx, (std::vector<double>{0.1, 0.2, 0.3, 0.0}));
  EXPECT_EQ(vx, (std::vector<double>{0.5, 0.6, 0.0, 0.0}));
}

TEST_F(AccumulatorTest, exhausted_gripper_and_joint_rows_hold)
{
  acc_->offer(gripper_chunk(1, 2, {0.01, 0.02}));
  acc_->offer(joint_chunk<JointPositionChunk7>(1, 2, 0.4));
  for (int i = 0; i < 5; ++i) (void)acc_->resolve();
  const TickCommand cmd = acc_->resolve();
  EXPECT_DOUBLE_EQ(cmd.gripper_opening, 0.02);
  EXPECT_TRUE(cmd.joints.arm);
  EXPECT_DOUBLE_EQ(cmd.joints.q[3], 0.4);
  EXPECT_DOUBLE_EQ(cmd.joints.q[9], 0.4);
}

TEST_F(AccumulatorTest, newer_trace_replaces_remaining_rows)
{
  acc_->offer(cartesian_chunk(1, 1, {0.1, 0.1, 0.1, 0.1}));
  (void)acc_->resolve();
  acc_->offer(twist_chunk(2, 1, {0.5}));
  const TickCommand cmd = acc_->resolve();
  EXPECT_EQ(cmd.trace_id, 2u);
  EXPECT_DOUBLE_EQ(cmd.cartesian.delta[0], 0.0);  // the leftover OSC rows are gone
  EXPECT_DOUBLE_EQ(cmd.base_twist.twist[0], 0.5);
}

TEST_F(AccumulatorTest, surfaces_a_trace_does_not_carry_follow_the_hold_and_zero_rules)
{
  acc_->offer(gripper_chunk(1, 2, {0.03}));
  acc_->offer(joint_chunk<JointPositionChunk7>(1, 2, 0.2));
  (void)acc_->resolve();
  acc_->offer(twist_chunk(2, 1, {0.4}));
  const TickCommand cmd = acc_->resolve();
  EXPECT_DOUBLE_EQ(cmd.cartesian.delta[0], 0.0);
  EXPECT_DOUBLE_EQ(cmd.gripper_opening, 0.03);
  EXPECT_TRUE(cmd.joints.arm);
  EXPECT_DOUBLE_EQ(cmd.joints.q[5], 0.2);
}

TEST_F(AccumulatorTest, before_any_gripper_command_the_gripper_is_uncommanded)
{
  acc_->offer(cartesian_chunk(1, 1, {0.1}));
  EXPECT_FALSE(acc_->resolve().gripper_commanded);
}

TEST_F(AccumulatorTest, cartesian_delta_puts_the_arm_back_in_osc)
{
  acc_->offer(joint_chunk<JointPositionChunk7>(1, 1, 0.2));
  EXPECT_TRUE(acc_->resolve().joints.arm);
  acc_->offer(cartesian_chunk(2, 1, {0.1}));
  EXPECT_FALSE(acc_->resolve().joints.arm);
}

TEST_F(AccumulatorTest, wide_joint_rows_own_the_base_until_a_twist_arrives)
{
  acc_->offer(joint_chunk<JointPositionChunk11>(1, 1, 0.03));
  const TickCommand first = acc_->resolve();
  EXPECT_TRUE(first.joints.base);
  EXPECT_TRUE(first.joints.arm);
  EXPECT_DOUBLE_EQ(first.gripper_opening, 0.03);
  acc_->offer(twist_chunk(2, 1, {0.2}));
  EXPECT_FALSE(acc_->resolve().joints.base);
}

TEST_F(AccumulatorTest, cmd_vel_overrides_the_policy_base_until_it_expires)
{
  AccumulatorConfig c;
  c.cmd_vel_timeout_ticks = 3;
  c.command_timeout_ticks = 100;
  reset(c);
  acc_->offer(twist_chunk(1, 1, std::vector<double>(10, 0.1)));
  BodyTwist teleop;
  teleop.twist[0] = 0.8;
  teleop.twist[2] = 5.0;  // not planar: ignored
  acc_->offer_cmd_vel(teleop);
  std::vector<double> vx;
  for (int i = 0; i < 5; ++i) {
    const TickCommand cmd = acc_->resolve();
    vx.push_back(cmd.base_twist.twist[0]);
    EXPECT_DOUBLE_EQ(cmd.base_twist.twist[2], 0.0);
  }
  EXPECT_EQ(vx, (std::vector<double>{0.8, 0.8, 0.8, 0.1, 0.1}));
  EXPECT_EQ(acc_->counters().cmd_vel.received, 1u);
  EXPECT_EQ(acc_->counters().cmd_vel.applied, 1u);
}

TEST_F(AccumulatorTest, watchdog_trips_when_commands_stop_and_clears_on_a_new_one)
{
  AccumulatorConfig c;
  c.command_timeout_ticks = 3;
  reset(c);
  EXPECT_TRUE(acc_->resolve().watchdog_tripped);  // nothing ever commanded
  acc_->offer(twist_chunk(1, 1, std::vector<double>(10, 0.3)));
  EXPECT_FALSE(acc_->resolve().watchdog_tripped);
  EXPECT_FALSE(acc_->resolve().watchdog_tripped);
  EXPECT_FALSE(acc_->resolve().watchdog_tripped);
  const TickCommand stopped = acc_->resolve();
  EXPECT_TRUE(stopped.watchdog_tripped);
  EXPECT_DOUBLE_EQ(stopped.base_twist.twist[0], 0.0);  // base stops although rows remain
  acc_->offer(twist_chunk(2, 1, {0.3}));
  EXPECT_FALSE(acc_->resolve().watchdog_tripped);
}

/// A 7-wide joint trajectory: row k moves joint1 to 0.04 k [rad] (1.6 rad over 40 rows).
AnyChunk joint_trajectory(std::uint64_t trace, std::uint8_t count, std::size_t rows)
{
  JointPositionChunk7 c;
  c.header = testing::trace_header(trace, count);
  for (; c.horizon < rows; ++c.horizon) {
    c.rows[c.horizon].q[0] = 0.04 * static_cast<double>(c.horizon);
  }
  return c;
}

TEST_F(AccumulatorTest, watchdog_retires_a_running_joint_trajectory_and_the_arm_holds)
{
  AccumulatorConfig c;
  c.command_timeout_ticks = 20;
  reset(c);
  acc_->offer(joint_trajectory(1, 2, 40));
  std::vector<double> openings(40);
  for (std::size_t k = 0; k < 40; ++k) openings[k] = 0.002 * static_cast<double>(k);
  acc_->offer(gripper_chunk(1, 2, openings));
  for (int k = 0; k < 20; ++k) {
    const TickCommand cmd = acc_->resolve();
    ASSERT_FALSE(cmd.watchdog_tripped) << k;
    EXPECT_DOUBLE_EQ(cmd.joints.q[3], 0.04 * k);
    EXPECT_FALSE(cmd.joints.hold_arm);
  }
  for (int k = 20; k < 40; ++k) {  // the trip: no row of the trace is ever applied again
    const TickCommand cmd = acc_->resolve();
    ASSERT_TRUE(cmd.watchdog_tripped) << k;
    EXPECT_EQ(cmd.trace_id, 0u);
    EXPECT_TRUE(cmd.joints.hold_arm);                   // the backend holds the MEASURED position
    EXPECT_DOUBLE_EQ(cmd.joints.q[3], 0.04 * 19);       // the target does not move on either
    EXPECT_DOUBLE_EQ(cmd.gripper_opening, 0.002 * 19);  // the gripper holds
    EXPECT_DOUBLE_EQ(cmd.base_twist.twist[0], 0.0);
  }
}

TEST_F(AccumulatorTest, zero_cmd_vel_after_a_trip_revives_nothing_and_drives_only_the_base)
{
  AccumulatorConfig c;
  c.command_timeout_ticks = 20;
  c.cmd_vel_timeout_ticks = 5;
  reset(c);
  CartesianDeltaChunk up;
  up.header = testing::trace_header(1, 1);
  for (; up.horizon < 60; ++up.horizon) up.rows[up.horizon].delta[2] = 1.0;
  acc_->offer(up);
  for (int k = 0; k < 20; ++k) ASSERT_FALSE(acc_->resolve().watchdog_tripped);
  ASSERT_TRUE(acc_->resolve().watchdog_tripped);
  for (int k = 0; k < 10; ++k) {  // 0.5 s of zero cmd_vel at 20 Hz, as in the issue
    acc_->offer_cmd_vel(BodyTwist{});
    const TickCommand cmd = acc_->resolve();
    EXPECT_TRUE(cmd.watchdog_tripped);
    EXPECT_EQ(cmd.trace_id, 0u);
    EXPECT_DOUBLE_EQ(cmd.cartesian.delta[2], 0.0);
    EXPECT_TRUE(cmd.joints.hold_arm);
  }
  BodyTwist drive;
  drive.twist[0] = 0.4;
  acc_->offer_cmd_vel(drive);
  const TickCommand teleop = acc_->resolve();
  EXPECT_TRUE(teleop.watchdog_tripped);  // teleop drives the base, the arm stays held
  EXPECT_DOUBLE_EQ(teleop.base_twist.twist[0], 0.4);
  EXPECT_DOUBLE_EQ(teleop.cartesian.delta[2], 0.0);
  EXPECT_TRUE(teleop.joints.hold_arm);
}

TEST_F(AccumulatorTest,
       only_a_new_policy_trace_clears_the_watchdog_and_only_an_arm_surface_ends_the_hold)
{
  AccumulatorConfig c;
  c.command_timeout_ticks = 3;
  reset(c);
  acc_->offer(joint_trajectory(1, 1, 10));
  for (int k = 0; k < 4; ++k) (void)acc_->resolve();
  ASSERT_TRUE(acc_->watchdog_expired());
  acc_->offer(gripper_chunk(2, 1, {0.01}));
  const TickCommand gripper_only = acc_->resolve();
  EXPECT_FALSE(gripper_only.watchdog_tripped);
  EXPECT_TRUE(gripper_only.joints.hold_arm);  // no arm surface: the old joint target stays dead
  acc_->offer(cartesian_chunk(3, 1, {0.2}));
  const TickCommand osc = acc_->resolve();
  EXPECT_FALSE(osc.joints.hold_arm);
  EXPECT_FALSE(osc.joints.arm);
  EXPECT_DOUBLE_EQ(osc.cartesian.delta[0], 0.2);
}

TEST_F(AccumulatorTest, cmd_vel_has_its_own_counters_outside_the_chunk_identity)
{
  acc_->offer(cartesian_chunk(1, 1, {0.1}));
  (void)acc_->resolve();
  const AccumulatorCounters before = acc_->counters();
  acc_->offer_cmd_vel(BodyTwist{});
  acc_->refuse_cmd_vel(DropReason::kNonPlanarTwist);
  acc_->cmd_vel_lost_to_full_queue(5);
  (void)acc_->resolve();
  const AccumulatorCounters & k = acc_->counters();
  EXPECT_EQ(k.received, before.received);
  EXPECT_EQ(k.dropped, before.dropped);
  EXPECT_TRUE(drops(*acc_).empty());
  EXPECT_EQ(k.cmd_vel.received, 7u);
  EXPECT_EQ(k.cmd_vel.applied, 1u);
  EXPECT_EQ(k.cmd_vel.dropped[static_cast<std::size_t>(DropReason::kNonPlanarTwist)], 1u);
  EXPECT_EQ(k.cmd_vel.dropped[static_cast<std::size_t>(DropReason::kQueueFull)], 5u);
  EXPECT_TRUE(k.cmd_vel.conserved());
  EXPECT_TRUE(k.conserved());
}

TEST_F(AccumulatorTest, watchdog_releases_a_base_pose_target_so_the_base_stops)
{
  AccumulatorConfig c;
  c.command_timeout_ticks = 3;
  reset(c);
  acc_->offer(joint_chunk<JointPositionChunk10>(1, 1, 2.0));
  EXPECT_TRUE(acc_->resolve().joints.base);
  (void)acc_->resolve();
  (void)acc_->resolve();
  const TickCommand tripped = acc_->resolve();
  ASSERT_TRUE(tripped.watchdog_tripped);
  EXPECT_FALSE(tripped.joints.base);
  EXPECT_TRUE(tripped.joints.arm);  // the arm holds its joint targets
  acc_->offer(
      cartesian_chunk(2, 1, {0.0}));  // a new arm-only command must not revive the old target
  EXPECT_FALSE(acc_->resolve().joints.base);
}

TEST_F(AccumulatorTest, cmd_vel_releases_a_base_pose_target_for_good)
{
  AccumulatorConfig c;
  c.cmd_vel_timeout_ticks = 2;
  c.command_timeout_ticks = 100;
  reset(c);
  acc_->offer(joint_chunk<JointPositionChunk10>(1, 1, 2.0));
  EXPECT_TRUE(acc_->resolve().joints.base);
  acc_->offer_cmd_vel(BodyTwist{});
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(acc_->resolve().joints.base);  // also after expiry
}

TEST_F(AccumulatorTest, decoder_refusals_and_queue_losses_are_counted_as_received_and_dropped)
{
  Refusal r;
  r.reason = DropReason::kWrongWidth;
  r.trace_id = 9;
  acc_->refuse(r);
  acc_->lost_to_full_queue(2);
  const auto & k = acc_->counters();
  EXPECT_EQ(k.received, 3u);
  EXPECT_EQ(k.dropped[static_cast<std::size_t>(DropReason::kWrongWidth)], 1u);
  EXPECT_EQ(k.dropped[static_cast<std::size_t>(DropReason::kQueueFull)], 2u);
  EXPECT_EQ(drops(*acc_).size(), 3u);
  EXPECT_TRUE(k.conserved());
}

TEST_F(AccumulatorTest, a_loss_larger_than_the_drop_event_buffer_is_counted_whole_in_bounded_time)
{
  const std::uint64_t n = 1'000'000'000ULL;  // a loop per chunk would take seconds
  acc_->lost_to_sequence_gap(n);
  const auto & k = acc_->counters();
  EXPECT_EQ(k.received, n);
  EXPECT_EQ(k.dropped[static_cast<std::size_t>(DropReason::kSequenceGap)], n);
  EXPECT_EQ(drops(*acc_).size(), kMaxDropEventsPerTick);
  EXPECT_EQ(k.drop_events_lost, n - kMaxDropEventsPerTick);
  EXPECT_TRUE(k.conserved());
}

TEST_F(AccumulatorTest, bad_config_is_refused_naming_the_field)
{
  AccumulatorConfig c;
  c.pending_capacity = 0;
  try {
    Accumulator a(c);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError & e) {
    EXPECT_NE(std::string(e.what()).find("pending_capacity"), std::string::npos);
  }
}

TEST_F(AccumulatorTest, conservation_holds_under_random_interleavings)
{
  std::mt19937_64 rng(1234);
  for (int run = 0; run < 20; ++run) {
    AccumulatorConfig c;
    c.pending_capacity = 1 + rng() % 4;
    c.max_wait_ticks = static_cast<std::uint32_t>(rng() % 3);
    reset(c);
    std::uint64_t offered = 0;
    for (int tick = 0; tick < 200; ++tick) {
      const int n = static_cast<int>(rng() % 5);
      for (int i = 0; i < n; ++i) {
        // Mostly increasing ids with jitter, like several producers: every rule gets exercised.
        const std::uint64_t trace = 1 + static_cast<std::uint64_t>(tick) + rng() % 6;
        const auto count = static_cast<std::uint8_t>(1 + rng() % 4);
        switch (rng() % 4) {
          case 0:
            acc_->offer(cartesian_chunk(trace, count, {0.1}));
            break;
          case 1:
            acc_->offer(twist_chunk(trace, count, {0.1}));
            break;
          case 2:
            acc_->offer(gripper_chunk(trace, count, {0.01}));
            break;
          default:
            acc_->offer(joint_chunk<JointPositionChunk10>(trace, count, 0.1));
            break;
        }
        ++offered;
        ASSERT_TRUE(acc_->counters().conserved());
      }
      (void)acc_->resolve();
      (void)drops(*acc_);
      ASSERT_TRUE(acc_->counters().conserved()) << "run " << run << " tick " << tick;
    }
    EXPECT_EQ(acc_->counters().received, offered);
    EXPECT_GT(acc_->counters().traces_taken, 20u);  // the stream really flowed, not all STALE
  }
}

}  // namespace
}  // namespace openral::hal
