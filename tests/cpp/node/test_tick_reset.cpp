// Episode reset in the tick: performed between ticks only while the watchdog holds (the
// real-time rule of TickLoop::tick), acknowledged in the record either way, what the accumulator
// retires counted, and sim time never going back.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "fake_backend.hpp"
#include "hal_fixtures.hpp"
#include "openral_hal/node/tick_loop.hpp"
#include "openral_sim/digital_twin.hpp"

namespace openral::hal
{
namespace
{

using testing::cartesian_chunk;
using testing::gripper_chunk;
using testing::twist_chunk;

constexpr std::int64_t kPeriod = 50000000;
constexpr std::uint32_t kStatusEvery = 10;

ResetOrder order(std::uint64_t id, double base_x = 0.25)
{
  ResetOrder o;
  o.request_id = id;
  o.state.base_pose = {base_x, -0.1, 0.2};
  o.state.arm = {0.1, -0.7, 0.0, -2.3, 0.0, 1.6, 0.8};
  return o;
}

class TickResetTest : public ::testing::Test
{
protected:
  RobotDescription description_ = testing::shipped_description();
  std::unique_ptr<Channels> channels_ = std::make_unique<Channels>();
  testing::FakeBackend backend_{kPeriod};
  AccumulatorConfig config_{};  // command_timeout 20 ticks
  std::unique_ptr<TickLoop> loop_ = std::make_unique<TickLoop>(backend_, description_.layout(),
                                                               config_, *channels_, kStatusEvery);

  void push(const InputEvent & e) { ASSERT_TRUE(channels_->input.try_push(e)); }
  void request(const ResetOrder & o) { ASSERT_TRUE(channels_->resets.try_push(o)); }
  /// One tick; @return its record as the publisher gets it.
  TickRecord tick()
  {
    loop_->tick(0);
    auto rec = std::make_unique<TickRecord>();
    TickRecord last;
    while (channels_->records.try_pop(*rec)) last = *rec;
    return last;
  }
  std::vector<Refusal> drops()
  {
    std::vector<Refusal> out;
    DropRecord d;
    while (channels_->drops.try_pop(d)) out.push_back(d.refusal);
    return out;
  }
};

TEST_F(TickResetTest, before_any_trace_the_watchdog_holds_and_the_reset_is_performed)
{
  (void)tick();
  request(order(11));
  const TickRecord rec = tick();
  ASSERT_EQ(backend_.resets.size(), 1u);
  EXPECT_EQ(backend_.resets[0].base_pose[0], 0.25);
  EXPECT_EQ(rec.episode.episode_id, 1u);
  EXPECT_EQ(rec.episode.reset_request_id, 11u);
  EXPECT_EQ(rec.episode.last_result, ResetResult::kDone);
  EXPECT_EQ(rec.episode.resets_refused, 0u);
  EXPECT_EQ(rec.episode.episode_start_ns, 2 * kPeriod);  // the reset tick's own stamp
  EXPECT_EQ(rec.snapshot.sim_time_ns, 2 * kPeriod);      // and it still stepped once
  EXPECT_TRUE(rec.publish_status);  // the answer is never skipped by status_every_ticks
  const TickRecord next = tick();
  EXPECT_FALSE(next.publish_status);
  EXPECT_EQ(next.episode.episode_start_ns, 2 * kPeriod);
  EXPECT_EQ(next.episode.episode_id, 1u);
}

TEST_F(TickResetTest, refused_while_a_policy_drives_then_performed_once_the_watchdog_holds)
{
  std::uint64_t trace = 1;
  for (int i = 0; i < 5; ++i) {
    push(twist_chunk(trace++, 1, {0.1}));
    (void)tick();
  }
  request(order(3));
  push(twist_chunk(trace++, 1, {0.1}));
  TickRecord rec = tick();
  EXPECT_TRUE(backend_.resets.empty());
  EXPECT_EQ(rec.episode.last_result, ResetResult::kRefusedNotHeld);
  EXPECT_EQ(rec.episode.reset_request_id, 3u);
  EXPECT_EQ(rec.episode.resets_refused, 1u);
  EXPECT_EQ(rec.episode.episode_id, 0u);
  EXPECT_TRUE(rec.publish_status);
  EXPECT_FALSE(rec.watchdog_tripped);  // refused, the robot carries on
  for (std::uint32_t i = 0; i < config_.command_timeout_ticks; ++i) rec = tick();
  ASSERT_TRUE(rec.watchdog_tripped);
  request(order(4));
  rec = tick();
  EXPECT_EQ(backend_.resets.size(), 1u);
  EXPECT_EQ(rec.episode.last_result, ResetResult::kDone);
  EXPECT_EQ(rec.episode.reset_request_id, 4u);
  EXPECT_EQ(rec.episode.resets_refused, 1u);
  EXPECT_EQ(rec.episode.episode_id, 1u);
}

TEST_F(TickResetTest, pending_chunks_are_retired_counted_and_published_as_episode_reset)
{
  push(cartesian_chunk(1, 3, {0.1}));  // a partial trace the reset tick must not apply
  push(gripper_chunk(1, 3, {0.02}));
  request(order(5));
  const TickRecord rec = tick();
  ASSERT_EQ(rec.episode.last_result, ResetResult::kDone);
  const AccumulatorCounters & k = rec.counters;
  EXPECT_EQ(k.dropped[static_cast<std::size_t>(DropReason::kEpisodeReset)], 2u);
  EXPECT_EQ(k.pending, 0u);
  EXPECT_EQ(k.applied, 0u);
  EXPECT_TRUE(k.conserved());
  EXPECT_EQ(rec.trace_id, 0u);
  EXPECT_TRUE(rec.watchdog_tripped);  // the reset tick steps the hold command
  const std::vector<Refusal> events = drops();
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].reason, DropReason::kEpisodeReset);
  EXPECT_EQ(events[0].trace_id, 1u);
  ASSERT_FALSE(backend_.actions.empty());
  EXPECT_TRUE(backend_.actions.back().joints.hold_arm);
}

