#include "openral_hal/node/channels.hpp"

#include <cerrno>
#include <ctime>

namespace openral::hal
{

bool Doorbell::wait_for(std::int64_t timeout_ns) noexcept
{
  // CLOCK_MONOTONIC: a wall-clock step must not stretch or cut the wait.
  timespec deadline{};
  clock_gettime(CLOCK_MONOTONIC, &deadline);
  const std::int64_t ns = deadline.tv_nsec + timeout_ns;
  deadline.tv_sec += static_cast<time_t>(ns / 1000000000LL);
  deadline.tv_nsec = static_cast<long>(ns % 1000000000LL);
  while (sem_clockwait(&sem_, CLOCK_MONOTONIC, &deadline) != 0) {
    if (errno != EINTR) {
      return false;
    }
  }
  return true;
}

}  // namespace openral::hal
