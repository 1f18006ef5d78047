#ifndef OPENRAL_HAL__NODE__REALTIME_HPP_
#define OPENRAL_HAL__NODE__REALTIME_HPP_

/// @file
/// Real-time setup for the calling thread, ros2_control style: each call reports {ok, message}
/// and the node decides whether failing is a warning or (with --require-rt) an error.
/// Setup only: not tick-safe.

#include <string>

#include "openral_hal/config_error.hpp"  // RealtimeError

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
/// SCHED_BATCH for the calling thread, and so for every thread it starts afterwards (see
/// sched(7)): a woken thread of this class never preempts the one running. A lockstep node's
/// threads are woken by the policy's own writes; as SCHED_BATCH they wait for a free core
/// instead of preempting the policy mid-way through sending the next environment's trace.
/// Needs no privilege. Not tick-safe.
RealtimeResult set_batch_scheduling();
/// @return true if the running kernel reports PREEMPT_RT (/sys/kernel/realtime).
bool kernel_is_preempt_rt();

/// A PM QoS request on /dev/cpu_dma_latency, held while this object lives (as cyclictest holds
/// one): every idle CPU stays in an idle state that wakes within the requested time, 0 = poll.
/// A wake-up from deep idle (or, in a VM, from a halted vCPU) is tens of µs that every command
/// pays twice (the reader's wake-up, then the tick's); the price is idle CPUs that burn power.
class CpuWakeupLatency
{
public:
  CpuWakeupLatency() = default;
  CpuWakeupLatency(const CpuWakeupLatency &) = delete;
  CpuWakeupLatency & operator=(const CpuWakeupLatency &) = delete;
  ~CpuWakeupLatency();

  /// Ask for idle states that wake within `max_us` [µs], >= 0 (needs write access to the device,
  /// root by default). A second request replaces the first.
  RealtimeResult request(int max_us);

private:
  int fd_{-1};
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__REALTIME_HPP_
