// Accumulator::trip_watchdog, the one entry point lockstep's wall-clock watchdog uses.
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
using testing::twist_chunk;

TEST(AccumulatorTripWatchdog, retires_the_trace_until_a_new_one_is_taken)
{
  auto acc = std::make_unique<Accumulator>(AccumulatorConfig{});  // command_timeout 20 ticks
  acc->offer(twist_chunk(1, 2, std::vector<double>(10, 0.3)));
  acc->offer(cartesian_chunk(1, 2, std::vector<double>(10, 0.5)));
  ASSERT_FALSE(acc->resolve().watchdog_tripped);
  acc->trip_watchdog();
  const TickCommand tripped = acc->resolve();
  EXPECT_TRUE(tripped.watchdog_tripped);  // long before 20 ticks
  EXPECT_DOUBLE_EQ(tripped.base_twist.twist[0], 0.0);
  EXPECT_DOUBLE_EQ(tripped.cartesian.delta[0], 0.0);
  const TickCommand after = acc->resolve();  // the retired trace's rows never come back
  EXPECT_TRUE(after.watchdog_tripped);
  EXPECT_DOUBLE_EQ(after.base_twist.twist[0], 0.0);
  acc->offer(twist_chunk(2, 1, {0.2}));
  const TickCommand fresh = acc->resolve();
  EXPECT_FALSE(fresh.watchdog_tripped);
  EXPECT_DOUBLE_EQ(fresh.base_twist.twist[0], 0.2);
}

TEST(AccumulatorTripWatchdog, a_trace_taken_on_the_same_tick_wins)
{
  auto acc = std::make_unique<Accumulator>(AccumulatorConfig{});
  acc->offer(twist_chunk(1, 1, {0.3}));
  ASSERT_FALSE(acc->resolve().watchdog_tripped);
  acc->trip_watchdog();
  acc->offer(twist_chunk(2, 1, {0.2}));
  const TickCommand cmd = acc->resolve();
  EXPECT_FALSE(cmd.watchdog_tripped);
  EXPECT_DOUBLE_EQ(cmd.base_twist.twist[0], 0.2);
}

}  // namespace
}  // namespace openral::hal
