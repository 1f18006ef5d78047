#include "openral_hal/deadline_timer.hpp"

#include <gtest/gtest.h>

namespace openral::hal
{
namespace
{

constexpr std::int64_t kPeriod = 1000;

TEST(DeadlineTimer, on_time_work_moves_the_deadline_one_period)
{
  const NextDeadline n = next_deadline(5000, 5400, kPeriod);
  EXPECT_EQ(n.deadline_ns, 6000);
  EXPECT_EQ(n.missed, 0u);
}

TEST(DeadlineTimer, overrun_skips_missed_ticks_instead_of_bursting)
{
  // Work for the 5000 tick ended at 8300: deadlines 6000, 7000, 8000 are gone.
  const NextDeadline n = next_deadline(5000, 8300, kPeriod);
  EXPECT_EQ(n.deadline_ns, 9000);
  EXPECT_EQ(n.missed, 3u);
}

TEST(DeadlineTimer, finishing_exactly_on_the_next_deadline_counts_it_missed)
{
  const NextDeadline n = next_deadline(5000, 6000, kPeriod);
  EXPECT_EQ(n.deadline_ns, 7000);
  EXPECT_EQ(n.missed, 1u);
}

TEST(DeadlineTimer, counts_overruns_and_missed_deadlines)
{
  DeadlineTimer t(kPeriod, 0);
  EXPECT_EQ(t.deadline_ns(), 1000);
  EXPECT_EQ(t.advance(1500), 0u);
  EXPECT_EQ(t.advance(4200), 2u);
  EXPECT_EQ(t.deadline_ns(), 5000);
  EXPECT_EQ(t.overruns(), 1u);
  EXPECT_EQ(t.missed(), 2u);
}

TEST(DeadlineTimer, real_clock_sleeps_until_the_absolute_deadline)
{
  constexpr std::int64_t kMs = 1000000;
  const std::int64_t start = monotonic_now_ns();
  DeadlineTimer t(2 * kMs, start);
  for (int i = 0; i < 5; ++i) {
    const std::int64_t late = t.wait();
    EXPECT_GE(late, 0);
    EXPECT_GE(monotonic_now_ns(), t.deadline_ns());
    (void)t.advance(monotonic_now_ns());
  }
  EXPECT_GE(monotonic_now_ns() - start, 10 * kMs);
}

TEST(DeadlineTimer, a_spinning_wait_never_returns_before_its_deadline)
{
  constexpr std::int64_t kMs = 1000000;
  // Half a period of spin, and a spin longer than the period: both still end at the deadline.
  for (const std::int64_t spin : {kMs, 5 * kMs}) {
    DeadlineTimer t(2 * kMs, monotonic_now_ns());
    t.set_spin_ns(spin);
    for (int i = 0; i < 5; ++i) {
      const std::int64_t deadline = t.deadline_ns();
      EXPECT_GE(t.wait(), 0);
      EXPECT_GE(monotonic_now_ns(), deadline);
      (void)t.advance(monotonic_now_ns());
    }
  }
}

TEST(DeadlineTimer, restart_moves_the_grid_and_keeps_the_counts)
{
  DeadlineTimer t(kPeriod, 0);
  (void)t.advance(3500);
  t.restart(10000);
  EXPECT_EQ(t.deadline_ns(), 11000);
  EXPECT_EQ(t.overruns(), 1u);
  EXPECT_EQ(t.missed(), 2u);
}

}  // namespace
}  // namespace openral::hal
