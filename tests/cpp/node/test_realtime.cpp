#include "openral_hal/node/realtime.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#include <cstdint>
#include <optional>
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

TEST(Realtime, batch_scheduling_holds_for_the_thread_and_the_threads_it_starts)
{
  std::thread t([] {
    ASSERT_EQ(sched_getscheduler(0), SCHED_OTHER);
    const RealtimeResult r = set_batch_scheduling();
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_EQ(sched_getscheduler(0), SCHED_BATCH);
    int child = -1;
    std::thread([&child] { child = sched_getscheduler(0); }).join();
    EXPECT_EQ(child, SCHED_BATCH);
  });
  t.join();
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER) << "only that thread's";
}

TEST(Realtime, pinning_to_a_cpu_that_does_not_exist_fails)
{
  std::thread t([] { EXPECT_FALSE(pin_to_cpu(100000).ok); });
  t.join();
}

/// The kernel's aggregate of every held request [µs], if the device can be read.
std::optional<std::int32_t> cpu_dma_latency_now()
{
  const int fd = ::open("/dev/cpu_dma_latency", O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return std::nullopt;
  }
  std::int32_t v = 0;
  const bool ok = ::read(fd, &v, sizeof v) == static_cast<ssize_t>(sizeof v);
  ::close(fd);
  return ok ? std::optional<std::int32_t>(v) : std::nullopt;
}

TEST(Realtime, a_cpu_wakeup_latency_request_holds_while_it_lives_and_ends_with_it)
{
  const std::optional<std::int32_t> before = cpu_dma_latency_now();
  if (!before || *before <= 7) {
    GTEST_SKIP() << "/dev/cpu_dma_latency unreadable here, or another process holds it at <= 7 us";
  }
  {
    CpuWakeupLatency hold;
    const RealtimeResult r = hold.request(7);
    if (!r.ok) {
      GTEST_SKIP() << r.message;  // readable but not writable: not root
    }
    EXPECT_EQ(cpu_dma_latency_now(), 7);
    ASSERT_TRUE(hold.request(5).ok);  // replaces, not adds
    EXPECT_EQ(cpu_dma_latency_now(), 5);
  }
  EXPECT_EQ(cpu_dma_latency_now(), before);
}

TEST(Realtime, a_negative_cpu_wakeup_latency_is_refused_with_a_reason)
{
  CpuWakeupLatency hold;
  const RealtimeResult r = hold.request(-3);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("-3"), std::string::npos);
}

}  // namespace
}  // namespace openral::hal
