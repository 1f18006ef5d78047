#ifndef OPENRAL_HAL__DROP_REASON_HPP_
#define OPENRAL_HAL__DROP_REASON_HPP_

/// @file
/// Why a chunk was refused. The numeric value indexes `HalStatus.dropped[]` on the wire, so
/// values are append-only; DropEvent.msg declares them.

#include <array>
#include <cstddef>
#include <cstdint>
#include <iterator>

#include "openral_hal/commands.hpp"
#include "openral_msgs/drop_event_constants.hpp"

namespace openral::hal
{

namespace drop_event = openral_msgs::msg::DropEvent_Constants;

/// The values and their meaning are DropEvent.msg's constants (idl/openral_msgs/msg/DropEvent.msg).
enum class DropReason : std::uint8_t
{
  kNonFinite = drop_event::NON_FINITE,
  kOutOfRange = drop_event::OUT_OF_RANGE,
  kWrongWidth = drop_event::WRONG_WIDTH,
  kUnknownMode = drop_event::UNKNOWN_MODE,
  kBadHorizon = drop_event::BAD_HORIZON,
  kBadHeader = drop_event::BAD_HEADER,
  kUnknownFrame = drop_event::UNKNOWN_FRAME,
  kUnknownEe = drop_event::UNKNOWN_EE,
  kNonPlanarTwist = drop_event::NON_PLANAR_TWIST,
  kStale = drop_event::STALE,
  kDuplicate = drop_event::DUPLICATE,
  kInconsistent = drop_event::INCONSISTENT,
  kOverflow = drop_event::OVERFLOW,
  kSuperseded = drop_event::SUPERSEDED,
  kQueueFull = drop_event::QUEUE_FULL,
  kWrongType = drop_event::WRONG_TYPE,
  kTooOld = drop_event::TOO_OLD,
  kFromFuture = drop_event::FROM_FUTURE,
  kSourceConflict = drop_event::SOURCE_CONFLICT,
  kLostInTransit = drop_event::LOST_IN_TRANSIT,
  kSequenceGap = drop_event::SEQUENCE_GAP,
  kEpisodeReset = drop_event::EPISODE_RESET,
};
inline constexpr std::size_t kDropReasonCount = 24;  ///< wire array size (HalStatus.dropped)
static_assert(std::size(drop_event::kAll) <= kDropReasonCount,
              "DropEvent.msg declares more reasons than HalStatus.dropped holds");

/// @return the constant's name in DropEvent.msg, such as "WRONG_WIDTH"; "UNKNOWN" for a value it
/// does not declare. Tick-safe.
const char * drop_reason_name(DropReason reason) noexcept;

/// A typed refusal: what was refused and why. Plain data; crosses queues by value.
struct Refusal
{
  DropReason reason{DropReason::kNonFinite};
  std::uint64_t trace_id{0};
  std::uint8_t mode{0};  ///< raw mode value (may be unknown)
  std::uint32_t expected_width{0};
  std::uint32_t received_width{0};
};

using DropCounters = std::array<std::uint64_t, kDropReasonCount>;

/// The refusal of a whole decoded chunk (its trace, mode and width) for `reason`. Tick-safe.
Refusal refusal_of(const AnyChunk & chunk, DropReason reason) noexcept;

}  // namespace openral::hal

#endif  // OPENRAL_HAL__DROP_REASON_HPP_
