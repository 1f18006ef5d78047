// Decoder, BODY_TWIST chunks and the teleop twist: planarity, speed limits, and the order of
// the value rules.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>
#include <optional>

#include "decoder_wire.hpp"

namespace openral::hal::testing
{
namespace
{

TEST_F(DecoderTest, body_twist_chunk_decodes_planar_twist)
{
  TwistWire w(1);
  const auto & c = decoded_as<BodyTwistChunk>(w.msg);
  EXPECT_STREQ(c.header.frame_id.text.data(), "base_link");
  EXPECT_STREQ(c.header.ee_name.text.data(), "");
  EXPECT_EQ(c.horizon, 1u);
  EXPECT_EQ(c.rows[0].twist, kTwist);
}

TEST_F(DecoderTest, twist_with_nonzero_vz_is_refused_as_non_planar)
{
  TwistWire w;
  w.rows[1].twist[2] = 0.1;
  const Refusal why = expect_refused(w.msg, DropReason::kNonPlanarTwist);
  EXPECT_EQ(why.mode, static_cast<std::uint8_t>(Mode::kBodyTwist));
  EXPECT_EQ(why.received_width, 6u);
}

TEST_F(DecoderTest, body_twist_speed_limits_are_inclusive)
{
  {
    TwistWire w;
    const double edge[6] = {1.0, -1.0, 0.0, 0.0, 0.0, -1.5};
    std::copy(std::begin(edge), std::end(edge), std::begin(w.rows[0].twist));
    expect_accepted(w.msg);
  }
  for (const std::size_t i : {std::size_t{0}, std::size_t{1}}) {
    TwistWire w;
    w.rows[0].twist[i] = -1.01;
    expect_refused(w.msg, DropReason::kOutOfRange);
  }
  TwistWire w;
  w.rows[0].twist[5] = 1.51;
  expect_refused(w.msg, DropReason::kOutOfRange);
}

TEST_F(DecoderTest, twist_with_nonzero_wx_or_wy_is_refused_as_non_planar)
{
  for (const std::size_t i : {std::size_t{3}, std::size_t{4}}) {
    TwistWire w;
    w.rows[0].twist[i] = -1e-9;
    expect_refused(w.msg, DropReason::kNonPlanarTwist);
  }
}

TEST_F(DecoderTest, twist_with_negative_zero_vz_is_planar)
{
  TwistWire w;
  w.rows[0].twist[2] = -0.0;
  expect_accepted(w.msg);
}

TEST_F(DecoderTest, twist_checks_finiteness_then_planarity_then_ranges)
{
  {
    TwistWire w;  // NaN vx in row 1 beats non-planar vz in row 0
    w.rows[0].twist[2] = 0.5;
    w.rows[1].twist[0] = std::numeric_limits<double>::quiet_NaN();
    expect_refused(w.msg, DropReason::kNonFinite);
  }
  {
    TwistWire w;  // non-planar in row 1 beats out-of-range vx in row 0
    w.rows[0].twist[0] = 3.0;
    w.rows[1].twist[4] = 0.5;
    expect_refused(w.msg, DropReason::kNonPlanarTwist);
  }
  {
    TwistWire w;  // a NaN vz is NON_FINITE, not NON_PLANAR
    w.rows[0].twist[2] = std::numeric_limits<double>::quiet_NaN();
    expect_refused(w.msg, DropReason::kNonFinite);
  }
}

TEST(DecoderCheckTwist, teleop_twist_follows_the_body_twist_row_rules)
{
  const Decoder decoder(
      RobotDescription::load(OPENRAL_SOURCE_DIR "/config/panda_mobile/robot.yaml"));
  const auto reason_of = [&decoder](std::array<double, 6> v) {
    BodyTwist t;
    t.twist = v;
    Refusal why;
    return decoder.check_twist(t, why) ? std::optional<DropReason>{}
                                       : std::optional<DropReason>{why.reason};
  };
  EXPECT_EQ(reason_of({0.5, -0.2, 0, 0, 0, 1.0}), std::nullopt);
  EXPECT_EQ(reason_of({std::nan(""), 0, 0, 0, 0, 0}), DropReason::kNonFinite);
  EXPECT_EQ(reason_of({0.1, 0, 0.1, 0, 0, 0}), DropReason::kNonPlanarTwist);
  EXPECT_EQ(reason_of({1.5, 0, 0, 0, 0, 0}), DropReason::kOutOfRange);
  EXPECT_EQ(reason_of({0, 0, 0, 0, 0, 2.0}), DropReason::kOutOfRange);
}

}  // namespace
}  // namespace openral::hal::testing
