#ifndef OPENRAL_HAL__SOURCE_ARBITER_HPP_
#define OPENRAL_HAL__SOURCE_ARBITER_HPP_

/// @file
/// Command-source arbitration (docs/design.md §9). A source is a writer participant, named by a
/// node-local id (the participant's instance handle). One source commands at a time:
/// - the first source to send a chunk becomes active;
/// - a chunk from another source takes over at once when the active source is gone (all its
///   writers unmatched or their liveliness lost: gone()), or when the active source has sent
///   nothing for command_timeout_ticks; otherwise it is refused (SOURCE_CONFLICT);
/// - trace order is per source: each source's last applied trace id is remembered (for the
///   kRememberedSources most recent ones), so a restarted policy counting from 1 is obeyed and
///   a returning one cannot replay old traces.
/// A plain class: no DDS, no clock (time is the tick index), no allocation; every member is
/// tick-safe. cmd_vel never passes through it (teleop keeps its own latest-wins rule).

#include <array>
#include <cstddef>
#include <cstdint>

namespace openral::hal
{

enum class SourceVerdict : std::uint8_t
{
  kActive,    ///< from the active source: admit
  kTakeover,  ///< a new active source: restart trace order at resumed_trace_id(), then admit
  kConflict,  ///< another source is active and alive: refuse SOURCE_CONFLICT
};

class SourceArbiter
{
public:
  static constexpr std::size_t kRememberedSources = 8;

  /// `command_timeout_ticks` >= 1 (AccumulatorConfig validates it). Tick-safe.
  explicit SourceArbiter(std::uint32_t command_timeout_ticks) noexcept
      : timeout_(command_timeout_ticks)
  {}

  /// A chunk from `source` arrives at tick `tick`. On kTakeover the caller tells the accumulator
  /// to restart trace order at resumed_trace_id(); `outgoing_last_trace` is the accumulator's
  /// last applied trace id, remembered for the source that is losing control. Tick-safe.
  [[nodiscard]] SourceVerdict offer(std::uint64_t source, std::uint64_t tick,
                                    std::uint64_t outgoing_last_trace) noexcept;

  /// All writers of `source` are gone: the next chunk of any other source takes over at once.
  /// Tick-safe.
  void gone(std::uint64_t source) noexcept;

  /// Last applied trace of the source that just took over (0 if unknown). Tick-safe.
  std::uint64_t resumed_trace_id() const noexcept { return resumed_; }
  std::uint64_t active() const noexcept { return active_; }  ///< 0 before any chunk
  std::uint64_t takeovers() const noexcept
  {
    return takeovers_;
  }  ///< changes of active source after the first

private:
  void remember(std::uint64_t source, std::uint64_t last_trace) noexcept;
  std::uint64_t recall(std::uint64_t source) const noexcept;

  struct Memory
  {
    std::uint64_t source{0};
    std::uint64_t last_trace{0};
  };

  std::uint32_t timeout_;
  bool has_active_{false};
  bool active_gone_{false};
  std::uint64_t active_{0};
  std::uint64_t last_seen_tick_{0};
  std::uint64_t takeovers_{0};
  std::uint64_t resumed_{0};
  std::array<Memory, kRememberedSources> memory_{};
  std::size_t next_memory_{0};  ///< ring cursor: the oldest memory is overwritten
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__SOURCE_ARBITER_HPP_
