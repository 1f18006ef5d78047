#ifndef OPENRAL_HAL__DEADLINE_TIMER_HPP_
#define OPENRAL_HAL__DEADLINE_TIMER_HPP_

/// @file
/// Absolute-deadline periodic tick on CLOCK_MONOTONIC (after ros2_control's
/// sleeping_policies): deadline += period, sleep until it; a tick that wakes more than a
/// period late counts an overrun and skips the missed deadlines instead of bursting them.

#include <cstdint>

namespace openral::hal
{

/// Where the next deadline lands, given the one just served and the time work finished.
struct NextDeadline
{
  std::int64_t deadline_ns{0};  ///< next absolute wake-up time
  std::uint64_t missed{0};      ///< deadlines skipped (0 = on time)
};

/// Pure scheduling rule: the next deadline is `deadline + period`, or if `now` is already past
/// it, the first deadline on the period grid after `now`. Tick-safe.
NextDeadline next_deadline(std::int64_t deadline_ns, std::int64_t now_ns,
                           std::int64_t period_ns) noexcept;

/// @return CLOCK_MONOTONIC now [ns]. Tick-safe.
std::int64_t monotonic_now_ns() noexcept;

/// Sleep until the absolute CLOCK_MONOTONIC time `t_ns` (retried on EINTR). Tick-safe.
void sleep_until_ns(std::int64_t t_ns) noexcept;

/// Sleep until `spin_ns` before `t_ns`, then busy-wait until `t_ns`: a timer wake-up on a
/// general-purpose kernel lands tens of microseconds late, a spin lands within a clock read. Costs
/// up to `spin_ns` of CPU per call. `spin_ns` <= 0 is a plain sleep_until_ns. Tick-safe.
void sleep_then_spin_until_ns(std::int64_t t_ns, std::int64_t spin_ns) noexcept;

class DeadlineTimer
{
public:
  /// First deadline one period after `start_ns`. Not tick-safe only in that it is setup.
  DeadlineTimer(std::int64_t period_ns, std::int64_t start_ns) noexcept;

  /// Setup: spin the last `spin_ns` of every wait (0 = pure sleep, the default; see
  /// sleep_then_spin_until_ns).
  void set_spin_ns(std::int64_t spin_ns) noexcept { spin_ns_ = spin_ns; }

  /// Start over: first deadline one period after `start_ns`, counters kept. Tick-safe.
  void restart(std::int64_t start_ns) noexcept { deadline_ns_ = start_ns + period_ns_; }

  /// Sleep until the current deadline (clock_nanosleep, TIMER_ABSTIME, retried on EINTR; the
  /// last spin_ns busy-waited). @return lateness of the wake-up [ns] (>= 0). Tick-safe.
  std::int64_t wait() noexcept;

  /// Call after the tick's work: advances the deadline, counting and skipping missed ones.
  /// @return the number of deadlines skipped. Tick-safe.
  std::uint64_t advance(std::int64_t now_ns) noexcept;

  std::int64_t deadline_ns() const noexcept { return deadline_ns_; }
  std::uint64_t overruns() const noexcept { return overruns_; }
  std::uint64_t missed() const noexcept { return missed_; }

private:
  std::int64_t period_ns_;
  std::int64_t deadline_ns_;
  std::int64_t spin_ns_{0};
  std::uint64_t overruns_{0};
  std::uint64_t missed_{0};
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__DEADLINE_TIMER_HPP_
