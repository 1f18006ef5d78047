// The node's malloc policy: blocks at or above the fixed threshold are mapped and unmapped every
// time, also after one has been freed (glibc's default would raise the threshold past them at
// that first free and serve the next ones from an arena that never gives pages back).

#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdlib>
#include <cstring>

#include "address_sanitizer.hpp"
#include "openral_hal/node/malloc_policy.hpp"

namespace openral::hal
{
namespace
{

std::size_t mapped_bytes() { return mallinfo2().hblkhd; }

constexpr const char * kAsanOwnsMalloc =
    "ASan owns malloc: glibc's mallopt and mallinfo2 do not describe its allocator";

TEST(MallocPolicy, a_block_like_a_receive_buffer_is_mapped_again_after_one_was_freed)
{
  if (OPENRAL_UNDER_ASAN) GTEST_SKIP() << kAsanOwnsMalloc;
  ASSERT_TRUE(apply_malloc_policy().ok);
  constexpr std::size_t kBuffer = (1U << 20) + 48;  // Cyclone's 1 MiB receive buffer + header
  for (int round = 0; round < 3; ++round) {
    const std::size_t before = mapped_bytes();
    auto * p = static_cast<char *>(std::malloc(kBuffer));
    ASSERT_NE(p, nullptr);
    std::memset(p, round, kBuffer);
    EXPECT_GE(mapped_bytes(), before + kBuffer) << "round " << round << ": served from an arena";
    std::free(p);
    EXPECT_EQ(mapped_bytes(), before) << "round " << round << ": not given back";
  }
}

TEST(MallocPolicy, blocks_under_the_threshold_still_come_from_the_arenas)
{
  if (OPENRAL_UNDER_ASAN) GTEST_SKIP() << kAsanOwnsMalloc;
  ASSERT_TRUE(apply_malloc_policy().ok);
  const std::size_t before = mapped_bytes();
  void * p = std::malloc(kMmapThresholdBytes / 2);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(mapped_bytes(), before);
  std::free(p);
}

}  // namespace
}  // namespace openral::hal
