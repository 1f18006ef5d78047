#include "openral_hal/node/realtime.hpp"

#include <gtest/gtest.h>

#include <sched.h>

#include <thread>

namespace openral::hal
{
namespace
{

TEST(Realtime, priority_outside_the_fifo_range_is_refused_with_a_reason)
{
  const RealtimeResult r = set_fifo_priority(120);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("120"), std::string::npos);
}

TEST(Realtime, pinning_moves_the_thread_to_that_cpu)
{
  std::thread t([] {
    const RealtimeResult r = pin_to_cpu(0);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_EQ(sched_getcpu(), 0);
  });
  t.join();
}

TEST(Realtime, pinning_to_a_cpu_that_does_not_exist_fails)
{
  std::thread t([] { EXPECT_FALSE(pin_to_cpu(100000).ok); });
  t.join();
}

}  // namespace
}  // namespace openral::hal
