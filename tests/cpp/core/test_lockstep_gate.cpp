#include "openral_hal/lockstep_gate.hpp"

#include <gtest/gtest.h>

#include "hal_fixtures.hpp"

namespace openral::hal
{
namespace
{

using testing::cartesian_chunk;
using testing::gripper_chunk;
using testing::twist_chunk;

constexpr std::int64_t kMs = 1000000;

class LockstepGateTest : public ::testing::Test
{
protected:
  LockstepGate gate_{LockstepConfig{50 * kMs, 1000 * kMs}};
};

TEST_F(LockstepGateTest, waits_for_ever_before_the_first_trace_and_ticks_when_one_is_complete)
{
  EXPECT_EQ(gate_.decide(0), LockstepWake::kWait);
  EXPECT_EQ(gate_.decide(3600000 * kMs), LockstepWake::kWait);  // no watchdog before any trace
  EXPECT_EQ(gate_.next_expiry_ns(), std::numeric_limits<std::int64_t>::max());
  gate_.observe(cartesian_chunk(1, 3, {0.1}), 10 * kMs);
  gate_.observe(gripper_chunk(1, 3, {0.04}), 10 * kMs);
  EXPECT_EQ(gate_.decide(11 * kMs), LockstepWake::kWait);
  gate_.observe(twist_chunk(1, 3, {0.2}), 12 * kMs);
  EXPECT_EQ(gate_.decide(12 * kMs), LockstepWake::kTrace);
  gate_.ticked(1, 13 * kMs);
  EXPECT_EQ(gate_.decide(13 * kMs), LockstepWake::kWait);
}

TEST_F(LockstepGateTest,
       a_partial_trace_flushes_after_max_wait_of_wall_time_and_stays_open_until_applied)
{
  gate_.observe(cartesian_chunk(4, 2, {0.1}), 100 * kMs);
  EXPECT_EQ(gate_.next_expiry_ns(), 150 * kMs);
  EXPECT_EQ(gate_.decide(149 * kMs), LockstepWake::kWait);
  EXPECT_EQ(gate_.decide(150 * kMs), LockstepWake::kMaxWait);
  gate_.ticked(0, 151 * kMs);  // the accumulator has not taken it yet (0 ticks waited)
  EXPECT_EQ(gate_.decide(151 * kMs), LockstepWake::kMaxWait);
  gate_.ticked(4, 152 * kMs);
  EXPECT_EQ(gate_.decide(152 * kMs), LockstepWake::kWait);
}

TEST_F(LockstepGateTest, stale_duplicate_and_inconsistent_chunks_do_not_complete_a_trace)
{
  gate_.observe(twist_chunk(1, 1, {0.1}), 0);
  gate_.ticked(1, 1 * kMs);
  gate_.observe(twist_chunk(1, 1, {0.1}), 2 * kMs);  // stale
  EXPECT_EQ(gate_.decide(2 * kMs), LockstepWake::kWait);
  gate_.observe(twist_chunk(2, 2, {0.1}), 3 * kMs);
  gate_.observe(twist_chunk(2, 2, {0.1}), 3 * kMs);     // duplicate mode
  gate_.observe(gripper_chunk(2, 3, {0.04}), 3 * kMs);  // disagrees on chunk_count
  EXPECT_EQ(gate_.decide(4 * kMs), LockstepWake::kWait);
  gate_.observe(gripper_chunk(2, 2, {0.04}), 5 * kMs);
  EXPECT_EQ(gate_.decide(5 * kMs), LockstepWake::kTrace);
}

TEST_F(LockstepGateTest, a_newer_trace_takes_over_and_its_own_first_chunk_starts_max_wait)
{
  gate_.observe(cartesian_chunk(1, 2, {0.1}), 0);
  gate_.observe(cartesian_chunk(2, 2, {0.1}), 30 * kMs);
  EXPECT_EQ(gate_.decide(60 * kMs), LockstepWake::kWait);
  gate_.observe(gripper_chunk(1, 2, {0.04}), 61 * kMs);  // completes only the older trace
  EXPECT_EQ(gate_.decide(61 * kMs), LockstepWake::kWait);
  EXPECT_EQ(gate_.decide(80 * kMs), LockstepWake::kMaxWait);
}

TEST_F(LockstepGateTest,
       after_a_trace_silence_of_command_timeout_means_one_watchdog_tick_per_timeout)
{
  gate_.observe(twist_chunk(1, 1, {0.1}), 0);
  gate_.ticked(1, 0);
  EXPECT_EQ(gate_.decide(999 * kMs), LockstepWake::kWait);
  EXPECT_EQ(gate_.next_expiry_ns(), 1000 * kMs);
  EXPECT_EQ(gate_.decide(1000 * kMs), LockstepWake::kWatchdog);
  gate_.ticked(1, 1000 * kMs);
  EXPECT_EQ(gate_.decide(1500 * kMs), LockstepWake::kWait);
  EXPECT_EQ(gate_.decide(2000 * kMs), LockstepWake::kWatchdog);
}

TEST(LockstepGate, without_a_watchdog_timeout_silence_after_a_trace_never_ticks)
{
  LockstepGate gate(LockstepConfig{50 * kMs, 0});
  gate.observe(twist_chunk(1, 1, {0.1}), 0);
  gate.ticked(1, 0);
  EXPECT_EQ(gate.decide(3600000 * kMs), LockstepWake::kWait);
  EXPECT_EQ(gate.next_expiry_ns(), std::numeric_limits<std::int64_t>::max());
}

TEST_F(LockstepGateTest,
       restart_forgets_what_was_pending_and_disarms_the_watchdog_until_the_next_trace)
{
  gate_.observe(twist_chunk(1, 1, {0.1}), 0);
  gate_.ticked(1, 0);
  gate_.observe(cartesian_chunk(2, 2, {0.1}), 10 * kMs);  // retired by the episode reset
  gate_.restart(1);
  EXPECT_EQ(gate_.decide(3600000 * kMs), LockstepWake::kWait);  // no max_wait, no watchdog
  gate_.observe(twist_chunk(1, 1, {0.1}), 20 * kMs);            // stale: trace order carries on
  EXPECT_EQ(gate_.decide(20 * kMs), LockstepWake::kWait);
  gate_.observe(twist_chunk(3, 1, {0.1}), 30 * kMs);
  EXPECT_EQ(gate_.decide(30 * kMs), LockstepWake::kTrace);
  gate_.ticked(3, 30 * kMs);
  EXPECT_EQ(gate_.decide(1030 * kMs), LockstepWake::kWatchdog);
}

}  // namespace
}  // namespace openral::hal
