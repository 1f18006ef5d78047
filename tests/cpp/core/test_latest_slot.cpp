#include "openral_hal/latest_slot.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace openral::hal
{
namespace
{

TEST(LatestSlot, nothing_to_take_before_a_publish)
{
  LatestSlot<int> slot(0);
  EXPECT_EQ(slot.take(), nullptr);
}

TEST(LatestSlot, take_gets_the_newest_and_publish_reports_what_it_replaced)
{
  LatestSlot<int> slot(0);
  slot.back() = 1;
  EXPECT_EQ(slot.publish(), nullptr);
  slot.back() = 2;
  const int * replaced = slot.publish();
  ASSERT_NE(replaced, nullptr);
  EXPECT_EQ(*replaced, 1);  // never taken
  const int * got = slot.take();
  ASSERT_NE(got, nullptr);
  EXPECT_EQ(*got, 2);
  EXPECT_EQ(slot.take(), nullptr);  // each value is taken once
  slot.back() = 3;
  EXPECT_EQ(slot.publish(), nullptr);  // 2 was taken: nothing replaced
  EXPECT_EQ(*slot.take(), 3);
}

TEST(LatestSlot, slots_start_as_copies_of_the_prototype)
{
  LatestSlot<std::vector<double>> slot(std::vector<double>(20, 0.0));
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(slot.back().size(), 20u);
    (void)slot.publish();
    (void)slot.take();
  }
}

TEST(LatestSlot, a_consumer_thread_sees_increasing_whole_values_and_the_last_one)
{
  struct Pair
  {
    std::uint64_t a{0}, b{0};  // written together: a torn read would differ
  };
  LatestSlot<Pair> slot(Pair{});
  constexpr std::uint64_t kCount = 200000;
  std::atomic<bool> done{false};
  std::uint64_t last = 0;
  bool torn = false;
  bool backwards = false;
  std::thread consumer([&] {
    while (true) {
      const bool finished = done.load(std::memory_order_acquire);
      if (const Pair * p = slot.take()) {
        torn = torn || p->a != p->b;
        backwards = backwards || p->a <= last;
        last = p->a;
      } else if (finished) {
        return;
      }
    }
  });
  std::uint64_t replaced = 0;
  for (std::uint64_t i = 1; i <= kCount; ++i) {
    slot.back() = {i, i};
    if (slot.publish() != nullptr) ++replaced;
  }
  done.store(true, std::memory_order_release);
  consumer.join();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(backwards);
  EXPECT_EQ(last, kCount);
  EXPECT_LT(replaced, kCount);
}

}  // namespace
}  // namespace openral::hal
