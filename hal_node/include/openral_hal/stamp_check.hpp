#ifndef OPENRAL_HAL__STAMP_CHECK_HPP_
#define OPENRAL_HAL__STAMP_CHECK_HPP_

/// @file
/// Command stamp freshness. A chunk's header stamp is the policy's ROS time (CLOCK_REALTIME on
/// its host) when the action was made; the node compares it with its own CLOCK_REALTIME when
/// the sample is taken. Older than max_age → TOO_OLD, further ahead than max_skew →
/// FROM_FUTURE. Across hosts this needs synchronized wall clocks (chrony or PTP, skew well
/// under max_skew). A limit of 0 turns that side of the check off: for sim-time / lockstep use,
/// where stamps are not wall time.

#include <cstdint>
#include <optional>

#include "openral_hal/drop_reason.hpp"

namespace openral::hal
{

struct StampLimits
{
  std::int64_t max_age_ns{0};   ///< 0 = no age check
  std::int64_t max_skew_ns{0};  ///< 0 = no future check
};

/// @return TOO_OLD, FROM_FUTURE or nothing for a stamp seen at `now_ns` (both ns since the
/// Unix epoch). Tick-safe.
std::optional<DropReason> check_stamp(std::int64_t stamp_ns, std::int64_t now_ns,
                                      const StampLimits & limits) noexcept;

}  // namespace openral::hal

#endif  // OPENRAL_HAL__STAMP_CHECK_HPP_
