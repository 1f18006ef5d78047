// Decoder, JOINT_POSITION chunks: the three row widths, a chunk with none or several, and the
// description's joint limits.

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>

#include "decoder_wire.hpp"

namespace openral::hal::testing
{
namespace
{

TEST_F(DecoderTest, joint_chunk_with_7_wide_rows_decodes_as_arm_targets)
{
  JointWire w;
  const auto & c = decoded_as<JointPositionChunk7>(w.with7(3));
  EXPECT_EQ(c.horizon, 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < 7; ++i) {
      EXPECT_EQ(c.rows[k].q[i], kHome11[3 + i]);
    }
  }
  EXPECT_EQ(chunk_mode(out_), Mode::kJointPosition);
  EXPECT_EQ(chunk_width(out_), 7u);
}

TEST_F(DecoderTest, joint_chunk_with_10_wide_rows_decodes_as_base_and_arm_targets)
{
  JointWire w;
  const auto & c = decoded_as<JointPositionChunk10>(w.with10(2));
  EXPECT_EQ(c.horizon, 2u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(c.rows[1].q[i], kHome11[i]);
  }
}

TEST_F(DecoderTest, joint_chunk_with_11_wide_rows_decodes_with_the_gripper_column)
{
  JointWire w;
  const auto & c = decoded_as<JointPositionChunk11>(w.with11(kMaxHorizon));
  EXPECT_EQ(c.horizon, kMaxHorizon);
  EXPECT_EQ(c.rows[kMaxHorizon - 1].q, kHome11);
}

TEST_F(DecoderTest, joint_chunk_with_two_row_widths_is_refused_as_wrong_width)
{
  JointWire w;
  w.with7(1);
  const Refusal why = expect_refused(w.with11(1), DropReason::kWrongWidth);
  EXPECT_EQ(why.mode, static_cast<std::uint8_t>(Mode::kJointPosition));
  EXPECT_EQ(why.expected_width, 11u);
  EXPECT_EQ(why.received_width, 18u);  // 7 + 11: the widths present
}

TEST_F(DecoderTest, joint_chunk_with_no_rows_is_refused_as_wrong_width_received_zero)
{
  JointWire w;
  const Refusal why = expect_refused(w.msg, DropReason::kWrongWidth);
  EXPECT_EQ(why.expected_width, 11u);
  EXPECT_EQ(why.received_width, 0u);
}

TEST_F(DecoderTest, joint_chunk_reports_the_sum_of_every_width_present)
{
  {
    JointWire w;
    w.with7(1);
    EXPECT_EQ(expect_refused(w.with10(1), DropReason::kWrongWidth).received_width, 17u);
  }
  {
    JointWire w;
    w.with10(2);
    EXPECT_EQ(expect_refused(w.with11(1), DropReason::kWrongWidth).received_width, 21u);
  }
  {
    JointWire w;
    w.with7(1);
    w.with10(1);
    EXPECT_EQ(expect_refused(w.with11(1), DropReason::kWrongWidth).received_width, 28u);
  }
}

TEST_F(DecoderTest, seven_wide_rows_are_checked_against_the_arm_joint_limits)
{
  // Column 3 of a 7-wide row is panda_joint4 (upper -0.0698): 0 is out of range there,
  // while column 3 of a 10-wide row is panda_joint1, where 0 is fine.
  JointWire w7;
  w7.rows7[0].q[3] = 0.0;
  expect_refused(w7.with7(1), DropReason::kOutOfRange);
  JointWire w10;
  w10.rows10[0].q[3] = 0.0;
  expect_accepted(w10.with10(1));
}

TEST_F(DecoderTest, joint_limits_are_inclusive_and_read_from_the_description)
{
  const auto & joints = shipped_robot().joints;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    for (const double v : {joints[j].lower, joints[j].upper}) {
      JointWire w;
      w.rows11[0].q[j] = v;
      expect_accepted(w.with11(1));
    }
    for (const double v : {joints[j].lower - 1e-6, joints[j].upper + 1e-6}) {
      JointWire w;
      w.rows11[0].q[j] = v;
      const Refusal why = expect_refused(w.with11(1), DropReason::kOutOfRange);
      EXPECT_EQ(why.expected_width, 11u) << joints[j].name;
      EXPECT_EQ(why.received_width, 11u) << joints[j].name;
    }
  }
}

TEST_F(DecoderTest, ten_wide_rows_check_base_limits)
{
  JointWire w;
  w.rows10[0].q[0] = 10.5;  // base_x upper 10 m
  expect_refused(w.with10(1), DropReason::kOutOfRange);
}

TEST_F(DecoderTest, bad_value_in_the_last_row_is_found)
{
  JointWire w;
  w.rows11[kMaxHorizon - 1].q[10] = 0.5;
  expect_refused(w.with11(kMaxHorizon), DropReason::kOutOfRange);
}

}  // namespace
}  // namespace openral::hal::testing
