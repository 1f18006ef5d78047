#ifndef OPENRAL_HAL__DROP_REASON_HPP_
#define OPENRAL_HAL__DROP_REASON_HPP_

/// @file
/// Why a chunk was refused. The numeric value indexes `HalStatus.dropped[]` on the wire, so
/// values are append-only.

#include <array>
#include <cstddef>
#include <cstdint>

#include "openral_hal/commands.hpp"

namespace openral::hal
{

enum class DropReason : std::uint8_t
{
  kNonFinite = 0,     ///< a NaN or Inf in the payload
  kOutOfRange = 1,    ///< a value outside the robot description's limits
  kWrongWidth = 2,    ///< row width not accepted for the mode (or several joint widths at once)
  kUnknownMode = 3,   ///< legacy control_mode not one of the four surfaces
  kBadHorizon = 4,    ///< zero rows, more than kMaxHorizon rows, or data not a whole number of rows
  kBadHeader = 5,     ///< chunk_count outside 1..4, trace_id 0, or a name too long
  kUnknownFrame = 6,  ///< frame_id not declared by the robot description
  kUnknownEe = 7,     ///< ee_name not declared by the robot description
  kNonPlanarTwist = 8,  ///< body twist with nonzero vz, wx or wy on a planar base
  kStale = 9,           ///< trace_id <= the last applied trace
  kDuplicate = 10,      ///< the same (trace, mode) twice
  kInconsistent = 11,   ///< header fields disagree inside a trace
  kOverflow = 12,       ///< more pending traces than capacity; the oldest goes
  kSuperseded = 13,     ///< a newer trace was taken in the same tick
  kQueueFull = 14,      ///< the DDS→tick queue was full
  // Reserved for the issues in flight, so their branches agree on the wire numbering:
  kWrongType = 15,       ///< writer's announced RIHS01 type hash differs from ours (or is absent)
  kTooOld = 16,          ///< stamp older than max_command_age
  kFromFuture = 17,      ///< stamp further ahead than max_clock_skew
  kSourceConflict = 18,  ///< a second source while another one commands
  kLostInTransit = 19,   ///< DDS reports a sample lost before the reader (SAMPLE_LOST)
  kSequenceGap = 20,     ///< a gap in a writer's header.seq: sent, never taken (writer history overwrite)
};
inline constexpr std::size_t kDropReasonCount = 24;  ///< wire array size (room for three more)

/// @return stable upper-case name such as "WRONG_WIDTH". Tick-safe.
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
