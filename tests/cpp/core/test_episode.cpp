// Episode rules: the seeded draw is SplitMix64's published sequence turned into doubles without
// any platform-dependent step, and a requested state is refused for each reason the contract
// names.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hal_fixtures.hpp"
#include "openral_hal/episode.hpp"

namespace openral::hal
{
namespace
{

TEST(SplitMix64, gives_the_reference_sequence)
{
  // The reference outputs of Vigna's splitmix64.c for seeds 0 and 1234567.
  SplitMix64 zero(0);
  EXPECT_EQ(zero.next(), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(zero.next(), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(zero.next(), 0x06C45D188009454FULL);
  SplitMix64 r(1234567);
  EXPECT_EQ(r.next(), 6457827717110365317ULL);
  EXPECT_EQ(r.next(), 3203168211198807973ULL);
  EXPECT_EQ(r.next(), 9817491932198370423ULL);
}

TEST(SplitMix64, unit_doubles_are_the_top_53_bits_in_zero_one)
{
  SplitMix64 a(99);
  SplitMix64 b(99);
  for (int i = 0; i < 10000; ++i) {
    const std::uint64_t word = a.next();
    const double u = b.unit();
    EXPECT_EQ(u, static_cast<double>(word >> 11) / 9007199254740992.0);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
  SplitMix64 c(5);
  EXPECT_EQ(c.uniform(0.25, 0.25), 0.25);
}

class EpisodeRulesTest : public ::testing::Test
{
protected:
  RobotDescription description_ = testing::shipped_description();
  EpisodeRules rules_{description_};

  ResetAsk explicit_ask() const
  {
    ResetAsk a;
    a.request_id = 7;
    a.has_initial_state = true;
    a.state.base_pose = {0.5, -0.25, 0.3};
    a.state.arm = {0.1, -0.5, 0.0, -2.0, 0.0, 1.5, 0.7};
    a.state.object_pose = {0.9, 0.1, 0.6, 0.0, 0.0, 0.0, 1.0};
    return a;
  }
};

TEST_F(EpisodeRulesTest, seed_42_draws_the_values_computed_independently)
{
  // Computed in Python (IEEE doubles, no fused multiply-add) from the same sequence and the
  // shipped ranges: any platform must reproduce these bits.
  const InitialState s = rules_.draw(42);
  EXPECT_EQ(s.base_pose[0], 0x1.8bc7a75acc490p-6);
  EXPECT_EQ(s.base_pose[1], -0x1.1699f5c0f8504p-5);
  EXPECT_EQ(s.base_pose[2], -0x1.6abd6a9f8602ap-5);
  EXPECT_EQ(s.arm[0], -0x1.fe8e4cd8e2a80p-6);
  EXPECT_EQ(s.arm[1], -0x1.c16df84ffd81fp-1);
  EXPECT_EQ(s.arm[3], -0x1.34cd3da327d97p+1);
  EXPECT_EQ(s.arm[6], 0x1.9e41a4f0e96b6p-1);
  EXPECT_EQ(s.object_pose[0], 0x1.dd55a7509daedp-1);
  EXPECT_EQ(s.object_pose[1], -0x1.6f918e2f21580p-11);
  EXPECT_EQ(s.object_pose[2], 0.60);
  const double yaw = 0x1.0760dc72f9140p-7;
  EXPECT_DOUBLE_EQ(s.object_pose[5], std::sin(0.5 * yaw));
  EXPECT_DOUBLE_EQ(s.object_pose[6], std::cos(0.5 * yaw));
}

TEST_F(EpisodeRulesTest, draws_stay_inside_the_declared_ranges_and_differ_by_seed)
{
  const ResetRanges & r = *description_.reset;
  InitialState previous = rules_.draw(0);
  for (std::uint64_t seed = 1; seed < 500; ++seed) {
    const InitialState s = rules_.draw(seed);
    for (std::size_t i = 0; i < 3; ++i) {
      ASSERT_GE(s.base_pose[i], r.base[i].lo);
      ASSERT_LE(s.base_pose[i], r.base[i].hi);
    }
    for (std::size_t i = 0; i < 7; ++i) {
      ASSERT_GE(s.arm[i], r.arm[i].lo);
      ASSERT_LE(s.arm[i], r.arm[i].hi);
    }
    ASSERT_GE(s.object_pose[0], r.object[0].lo);
    ASSERT_LE(s.object_pose[1], r.object[1].hi);
    ASSERT_NE(s.arm, previous.arm);
    previous = s;
  }
  EXPECT_EQ(rules_.draw(17).arm, rules_.draw(17).arm);
}

TEST_F(EpisodeRulesTest, seeded_request_gets_the_draw_of_its_seed)
{
  ResetAsk a;
  a.request_id = 1;
  a.seed = 42;
  InitialState out;
  ASSERT_EQ(rules_.prepare(a, out), std::nullopt);
  EXPECT_EQ(out.arm, rules_.draw(42).arm);
  EXPECT_EQ(out.base_pose, rules_.draw(42).base_pose);
}

TEST_F(EpisodeRulesTest, explicit_state_is_taken_as_given)
{
  const ResetAsk a = explicit_ask();
  InitialState out;
  ASSERT_EQ(rules_.prepare(a, out), std::nullopt);
  EXPECT_EQ(out.base_pose, a.state.base_pose);
  EXPECT_EQ(out.arm, a.state.arm);
  EXPECT_EQ(out.object_pose, a.state.object_pose);
}

TEST_F(EpisodeRulesTest, request_id_zero_is_invalid)
{
  ResetAsk a = explicit_ask();
  a.request_id = 0;
  InitialState out;
  EXPECT_EQ(rules_.prepare(a, out), ResetResult::kRefusedInvalid);
}

TEST_F(EpisodeRulesTest, non_finite_values_are_invalid)
{
  InitialState out;
  ResetAsk a = explicit_ask();
  a.state.arm[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rules_.prepare(a, out), ResetResult::kRefusedInvalid);
  a = explicit_ask();
  a.state.object_pose[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(rules_.prepare(a, out), ResetResult::kRefusedInvalid);
}

TEST_F(EpisodeRulesTest, values_outside_the_joint_limits_are_invalid)
{
  InitialState out;
  ResetAsk a = explicit_ask();
  a.state.arm[3] = -0.05;  // panda_joint4's upper limit is -0.0698
  EXPECT_EQ(rules_.prepare(a, out), ResetResult::kRefusedInvalid);
  a = explicit_ask();
  a.state.base_pose[0] = 10.5;
  EXPECT_EQ(rules_.prepare(a, out), ResetResult::kRefusedInvalid);
}

TEST_F(EpisodeRulesTest, a_near_unit_quaternion_is_normalized_anything_else_is_invalid)
{
  InitialState out;
  ResetAsk a = explicit_ask();
  a.state.object_pose = {0.9, 0.0, 0.6, 0.0, 0.0, 0.0, 1.0005};
  ASSERT_EQ(rules_.prepare(a, out), std::nullopt);
  EXPECT_DOUBLE_EQ(out.object_pose[6], 1.0);
  a.state.object_pose = {0.9, 0.0, 0.6, 0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(rules_.prepare(a, out), ResetResult::kRefusedInvalid);
  a.state.object_pose = {0.9, 0.0, 0.6, 0.0, 0.0, 0.0, 1.1};
  EXPECT_EQ(rules_.prepare(a, out), ResetResult::kRefusedInvalid);
}

TEST_F(EpisodeRulesTest, seeded_request_without_ranges_is_unsupported_explicit_still_works)
{
  RobotDescription bare = description_;
  bare.reset.reset();
  const EpisodeRules rules(bare);
  EXPECT_FALSE(rules.has_ranges());
  ResetAsk seeded;
  seeded.request_id = 3;
  InitialState out;
  EXPECT_EQ(rules.prepare(seeded, out), ResetResult::kRefusedUnsupported);
  EXPECT_EQ(rules.prepare(explicit_ask(), out), std::nullopt);
}

}  // namespace
}  // namespace openral::hal
