// Accumulator::begin_episode, what an episode reset does to the trace-id accumulator: pending
// chunks are retired and counted, nothing of the old episode steers the new one, and counters
// and trace order carry on.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "hal_fixtures.hpp"
#include "openral_hal/accumulator.hpp"

namespace openral::hal
{
namespace
{

using testing::cartesian_chunk;
using testing::gripper_chunk;
using testing::twist_chunk;

constexpr auto kEpisodeReset = static_cast<std::size_t>(DropReason::kEpisodeReset);

TEST(AccumulatorBeginEpisode, retires_pending_chunks_as_episode_reset_and_conserves)
{
  auto acc = std::make_unique<Accumulator>(AccumulatorConfig{});
  acc->offer(twist_chunk(1, 1, {0.3}));
  (void)acc->resolve();
  acc->drain_drops([](const Refusal &) {});
  acc->offer(twist_chunk(2, 3, {0.1}));  // two partial traces wait
  acc->offer(cartesian_chunk(2, 3, {0.1}));
  acc->offer(gripper_chunk(3, 2, {0.02}));
  ASSERT_EQ(acc->counters().pending, 3u);
  acc->begin_episode();
  const AccumulatorCounters & k = acc->counters();
  EXPECT_EQ(k.pending, 0u);
  EXPECT_EQ(k.dropped[kEpisodeReset], 3u);
  EXPECT_EQ(k.received, 4u);
  EXPECT_EQ(k.applied, 1u);
  EXPECT_TRUE(k.conserved());
  std::vector<Refusal> events;
  acc->drain_drops([&](const Refusal & r) { events.push_back(r); });
  ASSERT_EQ(events.size(), 3u);
  for (const Refusal & r : events) {
    EXPECT_EQ(r.reason, DropReason::kEpisodeReset);
    EXPECT_NE(r.trace_id, 0u);
  }
}

TEST(AccumulatorBeginEpisode, the_new_episode_starts_held_as_a_fresh_accumulator_does)
{
  auto acc = std::make_unique<Accumulator>(AccumulatorConfig{});
  acc->offer(twist_chunk(1, 3, std::vector<double>(10, 0.3)));
  acc->offer(cartesian_chunk(1, 3, std::vector<double>(10, 0.5)));
  acc->offer(gripper_chunk(1, 3, {0.01}));
  acc->offer_cmd_vel(BodyTwist{});
  const TickCommand driven = acc->resolve();
  ASSERT_FALSE(driven.watchdog_tripped);
  ASSERT_TRUE(driven.gripper_commanded);

  acc->begin_episode();
  const TickCommand first = acc->resolve();
  auto fresh = std::make_unique<Accumulator>(AccumulatorConfig{});
  const TickCommand reference = fresh->resolve();
  EXPECT_TRUE(first.watchdog_tripped);
  EXPECT_EQ(first.trace_id, 0u);  // the old trace's rows never come back
  EXPECT_FALSE(first.gripper_commanded);
  EXPECT_FALSE(acc->cmd_vel_active());
  EXPECT_EQ(first.joints.hold_arm, reference.joints.hold_arm);
  EXPECT_EQ(first.joints.arm, reference.joints.arm);
  EXPECT_EQ(first.joints.base, reference.joints.base);
  EXPECT_EQ(first.base_twist.twist, reference.base_twist.twist);
  EXPECT_EQ(first.cartesian.delta, reference.cartesian.delta);
}

TEST(AccumulatorBeginEpisode, trace_order_carries_on_across_episodes)
{
  auto acc = std::make_unique<Accumulator>(AccumulatorConfig{});
  acc->offer(twist_chunk(5, 1, {0.3}));
  (void)acc->resolve();
  acc->begin_episode();
  acc->offer(twist_chunk(5, 1, {0.3}));  // an old id is still stale
  EXPECT_EQ(acc->counters().dropped[static_cast<std::size_t>(DropReason::kStale)], 1u);
  acc->offer(twist_chunk(6, 1, {0.2}));
  const TickCommand cmd = acc->resolve();
  EXPECT_FALSE(cmd.watchdog_tripped);
  EXPECT_EQ(cmd.trace_id, 6u);
  EXPECT_DOUBLE_EQ(cmd.base_twist.twist[0], 0.2);
  EXPECT_TRUE(acc->counters().conserved());
}

}  // namespace
}  // namespace openral::hal
