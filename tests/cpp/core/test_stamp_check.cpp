#include "openral_hal/stamp_check.hpp"

#include <gtest/gtest.h>

namespace openral::hal
{
namespace
{

constexpr std::int64_t kNow = 1'765'000'000'000'000'000;  // a 2025 wall clock [ns]
constexpr StampLimits kLimits{500'000'000, 50'000'000};

TEST(StampCheck, fresh_stamps_pass_and_the_bounds_are_inclusive)
{
  EXPECT_FALSE(check_stamp(kNow, kNow, kLimits));
  EXPECT_FALSE(check_stamp(kNow - 500'000'000, kNow, kLimits));
  EXPECT_FALSE(check_stamp(kNow + 50'000'000, kNow, kLimits));
}

TEST(StampCheck, old_stamps_are_too_old_and_future_ones_from_the_future)
{
  EXPECT_EQ(check_stamp(kNow - 500'000'001, kNow, kLimits), DropReason::kTooOld);
  EXPECT_EQ(check_stamp(kNow + 50'000'001, kNow, kLimits), DropReason::kFromFuture);
  // The extremes: 1901 and 2038 (the int32 seconds range of builtin_interfaces/Time).
  EXPECT_EQ(check_stamp(-2'147'483'648LL * 1'000'000'000LL, kNow, kLimits), DropReason::kTooOld);
  EXPECT_EQ(check_stamp(2'147'483'647LL * 1'000'000'000LL, kNow, kLimits), DropReason::kFromFuture);
}

TEST(StampCheck, a_zero_limit_turns_that_side_off_for_sim_time)
{
  EXPECT_FALSE(check_stamp(0, kNow, StampLimits{0, 50'000'000}));
  EXPECT_FALSE(check_stamp(kNow + 3'600'000'000'000, kNow, StampLimits{500'000'000, 0}));
  EXPECT_EQ(check_stamp(kNow + 3'600'000'000'000, kNow, StampLimits{0, 1}),
            DropReason::kFromFuture);
}

}  // namespace
}  // namespace openral::hal
