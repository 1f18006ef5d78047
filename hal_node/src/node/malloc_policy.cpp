#include "openral_hal/node/malloc_policy.hpp"

#include <malloc.h>

namespace openral::hal
{

MallocPolicyResult apply_malloc_policy()
{
#if defined(__GLIBC__)
  // M_MMAP_THRESHOLD set by hand turns glibc's dynamic threshold off for the process's life; the
  // trim threshold is then no longer doubled with it either.
  if (mallopt(M_MMAP_THRESHOLD, static_cast<int>(kMmapThresholdBytes)) != 1) {
    return {false, "mallopt(M_MMAP_THRESHOLD) refused"};
  }
  return {true, "malloc: blocks >= " + std::to_string(kMmapThresholdBytes / 1024) +
                    " KiB are mapped and unmapped (fixed mmap threshold)"};
#else
  return {true, "malloc: not glibc, left as it is"};
#endif
}

}  // namespace openral::hal
