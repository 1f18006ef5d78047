#ifndef OPENRAL_HAL__NODE__REALTIME_HPP_
#define OPENRAL_HAL__NODE__REALTIME_HPP_

/// @file
/// Real-time setup for the calling thread, ros2_control style: each call reports {ok, message}
/// and the node decides whether failing is a warning or (with --require-rt) an error.
/// Setup only: not tick-safe.

#include <string>

namespace openral::hal
{

struct RealtimeResult
{
  bool ok{false};
  std::string message;
};

/// mlockall(MCL_CURRENT | MCL_FUTURE) and prefault `stack_bytes` of the caller's stack.
RealtimeResult lock_memory(std::size_t stack_bytes = 256 * 1024);
/// SCHED_FIFO at `priority` (1..99) for the calling thread (see sched(7)).
RealtimeResult set_fifo_priority(int priority);
/// Pin the calling thread to one CPU.
RealtimeResult pin_to_cpu(int cpu);
/// @return true if the running kernel reports PREEMPT_RT (/sys/kernel/realtime).
bool kernel_is_preempt_rt();

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__REALTIME_HPP_
