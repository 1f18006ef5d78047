// The tick loop's command-source arbitration (SourceArbiter wired to the accumulator).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "hal_fixtures.hpp"
#include "openral_hal/node/tick_loop.hpp"
#include "openral_sim/digital_twin.hpp"
#include "twin_loop_test.hpp"

namespace openral::hal
{
namespace
{

using testing::cartesian_chunk;
using testing::gripper_chunk;

constexpr std::uint64_t kA = 0x101, kB = 0x202;

class TickSourcesTest : public testing::TwinLoopTest  // default config: command_timeout 20 ticks
{
protected:
  void push(const AnyChunk & c, std::uint64_t source)
  {
    ASSERT_TRUE(channels_->input.try_push(SourcedChunk{c, source}));
  }
  const TickRecord & tick()
  {
    loop_->tick(0);
    return loop_->last_record();
  }
  std::vector<DropReason> drops()
  {
    std::vector<DropReason> out;
    DropRecord d;
    while (channels_->drops.try_pop(d)) out.push_back(d.refusal.reason);
    return out;
  }
};

TEST_F(TickSourcesTest, a_second_live_source_is_refused_and_never_mixes_into_a_trace)
{
  push(cartesian_chunk(5, 2, {0.1}), kA);
  push(gripper_chunk(5, 2, {0.04}), kB);  // same trace id, another source
  push(cartesian_chunk(6, 1, {0.3}), kB);
  ASSERT_EQ(tick().counters.pending, 1u);  // trace 5 waits max_wait for a chunk only B sent
  const TickRecord & r = tick();
  EXPECT_EQ(r.active_source, kA);
  EXPECT_EQ(r.counters.dropped[static_cast<std::size_t>(DropReason::kSourceConflict)], 2u);
  EXPECT_EQ(r.counters.partial_flushes, 1u);  // trace 5 went without B's gripper chunk
  EXPECT_EQ(r.counters.last_applied_trace_id, 5u);
  EXPECT_DOUBLE_EQ(r.snapshot.last_cartesian_delta[0], 0.1);
  EXPECT_EQ(drops(),
            (std::vector<DropReason>{DropReason::kSourceConflict, DropReason::kSourceConflict}));
  EXPECT_TRUE(r.counters.conserved());
  EXPECT_EQ(r.source_takeovers, 0u);
}

TEST_F(TickSourcesTest, a_restarted_source_counting_from_one_takes_over_once_the_old_one_is_gone)
{
  push(cartesian_chunk(100, 1, {0.1}), kA);
  ASSERT_EQ(tick().counters.last_applied_trace_id, 100u);
  push(cartesian_chunk(1, 1, {0.2}), kB);
  ASSERT_EQ(tick().counters.dropped[static_cast<std::size_t>(DropReason::kSourceConflict)], 1u);
  ASSERT_TRUE(channels_->sources_gone.try_push(kA));
  push(cartesian_chunk(1, 1, {0.2}), kB);
  const TickRecord & r = tick();
  EXPECT_EQ(r.active_source, kB);
  EXPECT_EQ(r.source_takeovers, 1u);
  EXPECT_EQ(r.counters.last_applied_trace_id, 1u);
  EXPECT_EQ(r.counters.dropped[static_cast<std::size_t>(DropReason::kStale)], 0u);
  EXPECT_DOUBLE_EQ(r.snapshot.last_cartesian_delta[0], 0.2);
  EXPECT_TRUE(r.counters.conserved());
}

TEST_F(TickSourcesTest, a_silent_source_loses_control_after_command_timeout)
{
  push(cartesian_chunk(50, 1, {0.1}), kA);
  (void)tick();  // tick 0: A active
  for (std::uint32_t t = 1; t < config_.command_timeout_ticks; ++t) {
    push(cartesian_chunk(t, 1, {0.2}), kB);
    ASSERT_EQ(tick().active_source, kA) << "tick " << t;
  }
  push(cartesian_chunk(1, 1, {0.2}), kB);  // tick == command_timeout: A has been silent long enough
  const TickRecord & r = tick();
  EXPECT_EQ(r.active_source, kB);
  EXPECT_EQ(r.counters.last_applied_trace_id, 1u);
  EXPECT_EQ(r.counters.dropped[static_cast<std::size_t>(DropReason::kSourceConflict)],
            config_.command_timeout_ticks - 1);
  EXPECT_TRUE(r.counters.conserved());
}

TEST_F(TickSourcesTest, a_takeover_drops_the_previous_sources_pending_chunks_superseded)
{
  push(cartesian_chunk(7, 2, {0.1}), kA);  // waits up to max_wait for its second chunk
  ASSERT_EQ(tick().counters.pending, 1u);
  ASSERT_TRUE(channels_->sources_gone.try_push(kA));  // read before the queue: B takes over at once
  push(cartesian_chunk(1, 1, {0.4}), kB);
  const TickRecord & r = tick();
  EXPECT_EQ(r.active_source, kB);
  EXPECT_EQ(r.counters.dropped[static_cast<std::size_t>(DropReason::kSuperseded)], 1u);
  EXPECT_EQ(r.counters.last_applied_trace_id, 1u);
  EXPECT_TRUE(r.counters.conserved());
}

TEST_F(TickSourcesTest, losses_reported_by_dds_are_counted_lost_in_transit)
{
  channels_->lost_in_transit.store(3);
  const TickRecord & r = tick();
  EXPECT_EQ(r.counters.dropped[static_cast<std::size_t>(DropReason::kLostInTransit)], 3u);
  EXPECT_EQ(r.counters.received, 3u);
  EXPECT_TRUE(r.counters.conserved());
}

}  // namespace
}  // namespace openral::hal
