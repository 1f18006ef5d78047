#ifndef OPENRAL_HAL__LOCKSTEP_GATE_HPP_
#define OPENRAL_HAL__LOCKSTEP_GATE_HPP_

/// @file
/// When a lockstep node ticks (docs/design.md §10): not on the wall clock but when the next trace
/// is complete, when a partial trace has waited `max_wait` of wall time since its first chunk, or,
/// only if the lockstep watchdog is on and once a policy has spoken, when no trace came for
/// the watchdog's wall time (then the tick runs the watchdog command). It is off by
/// default: a lockstep sim waits for a slow policy (a VLA thinking for seconds) instead of
/// stepping on its own, which would make the trajectory depend on the policy's wall time.
/// A plain class: it sees the chunks the tick drains and the wall clock as arguments, and only
/// says *whether* to tick; what a tick does is the accumulator's business, with its time counted
/// in ticks as always.
///
/// A partial trace the accumulator does not flush on the first max_wait tick (it has then
/// waited 0 ticks of its own max_wait_ticks) keeps the gate open, so the following ticks run
/// back to back until the accumulator takes it: the same ticks a real-time node would run.

#include <cstdint>
#include <limits>

#include "openral_hal/commands.hpp"

namespace openral::hal
{

struct LockstepConfig
{
  std::int64_t max_wait_ns{50000000};  ///< wall time a partial trace may wait
  std::int64_t command_timeout_ns{0};  ///< wall silence before a watchdog tick; 0 = never
};

enum class LockstepWake : std::uint8_t
{
  kWait,      ///< nothing to do yet
  kTrace,     ///< the newest trace is complete
  kMaxWait,   ///< a partial trace waited max_wait
  kWatchdog,  ///< no trace for command_timeout: step with the watchdog command
};

class LockstepGate
{
public:
  explicit LockstepGate(const LockstepConfig & config) noexcept : config_(config) {}

  /// A chunk the tick loop is handing to the accumulator, seen at wall time `now_ns`. Tick-safe.
  void observe(const AnyChunk & chunk, std::int64_t now_ns) noexcept;

  /// Whether to tick now. Tick-safe.
  [[nodiscard]] LockstepWake decide(std::int64_t now_ns) const noexcept;

  /// Wall time at which decide() turns from kWait to a wake-up without any new chunk
  /// (max_wait or watchdog expiry), or INT64_MAX. Tick-safe.
  [[nodiscard]] std::int64_t next_expiry_ns() const noexcept;

  /// A tick ran at `now_ns`; the accumulator's last applied trace is `last_applied_trace_id`.
  /// Tick-safe.
  void ticked(std::uint64_t last_applied_trace_id, std::int64_t now_ns) noexcept;

  /// An episode began: what was pending is gone, and, as at start, no watchdog tick until the
  /// episode's first trace is applied. Trace order carries on from `last_applied_trace_id`.
  /// Tick-safe.
  void restart(std::uint64_t last_applied_trace_id) noexcept;

private:
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

  LockstepConfig config_;
  std::uint64_t last_applied_{0};
  std::uint64_t pending_id_{0};  ///< newest trace seen and not yet applied; 0 = none
  std::uint8_t chunk_count_{0};
  std::uint8_t modes_{0};  ///< bit per mode_index
  std::int64_t first_chunk_ns_{0};
  bool armed_{false};  ///< a trace has been applied: the watchdog runs
  std::int64_t last_tick_ns_{0};
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__LOCKSTEP_GATE_HPP_
