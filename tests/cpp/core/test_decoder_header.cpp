// Decoder header rules, the same on every surface: names, trace id, chunk count, stamp, frames
// and end effectors, and that the header is checked first.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "decoder_wire.hpp"

namespace openral::hal::testing
{
namespace
{

TEST_F(DecoderTest, null_name_pointers_read_as_empty_names)
{
  TwistWire w;
  w.msg.header.frame_id = nullptr;
  w.msg.header.ee_name = nullptr;
  expect_accepted(w.msg);
  EXPECT_STREQ(chunk_header(out_).frame_id.text.data(), "");
}

TEST_F(DecoderTest, name_of_exactly_max_length_is_copied_whole)
{
  RobotDescription d = shipped_robot();
  const std::string long_frame(kMaxNameLength, 'f');
  d.frames.push_back(long_frame);
  d.body_twist_frames.push_back(long_frame);
  const Decoder decoder(d);
  TwistWire w;
  w.msg.header.frame_id = const_cast<char *>(long_frame.c_str());
  Refusal why;
  ASSERT_TRUE(decoder.decode(w.msg, out_, why));
  EXPECT_EQ(std::string(chunk_header(out_).frame_id.text.data()), long_frame);
}

TEST_F(DecoderTest, zero_trace_id_is_refused_as_bad_header)
{
  CartesianWire w;
  w.msg.header.trace_id = 0;
  const Refusal why = expect_refused(w.msg, DropReason::kBadHeader);
  EXPECT_EQ(why.trace_id, 0u);
  EXPECT_EQ(why.mode, static_cast<std::uint8_t>(Mode::kCartesianDelta));
}

TEST_F(DecoderTest, stamp_with_nanosec_of_a_second_or_more_is_refused_as_bad_header)
{
  CartesianWire w;
  w.msg.header.stamp.nanosec = 1'000'000'000U;
  expect_refused(w.msg, DropReason::kBadHeader);
  w.msg.header.stamp.nanosec = 999'999'999U;
  expect_accepted(w.msg);
}

TEST_F(DecoderTest, undeclared_frame_id_is_refused_as_unknown_frame)
{
  CartesianWire w;
  w.msg.header.frame_id = const_cast<char *>("map");
  const Refusal why = expect_refused(w.msg, DropReason::kUnknownFrame);
  EXPECT_EQ(why.trace_id, 42u);
}

TEST_F(DecoderTest, declared_frame_a_surface_is_not_executed_in_is_refused_as_unknown_frame)
{
  TwistWire twist;
  twist.msg.header.frame_id =
      const_cast<char *>("world");  // declared, but the base runs twists in base_link
  expect_refused(twist.msg, DropReason::kUnknownFrame);
  twist.msg.header.frame_id = const_cast<char *>("base_link");
  expect_accepted(twist.msg);
  CartesianWire delta;
  delta.msg.header.frame_id = const_cast<char *>("world");
  expect_refused(delta.msg, DropReason::kUnknownFrame);
  delta.msg.header.frame_id = const_cast<char *>("panda_link0");
  expect_accepted(delta.msg);
  GripperWire gripper;  // surfaces without a frame rule take any declared frame
  gripper.msg.header.frame_id = const_cast<char *>("world");
  expect_accepted(gripper.msg);
}

TEST_F(DecoderTest, undeclared_ee_name_is_refused_as_unknown_ee)
{
  GripperWire w;
  w.msg.header.ee_name = const_cast<char *>("left_hand");
  const Refusal why = expect_refused(w.msg, DropReason::kUnknownEe);
  EXPECT_EQ(why.mode, static_cast<std::uint8_t>(Mode::kGripperPosition));
  EXPECT_EQ(why.trace_id, 42u);
}

TEST_F(DecoderTest, chunk_count_outside_1_to_4_is_refused_as_bad_header_with_its_trace_id)
{
  for (const std::uint8_t count : {std::uint8_t{0}, std::uint8_t{5}, std::uint8_t{255}}) {
    GripperWire w;
    w.msg.header.chunk_count = count;
    const Refusal why = expect_refused(w.msg, DropReason::kBadHeader);
    EXPECT_EQ(why.trace_id, 42u) << "chunk_count " << int{count};
  }
  for (const std::uint8_t count : {std::uint8_t{1}, std::uint8_t{4}}) {
    GripperWire w;
    w.msg.header.chunk_count = count;
    expect_accepted(w.msg);
  }
}

TEST_F(DecoderTest, names_longer_than_max_length_are_refused_as_bad_header)
{
  const std::string too_long(kMaxNameLength + 1, 'x');
  const std::string at_limit(kMaxNameLength, 'x');
  {
    CartesianWire w;
    w.msg.header.frame_id = const_cast<char *>(too_long.c_str());
    expect_refused(w.msg, DropReason::kBadHeader);
  }
  {
    CartesianWire w;
    w.msg.header.ee_name = const_cast<char *>(too_long.c_str());
    expect_refused(w.msg, DropReason::kBadHeader);
  }
  {
    // At the limit the name is well-formed, just not declared.
    CartesianWire w;
    w.msg.header.frame_id = const_cast<char *>(at_limit.c_str());
    expect_refused(w.msg, DropReason::kUnknownFrame);
  }
}

TEST_F(DecoderTest, every_declared_frame_and_end_effector_and_empty_names_are_accepted)
{
  for (const auto & frame : shipped_robot().frames) {
    GripperWire w;  // no per-surface frame rule: every declared frame is accepted
    w.msg.header.frame_id = const_cast<char *>(frame.c_str());
    expect_accepted(w.msg);
  }
  for (const auto & frame : shipped_robot().cartesian_delta_frames) {
    CartesianWire w;
    w.msg.header.frame_id = const_cast<char *>(frame.c_str());
    expect_accepted(w.msg);
  }
  CartesianWire w;
  w.msg.header.frame_id = const_cast<char *>("");
  w.msg.header.ee_name = const_cast<char *>("");
  expect_accepted(w.msg);
}

TEST_F(DecoderTest, frame_names_are_matched_exactly_not_by_prefix)
{
  CartesianWire w;
  w.msg.header.frame_id = const_cast<char *>("base");  // prefix of base_link
  expect_refused(w.msg, DropReason::kUnknownFrame);
  w.msg.header.frame_id = const_cast<char *>("base_link_");
  expect_refused(w.msg, DropReason::kUnknownFrame);
}

TEST_F(DecoderTest, header_is_checked_before_horizon_and_values)
{
  TwistWire w(0);
  w.msg.header.trace_id = 0;
  expect_refused(w.msg, DropReason::kBadHeader);
}

}  // namespace
}  // namespace openral::hal::testing
