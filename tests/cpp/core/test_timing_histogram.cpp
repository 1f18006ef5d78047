#include "openral_hal/timing_histogram.hpp"

#include <gtest/gtest.h>

namespace openral::hal
{
namespace
{

TEST(TimingHistogram, quantiles_land_within_one_fine_bin)
{
  TimingHistogram h;
  for (int i = 1; i <= 100; ++i) h.add(i * 1000);  // 1..100 µs
  EXPECT_NEAR(h.quantile(0.5), 50000, 1000);
  EXPECT_NEAR(h.quantile(0.99), 99000, 1000);
  EXPECT_EQ(h.max(), 100000);
  EXPECT_EQ(h.count(), 100u);
}

TEST(TimingHistogram, long_and_overflowing_samples_are_kept)
{
  TimingHistogram h;
  h.add(5000000);    // 5 ms: coarse bin
  h.add(500000000);  // 500 ms: overflow bin
  EXPECT_NEAR(h.quantile(0.5), 5000000, 100000);
  EXPECT_EQ(h.quantile(1.0), 500000000);
}

TEST(TimingHistogram, empty_histogram_reports_zero)
{
  TimingHistogram h;
  EXPECT_EQ(h.quantile(0.5), 0);
  h.add(-5);  // clock jitter: counted as zero
  EXPECT_EQ(h.count(), 1u);
  EXPECT_EQ(h.quantile(0.5), 0);
  h.reset();
  EXPECT_EQ(h.count(), 0u);
}

}  // namespace
}  // namespace openral::hal
