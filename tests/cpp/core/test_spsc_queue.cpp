#include "openral_hal/spsc_queue.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace openral::hal
{
namespace
{

TEST(SpscQueue, full_queue_refuses_push_instead_of_blocking)
{
  SpscQueue<int, 4> q;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.try_push(i));
  EXPECT_FALSE(q.try_push(99));
  int v = -1;
  EXPECT_TRUE(q.try_pop(v));
  EXPECT_EQ(v, 0);
  EXPECT_TRUE(q.try_push(4));
}

TEST(SpscQueue, empty_queue_pops_nothing)
{
  SpscQueue<int, 2> q;
  int v = 7;
  EXPECT_FALSE(q.try_pop(v));
  EXPECT_EQ(v, 7);
}

TEST(SpscQueue, two_threads_see_every_value_in_order)
{
  auto q = std::make_unique<SpscQueue<std::uint64_t, 64>>();
  constexpr std::uint64_t kN = 200000;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kN;) {
      if (q->try_push(i)) ++i;
    }
  });
  std::uint64_t expected = 0;
  while (expected < kN) {
    std::uint64_t v = 0;
    if (q->try_pop(v)) {
      ASSERT_EQ(v, expected);
      ++expected;
    }
  }
  producer.join();
  EXPECT_EQ(q->size(), 0u);
}

}  // namespace
}  // namespace openral::hal
