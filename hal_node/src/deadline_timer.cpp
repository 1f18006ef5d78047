#include "openral_hal/deadline_timer.hpp"

#include <cerrno>
#include <ctime>

namespace openral::hal
{

NextDeadline next_deadline(std::int64_t deadline_ns, std::int64_t now_ns,
                           std::int64_t period_ns) noexcept
{
  NextDeadline next{deadline_ns + period_ns, 0};
  if (now_ns >= next.deadline_ns) {
    // Skip to the first grid point strictly after now; the grid stays phase-locked.
    const std::int64_t behind = (now_ns - next.deadline_ns) / period_ns + 1;
    next.deadline_ns += behind * period_ns;
    next.missed = static_cast<std::uint64_t>(behind);
  }
  return next;
}

std::int64_t monotonic_now_ns() noexcept
{
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t t_ns) noexcept
{
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(t_ns % 1000000000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void sleep_then_spin_until_ns(std::int64_t t_ns, std::int64_t spin_ns) noexcept
{
  if (spin_ns <= 0) {
    sleep_until_ns(t_ns);
    return;
  }
  sleep_until_ns(t_ns - spin_ns);
  while (monotonic_now_ns() < t_ns) {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();  // let a hyperthread sibling run; a spin needs no full core
#elif defined(__aarch64__)
    asm volatile("yield");
#endif
  }
}

DeadlineTimer::DeadlineTimer(std::int64_t period_ns, std::int64_t start_ns) noexcept
    : period_ns_(period_ns), deadline_ns_(start_ns + period_ns)
{}

std::int64_t DeadlineTimer::wait() noexcept
{
  sleep_then_spin_until_ns(deadline_ns_, spin_ns_);
  const std::int64_t late = monotonic_now_ns() - deadline_ns_;
  return late > 0 ? late : 0;
}

std::uint64_t DeadlineTimer::advance(std::int64_t now_ns) noexcept
{
  const NextDeadline next = next_deadline(deadline_ns_, now_ns, period_ns_);
  deadline_ns_ = next.deadline_ns;
  if (next.missed > 0) {
    overruns_++;
    missed_ += next.missed;
  }
  return next.missed;
}

}  // namespace openral::hal
