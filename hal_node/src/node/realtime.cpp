#include "openral_hal/node/realtime.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>

namespace openral::hal
{

RealtimeResult lock_memory(std::size_t stack_bytes)
{
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    return {false, std::string("mlockall failed: ") + std::strerror(errno) +
                       " (needs CAP_IPC_LOCK or a memlock ulimit)"};
  }
  // Touch the stack now so the first deep call in the tick does not page-fault.
  volatile char * probe = static_cast<volatile char *>(alloca(stack_bytes));
  for (std::size_t i = 0; i < stack_bytes; i += 4096) {
    probe[i] = 0;
  }
  return {true, "memory locked"};
}

RealtimeResult set_fifo_priority(int priority)
{
  const int lo = sched_get_priority_min(SCHED_FIFO);
  const int hi = sched_get_priority_max(SCHED_FIFO);
  if (priority < lo || priority > hi) {
    return {false, "SCHED_FIFO priority " + std::to_string(priority) + " outside " +
                       std::to_string(lo) + ".." + std::to_string(hi)};
  }
  sched_param param{};
  param.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (rc != 0) {
    return {false, std::string("SCHED_FIFO failed: ") + std::strerror(rc) +
                       " (needs CAP_SYS_NICE or an rtprio ulimit)"};
  }
  return {true, "SCHED_FIFO priority " + std::to_string(priority)};
}

RealtimeResult set_batch_scheduling()
{
  const sched_param param{};  // SCHED_BATCH has the one static priority, 0
  const int rc = pthread_setschedparam(pthread_self(), SCHED_BATCH, &param);
  if (rc != 0) return {false, std::string("SCHED_BATCH failed: ") + std::strerror(rc)};
  return {true, "SCHED_BATCH"};
}

RealtimeResult pin_to_cpu(int cpu)
{
  cpu_set_t set;
  CPU_ZERO(&set);
  if (cpu < 0 || cpu >= CPU_SETSIZE) {
    return {false, "CPU " + std::to_string(cpu) + " out of range"};
  }
  CPU_SET(cpu, &set);
  const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  if (rc != 0) {
    return {false, "pinning to CPU " + std::to_string(cpu) + " failed: " + std::strerror(rc)};
  }
  return {true, "pinned to CPU " + std::to_string(cpu)};
}

bool kernel_is_preempt_rt()
{
  std::ifstream f("/sys/kernel/realtime");
  int v = 0;
  return (f >> v) && v == 1;
}

CpuWakeupLatency::~CpuWakeupLatency()
{
  if (fd_ >= 0) {
    ::close(fd_);  // the kernel drops the request with its last open file
  }
}

RealtimeResult CpuWakeupLatency::request(int max_us)
{
  if (max_us < 0) {
    return {false, "CPU wake-up latency " + std::to_string(max_us) + " us: expected >= 0"};
  }
  const int fd = ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    return {false, std::string("/dev/cpu_dma_latency: ") + std::strerror(errno) +
                       " (writable by root only by default)"};
  }
  const std::int32_t value = max_us;  // the device takes a binary s32 in µs
  if (::write(fd, &value, sizeof value) != static_cast<ssize_t>(sizeof value)) {
    const int err = errno;
    ::close(fd);
    return {false, std::string("/dev/cpu_dma_latency: write failed: ") + std::strerror(err)};
  }
  if (fd_ >= 0) {
    ::close(fd_);
  }
  fd_ = fd;
  return {true,
          "CPU wake-up latency held at " + std::to_string(max_us) + " us (/dev/cpu_dma_latency)"};
}

}  // namespace openral::hal
