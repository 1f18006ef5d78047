#include "openral_hal/source_arbiter.hpp"

#include <gtest/gtest.h>

namespace openral::hal
{
namespace
{

constexpr std::uint32_t kTimeout = 20;
constexpr std::uint64_t kA = 0xa, kB = 0xb;

TEST(SourceArbiter, first_source_becomes_active_without_counting_a_takeover)
{
  SourceArbiter arb(kTimeout);
  EXPECT_EQ(arb.active(), 0u);
  EXPECT_EQ(arb.offer(kA, 0, 0), SourceVerdict::kTakeover);
  EXPECT_EQ(arb.active(), kA);
  EXPECT_EQ(arb.takeovers(), 0u);
  EXPECT_EQ(arb.resumed_trace_id(), 0u);
  EXPECT_EQ(arb.offer(kA, 1, 0), SourceVerdict::kActive);
}

TEST(SourceArbiter, second_live_source_is_refused_until_the_first_is_silent_for_the_timeout)
{
  SourceArbiter arb(kTimeout);
  ASSERT_EQ(arb.offer(kA, 0, 0), SourceVerdict::kTakeover);
  ASSERT_EQ(arb.offer(kA, 10, 5), SourceVerdict::kActive);
  EXPECT_EQ(arb.offer(kB, 11, 5), SourceVerdict::kConflict);
  EXPECT_EQ(arb.offer(kB, 10 + kTimeout - 1, 5), SourceVerdict::kConflict);
  EXPECT_EQ(arb.active(), kA);
  EXPECT_EQ(arb.offer(kB, 10 + kTimeout, 5), SourceVerdict::kTakeover);
  EXPECT_EQ(arb.active(), kB);
  EXPECT_EQ(arb.takeovers(), 1u);
  EXPECT_EQ(arb.offer(kA, 10 + kTimeout + 1, 0),
            SourceVerdict::kConflict);  // now A is the intruder
}

TEST(SourceArbiter, a_gone_source_is_replaced_at_once)
{
  SourceArbiter arb(kTimeout);
  ASSERT_EQ(arb.offer(kA, 0, 0), SourceVerdict::kTakeover);
  arb.gone(kB);  // not the active one: changes nothing
  EXPECT_EQ(arb.offer(kB, 1, 0), SourceVerdict::kConflict);
  arb.gone(kA);
  EXPECT_EQ(arb.offer(kB, 2, 0), SourceVerdict::kTakeover);
  EXPECT_EQ(arb.takeovers(), 1u);
  EXPECT_EQ(arb.offer(kB, 3, 0), SourceVerdict::kActive);
}

TEST(SourceArbiter, trace_order_is_remembered_per_source)
{
  SourceArbiter arb(kTimeout);
  ASSERT_EQ(arb.offer(kA, 0, 0), SourceVerdict::kTakeover);
  ASSERT_EQ(arb.offer(kB, 100, 70), SourceVerdict::kTakeover);  // A applied up to 70
  EXPECT_EQ(arb.resumed_trace_id(), 0u);                        // B starts fresh
  ASSERT_EQ(arb.offer(kA, 200, 9), SourceVerdict::kTakeover);   // B applied up to 9
  EXPECT_EQ(arb.resumed_trace_id(), 70u);                       // A cannot replay 1..70
  ASSERT_EQ(arb.offer(kB, 300, 80), SourceVerdict::kTakeover);
  EXPECT_EQ(arb.resumed_trace_id(), 9u);
  EXPECT_EQ(arb.takeovers(), 3u);
}

TEST(SourceArbiter, memory_is_bounded_and_forgets_the_oldest_source)
{
  SourceArbiter arb(1);
  std::uint64_t tick = 0;
  for (std::uint64_t s = 1; s <= SourceArbiter::kRememberedSources + 2; ++s) {
    ASSERT_EQ(arb.offer(s, tick++, 1000 + s), SourceVerdict::kTakeover);
  }
  ASSERT_EQ(arb.offer(1, tick++, 0), SourceVerdict::kTakeover);
  EXPECT_EQ(arb.resumed_trace_id(), 0u);  // source 1 was forgotten
  ASSERT_EQ(arb.offer(SourceArbiter::kRememberedSources + 1, tick++, 0), SourceVerdict::kTakeover);
  EXPECT_EQ(arb.resumed_trace_id(), 1000u + SourceArbiter::kRememberedSources + 2);
}

}  // namespace
}  // namespace openral::hal
