// TickLoop::run_lockstep on the real twin backend: ticks come from traces, not the clock.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "hal_fixtures.hpp"
#include "openral_hal/node/tick_loop.hpp"
#include "openral_sim/digital_twin.hpp"
#include "twin_loop_test.hpp"

namespace openral::hal
{
namespace
{

using testing::gripper_chunk;
using testing::twist_chunk;

constexpr std::int64_t kPeriod = testing::kTwinLoopPeriod;
constexpr std::int64_t kMs = 1000000;

class LockstepLoopTest : public testing::TwinLoopTest
{
protected:
  void push(const InputEvent & e)
  {
    ASSERT_TRUE(channels_->input.try_push(e));
    channels_->input_doorbell.ring();
  }
  /// The newest record the loop handed to the publisher side (the thread-safe way to watch it),
  /// waiting (wall time, generous for a loaded host) until it is of tick `tick` or later.
  bool wait_tick(std::uint64_t tick)
  {
    for (int i = 0; i < 5000; ++i) {
      while (channels_->records.try_pop(seen_)) {
        ++records_;
      }
      if (records_ > 0 && seen_.tick >= tick) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }
  TickRecord seen_{};
  std::uint64_t records_{0};
};

TEST_F(LockstepLoopTest,
       one_tick_per_complete_trace_none_while_waiting_and_a_watchdog_tick_after_silence)
{
  std::thread runner([this] {
    loop_->run_lockstep(stop_, 0, LockstepConfig{500 * kMs, 1000 * kMs});
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // three wall-clock periods
  ASSERT_TRUE(wait_tick(0));  // the initial state is re-sent until a trace comes...
  while (channels_->records.try_pop(seen_)) {
  }
  EXPECT_EQ(seen_.tick, 0u);  // ...and nothing has ticked

  push(twist_chunk(1, 2, {0.2}));
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  while (channels_->records.try_pop(seen_)) {
  }
  EXPECT_EQ(seen_.tick, 0u);  // half a trace, the wait (500 ms) not yet over
  push(gripper_chunk(1, 2, {0.04}));
  ASSERT_TRUE(wait_tick(1));
  EXPECT_EQ(seen_.tick, 1u);
  EXPECT_EQ(seen_.trace_id, 1u);
  EXPECT_FALSE(seen_.watchdog_tripped);

  ASSERT_TRUE(wait_tick(2));  // silence: the watchdog tick, after 1 s
  EXPECT_TRUE(seen_.watchdog_tripped);
  EXPECT_EQ(seen_.snapshot.sim_time_ns, 2 * kPeriod);

  stop_.store(true);
  runner.join();
  EXPECT_EQ(loop_->ticks(), 2u);
  EXPECT_TRUE(loop_->accumulator().counters().conserved());
}

TEST_F(LockstepLoopTest, max_ticks_ends_the_loop)
{
  std::thread runner([this] {
    loop_->run_lockstep(stop_, 2, LockstepConfig{20 * kMs, 1000 * kMs});
  });
  push(twist_chunk(1, 1, {0.2}));
  ASSERT_TRUE(wait_tick(1));
  push(twist_chunk(2, 1, {0.2}));
  runner.join();  // returns by itself after the second tick
  EXPECT_EQ(loop_->ticks(), 2u);
}

}  // namespace
}  // namespace openral::hal
