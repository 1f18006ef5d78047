// Decoder, CARTESIAN_DELTA chunks: rows, finiteness and the normalized delta limit.

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <limits>

#include "decoder_wire.hpp"

namespace openral::hal::testing
{
namespace
{

TEST_F(DecoderTest, cartesian_chunk_decodes_rows_and_header)
{
  CartesianWire w(4);
  const auto & c = decoded_as<CartesianDeltaChunk>(w.msg);
  EXPECT_EQ(c.horizon, 4u);
  EXPECT_EQ(c.rows[3].delta, kCartesian);
  EXPECT_EQ(c.header.trace_id, 42u);
  EXPECT_EQ(c.header.chunk_count, 3u);
  EXPECT_EQ(c.header.stamp_ns, 12'000'000'345LL);
  EXPECT_STREQ(c.header.frame_id.text.data(), "panda_link0");
  EXPECT_STREQ(c.header.ee_name.text.data(), "panda_hand");
}

TEST_F(DecoderTest, nan_payload_is_refused_as_non_finite)
{
  CartesianWire w;
  w.rows[1].delta[4] = std::numeric_limits<double>::quiet_NaN();
  const Refusal why = expect_refused(w.msg, DropReason::kNonFinite);
  EXPECT_EQ(why.trace_id, 42u);
  EXPECT_EQ(why.mode, static_cast<std::uint8_t>(Mode::kCartesianDelta));
  EXPECT_EQ(why.expected_width, 6u);
  EXPECT_EQ(why.received_width, 6u);
}

TEST_F(DecoderTest, cartesian_delta_within_max_delta_inclusive_is_accepted)
{
  CartesianWire w;
  for (std::size_t i = 0; i < 6; ++i) {
    w.rows[0].delta[i] = i % 2 == 0 ? 1.0 : -1.0;
  }
  expect_accepted(w.msg);
}

TEST_F(DecoderTest, cartesian_delta_beyond_max_delta_is_refused_on_any_axis)
{
  for (std::size_t i = 0; i < 6; ++i) {
    for (const double v : {1.0001, -1.0001}) {
      CartesianWire w;
      w.rows[0].delta[i] = v;
      expect_refused(w.msg, DropReason::kOutOfRange);
    }
  }
}

}  // namespace
}  // namespace openral::hal::testing
