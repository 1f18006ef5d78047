// Decoder, GRIPPER_POSITION chunks: openings in metres inside the panda_gripper joint's limits.

#include <gtest/gtest.h>

#include <cstdint>

#include "decoder_wire.hpp"

namespace openral::hal::testing
{
namespace
{

TEST_F(DecoderTest, gripper_chunk_decodes_openings_in_metres)
{
  GripperWire w(2);
  w.opening[1] = 0.08;
  const auto & c = decoded_as<GripperPositionChunk>(w.msg);
  EXPECT_EQ(c.horizon, 2u);
  EXPECT_EQ(c.rows[0].opening, kOpening);
  EXPECT_EQ(c.rows[1].opening, 0.08);
}

TEST_F(DecoderTest, value_outside_description_limits_is_refused_as_out_of_range)
{
  GripperWire w;
  w.opening[0] = 0.081;
  const Refusal why = expect_refused(w.msg, DropReason::kOutOfRange);
  EXPECT_EQ(why.mode, static_cast<std::uint8_t>(Mode::kGripperPosition));
  EXPECT_EQ(why.expected_width, 1u);
  EXPECT_EQ(why.received_width, 1u);
}

TEST_F(DecoderTest, gripper_opening_bounds_are_inclusive)
{
  for (const double v : {0.0, 0.08}) {
    GripperWire w;
    w.opening[0] = v;
    expect_accepted(w.msg);
  }
  for (const double v : {-0.0001, 0.0801}) {
    GripperWire w;
    w.opening[0] = v;
    expect_refused(w.msg, DropReason::kOutOfRange);
  }
}

}  // namespace
}  // namespace openral::hal::testing
