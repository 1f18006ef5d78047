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
  EXPECT_EQ(acc_->counters().cmd_vel_received, 1u);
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
  acc_->offer(cartesian_chunk(2, 1, {0.0}));  // a new arm-only command must not revive the old target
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
  const auto& k = acc_->counters();
  EXPECT_EQ(k.received, 3u);
  EXPECT_EQ(k.dropped[static_cast<std::size_t>(DropReason::kWrongWidth)], 1u);
  EXPECT_EQ(k.dropped[static_cast<std::size_t>(DropReason::kQueueFull)], 2u);
  EXPECT_EQ(drops(*acc_).size(), 3u);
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
          case 0: acc_->offer(cartesian_chunk(trace, count, {0.1})); break;
          case 1: acc_->offer(twist_chunk(trace, count, {0.1})); break;
          case 2: acc_->offer(gripper_chunk(trace, count, {0.01})); break;
          default: acc_->offer(joint_chunk<JointPositionChunk10>(trace, count, 0.1)); break;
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
