#include "openral_hal/stamp_check.hpp"

namespace openral::hal
{

std::optional<DropReason> check_stamp(std::int64_t stamp_ns, std::int64_t now_ns,
                                      const StampLimits & limits) noexcept
{
  // Stamps are int32 seconds (|stamp| < 2.2e18 ns) and now is a 21st-century wall clock, so
  // the difference stays far inside int64.
  const std::int64_t age = now_ns - stamp_ns;
  if (limits.max_age_ns > 0 && age > limits.max_age_ns) {
    return DropReason::kTooOld;
  }
  if (limits.max_skew_ns > 0 && -age > limits.max_skew_ns) {
    return DropReason::kFromFuture;
  }
  return std::nullopt;
}

}  // namespace openral::hal
