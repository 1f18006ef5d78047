#include "openral_hal/node/tick_loop.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "fake_backend.hpp"
#include "hal_fixtures.hpp"
#include "openral_sim/digital_twin.hpp"
#include "openral_sim/mujoco_backend.hpp"
#include "twin_loop_test.hpp"

namespace openral::hal
{
namespace
{

using testing::cartesian_chunk;
using testing::gripper_chunk;
using testing::twist_chunk;

constexpr std::int64_t kPeriod = testing::kTwinLoopPeriod;

class TickLoopTest : public testing::TwinLoopTest
{
protected:
  void push(const InputEvent & e) { ASSERT_TRUE(channels_->input.try_push(e)); }
  sim::Snapshot snapshot() const
  {
    sim::Snapshot s;
    backend_->snapshot(s);
    return s;
  }
};

TEST_F(TickLoopTest, three_chunks_of_one_trace_make_exactly_one_step)
{
  push(cartesian_chunk(1, 3, {0.5}));
  push(twist_chunk(1, 3, {0.2}));
  push(gripper_chunk(1, 3, {0.075}));  // inside one tick of gripper travel from open (0.08)
  loop_->tick(0);
  const sim::Snapshot s = snapshot();
  EXPECT_EQ(s.ticks, 1u);
  EXPECT_EQ(s.physics_steps, 1u);
  EXPECT_EQ(s.sim_time_ns, kPeriod);
  EXPECT_DOUBLE_EQ(s.last_cartesian_delta[0], 0.5);
  EXPECT_DOUBLE_EQ(s.gripper_opening, 0.075);
  EXPECT_EQ(loop_->accumulator().counters().applied, 3u);
}

TEST_F(TickLoopTest, sim_time_advances_one_period_per_tick_however_many_chunks_arrive)
{
  std::uint64_t trace = 1;
  for (int tick = 1; tick <= 30; ++tick) {
    for (int burst = 0; burst < tick % 7; ++burst, ++trace) {
      push(cartesian_chunk(trace, 1, {0.1}));
    }
    loop_->tick(0);
    EXPECT_EQ(snapshot().sim_time_ns, tick * kPeriod);
  }
  EXPECT_EQ(snapshot().physics_steps, 30u);
}

TEST_F(TickLoopTest, every_tick_hands_one_record_to_the_publisher)
{
  for (int i = 0; i < 5; ++i) loop_->tick(1000);
  TickRecord rec;
  std::uint64_t expected_tick = 1;
  while (channels_->records.try_pop(rec)) {
    EXPECT_EQ(rec.tick, expected_tick);
    EXPECT_EQ(rec.snapshot.sim_time_ns, static_cast<std::int64_t>(expected_tick) * kPeriod);
    ++expected_tick;
  }
  EXPECT_EQ(expected_tick, 6u);
}

TEST_F(TickLoopTest, refusals_reach_the_drop_queue_and_stay_conserved)
{
  push(cartesian_chunk(3, 1, {0.1}));
  loop_->tick(0);
  push(cartesian_chunk(2, 1, {0.1}));  // stale
  Refusal decode_refusal;
  decode_refusal.reason = DropReason::kWrongWidth;
  decode_refusal.trace_id = 4;
  push(InputEvent{decode_refusal});
  channels_->input_lost.store(2);  // the reader could not queue two samples
  loop_->tick(0);
  std::vector<DropReason> reasons;
  DropRecord d;
  while (channels_->drops.try_pop(d)) reasons.push_back(d.refusal.reason);
  EXPECT_EQ(reasons, (std::vector<DropReason>{DropReason::kQueueFull, DropReason::kQueueFull,
                                              DropReason::kStale, DropReason::kWrongWidth}));
  const AccumulatorCounters & k = loop_->last_record().counters;
  EXPECT_EQ(k.received, 5u);
  EXPECT_TRUE(k.conserved());
}

TEST_F(TickLoopTest, mujoco_backend_also_steps_exactly_once_per_tick)
{
  auto mujoco = std::make_unique<sim::MujocoBackend>(description_, "", kPeriod);
  auto channels = std::make_unique<Channels>();
  TickLoop loop(*mujoco, description_.layout(), AccumulatorConfig{}, *channels);
  for (int tick = 1; tick <= 10; ++tick) {
    ASSERT_TRUE(
        channels->input.try_push(cartesian_chunk(static_cast<std::uint64_t>(tick), 2, {0.3})));
    ASSERT_TRUE(channels->input.try_push(twist_chunk(static_cast<std::uint64_t>(tick), 2, {0.1})));
    loop.tick(0);
    sim::Snapshot s;
    mujoco->snapshot(s);
    ASSERT_EQ(s.sim_time_ns, tick * kPeriod);
    ASSERT_EQ(s.physics_steps, static_cast<std::uint64_t>(tick));
  }
}

TEST(TickLoopWithFake, the_backend_gets_the_merged_trace_packed_by_the_configured_layout)
{
  const RobotDescription d = testing::shipped_description();
  testing::FakeBackend fake(kPeriod);
  auto channels = std::make_unique<Channels>();
  TickLoop loop(fake, d.layout("robosuite_panda_omron"), AccumulatorConfig{}, *channels);
  ASSERT_TRUE(channels->input.try_push(testing::cartesian_chunk(1, 3, {0.5})));
  ASSERT_TRUE(channels->input.try_push(testing::twist_chunk(1, 3, {0.5})));
  ASSERT_TRUE(channels->input.try_push(testing::gripper_chunk(1, 3, {0.0})));
  loop.tick(0);
  ASSERT_EQ(fake.actions.size(), 1u);
  const EnvAction & a = fake.actions[0];
  ASSERT_EQ(a.size, 12u);
  EXPECT_DOUBLE_EQ(a.values[0], 0.5);    // arm dx
  EXPECT_DOUBLE_EQ(a.values[6], 0.0);    // torso
  EXPECT_DOUBLE_EQ(a.values[7], 0.5);    // base forward
  EXPECT_DOUBLE_EQ(a.values[10], 1.0);   // gripper 0 m -> +1 closed
  EXPECT_DOUBLE_EQ(a.values[11], -1.0);  // mode flag
}

TEST(TickLoopWithFake, refused_and_diverged_steps_are_counted_in_the_record)
{
  const RobotDescription d = testing::shipped_description();
  testing::FakeBackend fake(kPeriod);
  fake.results = {sim::StepResult::kOk, sim::StepResult::kRejectedAction,
                  sim::StepResult::kDiverged};
  auto channels = std::make_unique<Channels>();
  TickLoop loop(fake, d.layout(), AccumulatorConfig{}, *channels);
  for (int i = 0; i < 6; ++i) loop.tick(0);
  EXPECT_EQ(loop.last_record().rejected_actions, 2u);
  EXPECT_EQ(loop.last_record().diverged_steps, 2u);
  EXPECT_EQ(fake.actions.size(), 6u);  // still exactly one step per tick
}

TEST(TickLoopWithFake, a_full_record_queue_is_a_counted_loss_not_a_block)
{
  const RobotDescription d = testing::shipped_description();
  testing::FakeBackend fake(kPeriod);
  auto channels = std::make_unique<Channels>();
  TickLoop loop(fake, d.layout(), AccumulatorConfig{}, *channels);
  const std::size_t extra = 5;
  for (std::size_t i = 0; i < kRecordQueueCapacity + extra; ++i) loop.tick(0);
  EXPECT_EQ(loop.last_record().records_lost, extra);
}

}  // namespace
}  // namespace openral::hal