TEST_F(TickResetTest, reader_refusals_are_acknowledged_and_nothing_moves)
{
  ResetOrder bad = order(8);
  bad.refused = ResetResult::kRefusedInvalid;
  request(bad);
  const TickRecord rec = tick();
  EXPECT_TRUE(backend_.resets.empty());
  EXPECT_EQ(rec.episode.last_result, ResetResult::kRefusedInvalid);
  EXPECT_EQ(rec.episode.reset_request_id, 8u);
  EXPECT_EQ(rec.episode.resets_refused, 1u);
  EXPECT_EQ(rec.episode.episode_id, 0u);
}

TEST_F(TickResetTest, a_backend_without_reset_refuses_unsupported)
{
  backend_.resettable = false;
  request(order(9));
  const TickRecord rec = tick();
  EXPECT_EQ(rec.episode.last_result, ResetResult::kRefusedUnsupported);
  EXPECT_EQ(rec.episode.resets_refused, 1u);
}

TEST_F(TickResetTest, one_request_per_tick_and_lost_requests_count_as_refused)
{
  request(order(1));
  request(order(2));
  channels_->resets_lost.fetch_add(3);
  TickRecord rec = tick();
  EXPECT_EQ(rec.episode.reset_request_id, 1u);
  EXPECT_EQ(rec.episode.resets_refused, 3u);
  rec = tick();
  EXPECT_EQ(rec.episode.reset_request_id, 2u);
  EXPECT_EQ(rec.episode.episode_id, 2u);
  EXPECT_EQ(backend_.resets.size(), 2u);
}

TEST(TickResetTwin, sim_time_keeps_increasing_and_the_reset_tick_shows_the_initial_state)
{
  const RobotDescription d = testing::shipped_description();
  auto channels = std::make_unique<Channels>();
  sim::DigitalTwin twin(d, "", kPeriod);
  TickLoop loop(twin, d.layout(), AccumulatorConfig{}, *channels);
  auto rec = std::make_unique<TickRecord>();
  std::int64_t last_stamp = -1;
  const auto run = [&](int n) {
    for (int i = 0; i < n; ++i) {
      loop.tick(0);
      while (channels->records.try_pop(*rec)) {
        EXPECT_GT(rec->snapshot.sim_time_ns, last_stamp);
        last_stamp = rec->snapshot.sim_time_ns;
      }
    }
  };
  std::uint64_t trace = 1;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(channels->input.try_push(twist_chunk(trace++, 1, {0.5})));
    run(1);
  }
  run(25);  // the watchdog trips
  const ResetOrder o = order(21, -0.3);
  ASSERT_TRUE(channels->resets.try_push(o));
  run(1);
  EXPECT_EQ(rec->episode.last_result, ResetResult::kDone);
  EXPECT_EQ(rec->episode.episode_start_ns, rec->snapshot.sim_time_ns);
  EXPECT_EQ(rec->snapshot.sim_time_ns, 36 * kPeriod);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(rec->snapshot.position[i], o.state.base_pose[i]);
  for (std::size_t k = 0; k < 7; ++k) EXPECT_EQ(rec->snapshot.position[3 + k], o.state.arm[k]);
  ASSERT_TRUE(channels->input.try_push(twist_chunk(trace++, 1, {0.5})));
  run(3);
  EXPECT_FALSE(rec->watchdog_tripped);
  EXPECT_GT(rec->snapshot.position[0], o.state.base_pose[0]);
}

}  // namespace
}  // namespace openral::hal
