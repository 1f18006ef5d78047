// Decoder: what every typed surface shares (the horizon, the untouched output, finiteness,
// the description's limits) and validate(), the one check every decoded chunk goes through.

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <variant>

#include "decoder_wire.hpp"
#include "openral_hal/config_error.hpp"

namespace openral::hal::testing
{
namespace
{

TEST_F(DecoderTest, refusal_leaves_the_output_chunk_untouched)
{
  GripperWire good;
  expect_accepted(good.msg);
  TwistWire bad;
  bad.rows[0].twist[0] = 5.0;
  expect_refused(bad.msg, DropReason::kOutOfRange);
  ASSERT_TRUE(std::holds_alternative<GripperPositionChunk>(out_));
  EXPECT_EQ(std::get<GripperPositionChunk>(out_).rows[0].opening, kOpening);
}

TEST_F(DecoderTest, chunk_with_more_than_max_horizon_rows_is_refused_as_bad_horizon)
{
  TwistWire w(kMaxHorizon + 1);
  const Refusal why = expect_refused(w.msg, DropReason::kBadHorizon);
  EXPECT_EQ(why.mode, static_cast<std::uint8_t>(Mode::kBodyTwist));
  EXPECT_EQ(why.expected_width, 6u);
}

TEST_F(DecoderTest, empty_chunk_is_refused_as_bad_horizon_for_every_typed_mode)
{
  expect_refused(CartesianWire(0).msg, DropReason::kBadHorizon);
  expect_refused(GripperWire(0).msg, DropReason::kBadHorizon);
  expect_refused(TwistWire(0).msg, DropReason::kBadHorizon);
}

TEST_F(DecoderTest, exactly_max_horizon_rows_are_accepted_and_one_more_is_refused)
{
  expect_accepted(CartesianWire(kMaxHorizon).msg);
  expect_accepted(GripperWire(kMaxHorizon).msg);
  expect_accepted(TwistWire(kMaxHorizon).msg);
  expect_refused(CartesianWire(kMaxHorizon + 1).msg, DropReason::kBadHorizon);
  expect_refused(GripperWire(kMaxHorizon + 1).msg, DropReason::kBadHorizon);
  JointWire j;
  expect_refused(j.with10(kMaxHorizon + 1), DropReason::kBadHorizon);
}

TEST_F(DecoderTest, sequence_with_length_but_no_buffer_is_refused_as_bad_horizon)
{
  CartesianWire w(2);
  w.msg.rows._buffer = nullptr;
  expect_refused(w.msg, DropReason::kBadHorizon);
}

TEST_F(DecoderTest, tighter_description_limits_tighten_the_decoder)
{
  RobotDescription d = shipped_robot();
  d.joints[kJointCount - 1].upper = 0.02;  // panda_gripper
  d.max_linear_speed = 0.5;
  const Decoder decoder(d);
  Refusal why;
  GripperWire g;
  EXPECT_FALSE(decoder.decode(g.msg, out_, why));  // 0.03 > 0.02
  EXPECT_EQ(why.reason, DropReason::kOutOfRange);
  TwistWire t;
  t.rows[0].twist[0] = 0.6;
  EXPECT_FALSE(decoder.decode(t.msg, out_, why));
  EXPECT_EQ(why.reason, DropReason::kOutOfRange);
}

TEST_P(NonFiniteSweep, any_slot_of_any_typed_mode_is_refused_as_non_finite)
{
  const double bad = GetParam();
  for (const std::size_t width : {std::size_t{7}, std::size_t{10}, std::size_t{11}}) {
    for (std::size_t i = 0; i < width; ++i) {
      JointWire w;
      w.row(width, i % 2)[i] = bad;
      expect_refused(w.with(width, 2), DropReason::kNonFinite);
    }
  }
  for (std::size_t i = 0; i < 6; ++i) {
    CartesianWire c;
    c.rows[1].delta[i] = bad;
    expect_refused(c.msg, DropReason::kNonFinite);
    TwistWire t;
    t.rows[1].twist[i] = bad;
    expect_refused(t.msg, DropReason::kNonFinite);
  }
  GripperWire g;
  g.opening[1] = bad;
  expect_refused(g.msg, DropReason::kNonFinite);
}

TEST_F(DecoderTest, validate_accepts_a_decoded_chunk)
{
  expect_accepted(TwistWire(3).msg);
  Refusal why;
  EXPECT_TRUE(decoder_.validate(out_, why));
}

TEST_F(DecoderTest, validate_refuses_a_typed_chunk_built_by_hand_with_each_reason)
{
  Refusal why;
  GripperPositionChunk c;
  c.header.trace_id = 5;
  c.horizon = 1;
  c.rows[0].opening = 0.02;
  EXPECT_TRUE(decoder_.validate(c, why));

  GripperPositionChunk no_rows = c;
  no_rows.horizon = 0;
  EXPECT_FALSE(decoder_.validate(no_rows, why));
  EXPECT_EQ(why.reason, DropReason::kBadHorizon);
  EXPECT_EQ(why.trace_id, 5u);
  EXPECT_EQ(why.mode, static_cast<std::uint8_t>(Mode::kGripperPosition));

  GripperPositionChunk too_many = c;
  too_many.horizon = kMaxHorizon + 1;
  EXPECT_FALSE(decoder_.validate(too_many, why));
  EXPECT_EQ(why.reason, DropReason::kBadHorizon);

  GripperPositionChunk unterminated = c;
  unterminated.header.ee_name.text.fill('e');
  EXPECT_FALSE(decoder_.validate(unterminated, why));
  EXPECT_EQ(why.reason, DropReason::kBadHeader);

  GripperPositionChunk no_trace = c;
  no_trace.header.trace_id = 0;
  EXPECT_FALSE(decoder_.validate(no_trace, why));
  EXPECT_EQ(why.reason, DropReason::kBadHeader);

  GripperPositionChunk nan = c;
  nan.rows[0].opening = std::numeric_limits<double>::signaling_NaN();
  EXPECT_FALSE(decoder_.validate(nan, why));
  EXPECT_EQ(why.reason, DropReason::kNonFinite);

  BodyTwistChunk twist;
  twist.header.trace_id = 5;
  twist.horizon = 1;
  twist.rows[0].twist[4] = 0.1;
  EXPECT_FALSE(decoder_.validate(twist, why));
  EXPECT_EQ(why.reason, DropReason::kNonPlanarTwist);
  EXPECT_EQ(why.expected_width, 6u);

  JointPositionChunk7 arm;
  arm.header.trace_id = 5;
  arm.horizon = 1;  // all-zero row: panda_joint4 = 0 is above its upper limit
  EXPECT_FALSE(decoder_.validate(arm, why));
  EXPECT_EQ(why.reason, DropReason::kOutOfRange);
  EXPECT_EQ(why.received_width, 7u);

  CartesianDeltaChunk cart;
  cart.header.trace_id = 5;
  cart.horizon = 1;
  std::snprintf(cart.header.frame_id.text.data(), cart.header.frame_id.text.size(), "odom");
  EXPECT_FALSE(decoder_.validate(cart, why));
  EXPECT_EQ(why.reason, DropReason::kUnknownFrame);
}

TEST(DecoderSetup, description_without_eleven_joints_is_refused_at_construction)
{
  RobotDescription d = shipped_robot();
  d.joints.pop_back();
  EXPECT_THROW(Decoder{d}, ConfigError);
}

INSTANTIATE_TEST_SUITE_P(QuietSignalingInfinite, NonFiniteSweep,
                         ::testing::Values(std::numeric_limits<double>::quiet_NaN(),
                                           -std::numeric_limits<double>::quiet_NaN(),
                                           std::numeric_limits<double>::signaling_NaN(),
                                           std::numeric_limits<double>::infinity(),
                                           -std::numeric_limits<double>::infinity()));

}  // namespace
}  // namespace openral::hal::testing
