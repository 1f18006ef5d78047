// Decoder: wire sample (idlc C struct) -> validated typed chunk, or a typed refusal.
// Wire structs are filled by hand: `_buffer` points at stack arrays, `_release` is false.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "openral_hal/config_error.hpp"
#include "openral_hal/decoder.hpp"

namespace openral::hal
{
namespace
{

using WireHeader = openral_msgs_msg_dds__ChunkHeader_;
using WireJoint = openral_msgs_msg_dds__JointPositionChunk_;
using WireCartesian = openral_msgs_msg_dds__CartesianDeltaChunk_;
using WireGripper = openral_msgs_msg_dds__GripperPositionChunk_;
using WireTwist = openral_msgs_msg_dds__BodyTwistChunk_;
using WireLegacy = openral_msgs_msg_dds__ActionChunk_;

constexpr std::size_t kCapacity = kMaxHorizon + 8;  // room for an oversized chunk

// A posture inside every limit of config/panda_mobile/robot.yaml, in wire order.
constexpr std::array<double, 11> kHome11 = {0.5,  -0.25, 0.1, 0.0, -0.3, 0.0,
                                            -2.0, 0.0,   1.8, 0.7, 0.04};
constexpr std::array<double, 6> kCartesian = {0.1, -0.2, 0.3, -0.4, 0.5, -0.6};
constexpr std::array<double, 6> kTwist = {0.4, -0.3, 0.0, 0.0, 0.0, 0.9};
constexpr double kOpening = 0.03;

const RobotDescription & shipped_description()
{
  static const RobotDescription d =
      RobotDescription::load(std::string(OPENRAL_SOURCE_DIR) + "/config/panda_mobile/robot.yaml");
  return d;
}

WireHeader make_header(std::uint64_t trace_id = 42, std::uint8_t chunk_count = 3,
                       const char * frame_id = "", const char * ee_name = "")
{
  WireHeader h{};
  h.trace_id = trace_id;
  h.chunk_count = chunk_count;
  h.stamp.sec = 12;
  h.stamp.nanosec = 345;
  h.frame_id = const_cast<char *>(frame_id);  // the decoder only reads
  h.ee_name = const_cast<char *>(ee_name);
  return h;
}

template <typename Seq, typename T, std::size_t N>
void point(Seq & seq, std::array<T, N> & buffer, std::size_t length)
{
  seq._maximum = static_cast<std::uint32_t>(length);
  seq._length = static_cast<std::uint32_t>(length);
  seq._buffer = buffer.data();
  seq._release = false;
}

/// The valid reference row of a legacy (mode, width), value k * 0.01 away per row where nonzero.
double valid_value(std::uint8_t mode, std::size_t width, std::size_t row, std::size_t i)
{
  double base = 0.0;
  switch (mode) {
    case 1:
      base = kHome11[(width == 7 ? 3 : 0) + i];
      break;
    case 2:
      base = kCartesian[i];
      break;
    case 3:
      base = kOpening;
      break;
    case 4:
      base = kTwist[i];
      break;
    default:
      break;
  }
  return base == 0.0 ? 0.0 : base + 0.01 * static_cast<double>(row);
}

/// Typed-side row access for assertions.
const double * values_of(const JointPositions7 & r) { return r.q.data(); }
const double * values_of(const JointPositions10 & r) { return r.q.data(); }
const double * values_of(const JointPositions11 & r) { return r.q.data(); }
const double * values_of(const CartesianDelta & r) { return r.delta.data(); }
const double * values_of(const GripperPosition & r) { return &r.opening; }
const double * values_of(const BodyTwist & r) { return r.twist.data(); }

/// All rows of a decoded chunk, row-major (test-only: allocates).
std::vector<double> flatten(const AnyChunk & chunk)
{
  return std::visit(
      [](const auto & c) {
        using C = std::decay_t<decltype(c)>;
        std::vector<double> v;
        for (std::size_t k = 0; k < c.horizon; ++k) {
          const double * row = values_of(c.rows[k]);
          v.insert(v.end(), row, row + C::kWidth);
        }
        return v;
      },
      chunk);
}

/// Hand-built wire samples that own their row storage.
struct JointWire
{
  std::array<openral_msgs_msg_dds__JointRow7_, kCapacity> rows7{};
  std::array<openral_msgs_msg_dds__JointRow10_, kCapacity> rows10{};
  std::array<openral_msgs_msg_dds__JointRow11_, kCapacity> rows11{};
  WireJoint msg{};

  JointWire()
  {
    msg.header = make_header();
    for (std::size_t k = 0; k < kCapacity; ++k) {
      for (std::size_t i = 0; i < 11; ++i) {
        if (i < 7) {
          rows7[k].q[i] = kHome11[3 + i];
        }
        if (i < 10) {
          rows10[k].q[i] = kHome11[i];
        }
        rows11[k].q[i] = kHome11[i];
      }
    }
  }
  WireJoint & with7(std::size_t n)
  {
    point(msg.rows7, rows7, n);
    return msg;
  }
  WireJoint & with10(std::size_t n)
  {
    point(msg.rows10, rows10, n);
    return msg;
  }
  WireJoint & with11(std::size_t n)
  {
    point(msg.rows11, rows11, n);
    return msg;
  }
};

struct CartesianWire
{
  std::array<openral_msgs_msg_dds__CartesianDeltaRow_, kCapacity> rows{};
  WireCartesian msg{};
  explicit CartesianWire(std::size_t n = 2)
  {
    msg.header = make_header(42, 3, "panda_link0", "panda_hand");
    for (auto & r : rows) {
      for (std::size_t i = 0; i < 6; ++i) {
        r.delta[i] = kCartesian[i];
      }
    }
    point(msg.rows, rows, n);
  }
};

struct GripperWire
{
  std::array<double, kCapacity> opening{};
  WireGripper msg{};
  explicit GripperWire(std::size_t n = 2)
  {
    msg.header = make_header(42, 3, "", "panda_hand");
    opening.fill(kOpening);
    point(msg.opening, opening, n);
  }
};

struct TwistWire
{
  std::array<openral_msgs_msg_dds__BodyTwistRow_, kCapacity> rows{};
  WireTwist msg{};
  explicit TwistWire(std::size_t n = 2)
  {
    msg.header = make_header(42, 3, "base_link");
    for (auto & r : rows) {
      for (std::size_t i = 0; i < 6; ++i) {
        r.twist[i] = kTwist[i];
      }
    }
    point(msg.rows, rows, n);
  }
};

struct LegacyWire
{
  std::array<double, kCapacity * 11> data{};
  WireLegacy msg{};
  /// `horizon` valid rows of `mode` at width `n_dof` (values from valid_value()).
  LegacyWire(std::uint8_t mode, std::uint32_t n_dof, std::size_t horizon = 3)
  {
    msg.header = make_header(99, 1);
    msg.control_mode = mode;
    msg.n_dof = n_dof;
    for (std::size_t k = 0; k < horizon && n_dof > 0; ++k) {
      for (std::size_t i = 0; i < n_dof && k * n_dof + i < data.size(); ++i) {
        data[k * n_dof + i] = valid_value(mode, n_dof, k, i);
      }
    }
    point(msg.data, data, horizon * n_dof);
  }
  void set_length(std::size_t length) { point(msg.data, data, length); }
};

class DecoderTest : public ::testing::Test
{
protected:
  DecoderTest() : decoder_(shipped_description()) {}

  template <typename Msg>
  Refusal expect_refused(const Msg & msg, DropReason reason)
  {
    Refusal why;
    EXPECT_FALSE(decoder_.decode(msg, out_, why));
    EXPECT_EQ(why.reason, reason) << "got " << drop_reason_name(why.reason) << ", expected "
                                  << drop_reason_name(reason);
    return why;
  }

  template <typename Msg>
  void expect_accepted(const Msg & msg)
  {
    Refusal why;
    EXPECT_TRUE(decoder_.decode(msg, out_, why)) << drop_reason_name(why.reason);
  }

  Decoder decoder_;
  AnyChunk out_;
};

// ---------------------------------------------------------------- per-mode happy paths

TEST_F(DecoderTest, joint_chunk_with_7_wide_rows_decodes_as_arm_targets)
{
  JointWire w;
  expect_accepted(w.with7(3));
  ASSERT_TRUE(std::holds_alternative<JointPositionChunk7>(out_));
  const auto & c = std::get<JointPositionChunk7>(out_);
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
  expect_accepted(w.with10(2));
  ASSERT_TRUE(std::holds_alternative<JointPositionChunk10>(out_));
  const auto & c = std::get<JointPositionChunk10>(out_);
  EXPECT_EQ(c.horizon, 2u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(c.rows[1].q[i], kHome11[i]);
  }
}

TEST_F(DecoderTest, joint_chunk_with_11_wide_rows_decodes_with_the_gripper_column)
{
  JointWire w;
  expect_accepted(w.with11(kMaxHorizon));
  ASSERT_TRUE(std::holds_alternative<JointPositionChunk11>(out_));
  const auto & c = std::get<JointPositionChunk11>(out_);
  EXPECT_EQ(c.horizon, kMaxHorizon);
  EXPECT_EQ(c.rows[kMaxHorizon - 1].q, kHome11);
}

TEST_F(DecoderTest, cartesian_chunk_decodes_rows_and_header)
{
  CartesianWire w(4);
  expect_accepted(w.msg);
  ASSERT_TRUE(std::holds_alternative<CartesianDeltaChunk>(out_));
  const auto & c = std::get<CartesianDeltaChunk>(out_);
  EXPECT_EQ(c.horizon, 4u);
  EXPECT_EQ(c.rows[3].delta, kCartesian);
  EXPECT_EQ(c.header.trace_id, 42u);
  EXPECT_EQ(c.header.chunk_count, 3u);
  EXPECT_EQ(c.header.stamp_ns, 12'000'000'345LL);
  EXPECT_STREQ(c.header.frame_id.text.data(), "panda_link0");
  EXPECT_STREQ(c.header.ee_name.text.data(), "panda_hand");
}

TEST_F(DecoderTest, gripper_chunk_decodes_openings_in_metres)
{
  GripperWire w(2);
  w.opening[1] = 0.08;
  expect_accepted(w.msg);
  ASSERT_TRUE(std::holds_alternative<GripperPositionChunk>(out_));
  const auto & c = std::get<GripperPositionChunk>(out_);
  EXPECT_EQ(c.horizon, 2u);
  EXPECT_EQ(c.rows[0].opening, kOpening);
  EXPECT_EQ(c.rows[1].opening, 0.08);
}

TEST_F(DecoderTest, body_twist_chunk_decodes_planar_twist)
{
  TwistWire w(1);
  expect_accepted(w.msg);
  ASSERT_TRUE(std::holds_alternative<BodyTwistChunk>(out_));
  const auto & c = std::get<BodyTwistChunk>(out_);
  EXPECT_EQ(c.horizon, 1u);
  EXPECT_EQ(c.rows[0].twist, kTwist);
  EXPECT_STREQ(c.header.frame_id.text.data(), "base_link");
  EXPECT_STREQ(c.header.ee_name.text.data(), "");
}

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
  RobotDescription d = shipped_description();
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

// ---------------------------------------------------------------- one test per refusal reason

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

TEST_F(DecoderTest, value_outside_description_limits_is_refused_as_out_of_range)
{
  GripperWire w;
  w.opening[0] = 0.081;
  const Refusal why = expect_refused(w.msg, DropReason::kOutOfRange);
  EXPECT_EQ(why.mode, static_cast<std::uint8_t>(Mode::kGripperPosition));
  EXPECT_EQ(why.expected_width, 1u);
  EXPECT_EQ(why.received_width, 1u);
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

TEST_F(DecoderTest, legacy_chunk_with_unknown_control_mode_is_refused_as_unknown_mode)
{
  LegacyWire w(5, 6);
  const Refusal why = expect_refused(w.msg, DropReason::kUnknownMode);
  EXPECT_EQ(why.mode, 5u);
  EXPECT_EQ(why.trace_id, 99u);
  EXPECT_EQ(why.expected_width, 0u);
  EXPECT_EQ(why.received_width, 6u);
}

TEST_F(DecoderTest, chunk_with_more_than_max_horizon_rows_is_refused_as_bad_horizon)
{
  TwistWire w(kMaxHorizon + 1);
  const Refusal why = expect_refused(w.msg, DropReason::kBadHorizon);
  EXPECT_EQ(why.mode, static_cast<std::uint8_t>(Mode::kBodyTwist));
  EXPECT_EQ(why.expected_width, 6u);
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
  AnyChunk out;
  Refusal why;
  EXPECT_TRUE(decoder_.decode(w.msg, out, why));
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
  AnyChunk out;
  Refusal why;
  EXPECT_TRUE(decoder_.decode(twist.msg, out, why));
  CartesianWire delta;
  delta.msg.header.frame_id = const_cast<char *>("world");
  expect_refused(delta.msg, DropReason::kUnknownFrame);
  delta.msg.header.frame_id = const_cast<char *>("panda_link0");
  EXPECT_TRUE(decoder_.decode(delta.msg, out, why));
  GripperWire gripper;  // surfaces without a frame rule take any declared frame
  gripper.msg.header.frame_id = const_cast<char *>("world");
  EXPECT_TRUE(decoder_.decode(gripper.msg, out, why));
}

TEST_F(DecoderTest, undeclared_ee_name_is_refused_as_unknown_ee)
{
  GripperWire w;
  w.msg.header.ee_name = const_cast<char *>("left_hand");
  const Refusal why = expect_refused(w.msg, DropReason::kUnknownEe);
  EXPECT_EQ(why.trace_id, 42u);
}

TEST_F(DecoderTest, twist_with_nonzero_vz_is_refused_as_non_planar)
{
  TwistWire w;
  w.rows[1].twist[2] = 0.1;
  const Refusal why = expect_refused(w.msg, DropReason::kNonPlanarTwist);
  EXPECT_EQ(why.mode, static_cast<std::uint8_t>(Mode::kBodyTwist));
  EXPECT_EQ(why.received_width, 6u);
}

// ---------------------------------------------------------------- header rules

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
  for (const auto & frame : shipped_description().frames) {
    GripperWire w;  // no per-surface frame rule: every declared frame is accepted
    w.msg.header.frame_id = const_cast<char *>(frame.c_str());
    expect_accepted(w.msg);
  }
  for (const auto & frame : shipped_description().cartesian_delta_frames) {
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

// ---------------------------------------------------------------- horizon rules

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

// ---------------------------------------------------------------- joint widths and ranges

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
  const auto & joints = shipped_description().joints;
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

TEST_F(DecoderTest, tighter_description_limits_tighten_the_decoder)
{
  RobotDescription d = shipped_description();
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

TEST_F(DecoderTest, bad_value_in_the_last_row_is_found)
{
  JointWire w;
  w.rows11[kMaxHorizon - 1].q[10] = 0.5;
  expect_refused(w.with11(kMaxHorizon), DropReason::kOutOfRange);
}

// ---------------------------------------------------------------- cartesian, gripper, twist ranges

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

// ---------------------------------------------------------------- non-finite sweeps

class NonFiniteSweep : public DecoderTest, public ::testing::WithParamInterface<double>
{
};

TEST_P(NonFiniteSweep, any_slot_of_any_typed_mode_is_refused_as_non_finite)
{
  const double bad = GetParam();
  for (std::size_t i = 0; i < 7; ++i) {
    JointWire w;
    w.rows7[1].q[i] = bad;
    expect_refused(w.with7(2), DropReason::kNonFinite);
  }
  for (std::size_t i = 0; i < 10; ++i) {
    JointWire w;
    w.rows10[0].q[i] = bad;
    expect_refused(w.with10(2), DropReason::kNonFinite);
  }
  for (std::size_t i = 0; i < 11; ++i) {
    JointWire w;
    w.rows11[1].q[i] = bad;
    expect_refused(w.with11(2), DropReason::kNonFinite);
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

TEST_P(NonFiniteSweep, any_slot_of_any_legacy_mode_is_refused_as_non_finite)
{
  const double bad = GetParam();
  const std::pair<std::uint8_t, std::uint32_t> cases[] = {{1, 7}, {1, 10}, {1, 11},
                                                          {2, 6}, {3, 1},  {4, 6}};
  for (const auto & [mode, n] : cases) {
    for (std::size_t i = 0; i < 2 * n; ++i) {
      LegacyWire w(mode, n, 2);
      w.data[i] = bad;
      expect_refused(w.msg, DropReason::kNonFinite);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(QuietSignalingInfinite, NonFiniteSweep,
                         ::testing::Values(std::numeric_limits<double>::quiet_NaN(),
                                           -std::numeric_limits<double>::quiet_NaN(),
                                           std::numeric_limits<double>::signaling_NaN(),
                                           std::numeric_limits<double>::infinity(),
                                           -std::numeric_limits<double>::infinity()));

// ---------------------------------------------------------------- legacy flat ActionChunk_

struct LegacyCase
{
  std::uint8_t mode;
  std::uint32_t n_dof;
  std::size_t alternative;  // index into AnyChunk
  const char * name;
};
void PrintTo(const LegacyCase & c, std::ostream * os) { *os << c.name << " n_dof=" << c.n_dof; }

class LegacyRightWidth : public DecoderTest, public ::testing::WithParamInterface<LegacyCase>
{
};

TEST_P(LegacyRightWidth, flat_data_reshapes_row_major_into_the_typed_chunk)
{
  const LegacyCase & p = GetParam();
  LegacyWire w(p.mode, p.n_dof, 3);
  expect_accepted(w.msg);
  EXPECT_EQ(out_.index(), p.alternative);
  EXPECT_EQ(static_cast<std::uint8_t>(chunk_mode(out_)), p.mode);
  EXPECT_EQ(chunk_width(out_), p.n_dof);
  const std::vector<double> expected(w.data.begin(), w.data.begin() + 3 * p.n_dof);
  EXPECT_EQ(flatten(out_), expected);
  EXPECT_EQ(chunk_header(out_).trace_id, 99u);
  EXPECT_EQ(chunk_header(out_).chunk_count, 1u);
}

TEST_P(LegacyRightWidth, one_row_and_max_horizon_rows_are_accepted)
{
  const LegacyCase & p = GetParam();
  expect_accepted(LegacyWire(p.mode, p.n_dof, 1).msg);
  LegacyWire w(p.mode, p.n_dof, 1);
  for (std::size_t k = 1; k < kMaxHorizon; ++k) {  // repeat the valid row 64 times
    for (std::size_t i = 0; i < p.n_dof; ++i) {
      w.data[k * p.n_dof + i] = w.data[i];
    }
  }
  w.set_length(kMaxHorizon * p.n_dof);
  expect_accepted(w.msg);
  std::visit([](const auto & c) { EXPECT_EQ(c.horizon, kMaxHorizon); }, out_);
}

TEST_P(LegacyRightWidth, data_that_is_not_a_whole_number_of_rows_is_refused_as_bad_horizon)
{
  const LegacyCase & p = GetParam();
  LegacyWire w(p.mode, p.n_dof, 3);
  std::vector<std::size_t> lengths = {0, (kMaxHorizon + 1) * p.n_dof};
  if (p.n_dof > 1) {
    lengths.push_back(3 * p.n_dof + 1);  // a trailing partial row is never truncated
    lengths.push_back(p.n_dof - 1);      // nor a single partial row padded
  }
  for (const std::size_t len : lengths) {
    w.set_length(len);
    const Refusal why = expect_refused(w.msg, DropReason::kBadHorizon);
    EXPECT_EQ(why.received_width, p.n_dof) << "length " << len;
    EXPECT_EQ(why.expected_width, p.n_dof) << "length " << len;
  }
}

TEST_P(LegacyRightWidth, legacy_header_is_validated_like_the_typed_paths)
{
  const LegacyCase & p = GetParam();
  LegacyWire w(p.mode, p.n_dof);
  w.msg.header.chunk_count = 0;
  expect_refused(w.msg, DropReason::kBadHeader);
  w.msg.header.chunk_count = 1;
  w.msg.header.ee_name = const_cast<char *>("nope");
  expect_refused(w.msg, DropReason::kUnknownEe);
}

INSTANTIATE_TEST_SUITE_P(EveryMode, LegacyRightWidth,
                         ::testing::Values(LegacyCase{1, 7, 0, "joint_position_7"},
                                           LegacyCase{1, 10, 1, "joint_position_10"},
                                           LegacyCase{1, 11, 2, "joint_position_11"},
                                           LegacyCase{2, 6, 3, "cartesian_delta"},
                                           LegacyCase{3, 1, 4, "gripper_position"},
                                           LegacyCase{4, 6, 5, "body_twist"}),
                         [](const auto & info) { return std::string(info.param.name); });

struct WrongWidthCase
{
  std::uint8_t mode;
  std::uint32_t expected;
  std::vector<std::uint32_t> wrong;
  const char * name;
};
void PrintTo(const WrongWidthCase & c, std::ostream * os) { *os << c.name; }

class LegacyWrongWidth : public DecoderTest, public ::testing::WithParamInterface<WrongWidthCase>
{
};

TEST_P(LegacyWrongWidth, wrong_n_dof_is_refused_with_both_widths_and_never_reshaped)
{
  const WrongWidthCase & p = GetParam();
  for (const std::uint32_t n : p.wrong) {
    // 66 values divide evenly by 1, 2, 3, 6, 11... so only the width rule can refuse them.
    LegacyWire w(p.mode, n, 0);
    w.data.fill(0.0);
    w.set_length(66);
    const Refusal why = expect_refused(w.msg, DropReason::kWrongWidth);
    EXPECT_EQ(why.mode, p.mode) << "n_dof " << n;
    EXPECT_EQ(why.expected_width, p.expected) << "n_dof " << n;
    EXPECT_EQ(why.received_width, n) << "n_dof " << n;
    EXPECT_EQ(why.trace_id, 99u);
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryMode, LegacyWrongWidth,
    ::testing::Values(WrongWidthCase{1, 11, {0, 1, 2, 3, 6, 8, 9, 12, 66}, "joint_position"},
                      WrongWidthCase{2, 6, {0, 1, 3, 7, 11}, "cartesian_delta"},
                      WrongWidthCase{3, 1, {0, 2, 3, 6}, "gripper_position"},
                      WrongWidthCase{4, 6, {0, 1, 3, 7, 11}, "body_twist"}),
    [](const auto & info) { return std::string(info.param.name); });

TEST_F(DecoderTest, legacy_control_mode_outside_1_to_4_is_refused_as_unknown_mode)
{
  for (const std::uint8_t mode : {std::uint8_t{0}, std::uint8_t{5}, std::uint8_t{255}}) {
    LegacyWire w(mode, 6);
    const Refusal why = expect_refused(w.msg, DropReason::kUnknownMode);
    EXPECT_EQ(why.mode, mode);
    EXPECT_EQ(why.received_width, 6u);
  }
}

TEST_F(DecoderTest, legacy_mode_is_checked_before_width_and_width_before_horizon)
{
  LegacyWire unknown(9, 5, 0);
  unknown.set_length(7);
  expect_refused(unknown.msg, DropReason::kUnknownMode);
  LegacyWire wrong(2, 5, 0);
  wrong.set_length(7);
  expect_refused(wrong.msg, DropReason::kWrongWidth);
}

TEST_F(DecoderTest, legacy_payload_is_validated_after_reshaping)
{
  {
    LegacyWire w(4, 6, 2);
    w.data[6 + 3] = 0.2;  // row 1 wx
    expect_refused(w.msg, DropReason::kNonPlanarTwist);
  }
  {
    LegacyWire w(3, 1, 4);
    w.data[3] = 0.09;
    expect_refused(w.msg, DropReason::kOutOfRange);
  }
  {
    LegacyWire w(1, 7, 2);
    w.data[7 + 3] = 0.0;  // row 1, panda_joint4
    const Refusal why = expect_refused(w.msg, DropReason::kOutOfRange);
    EXPECT_EQ(why.expected_width, 7u);
    EXPECT_EQ(why.received_width, 7u);
  }
  {
    LegacyWire w(2, 6, 2);
    w.data[11] = -1.5;
    expect_refused(w.msg, DropReason::kOutOfRange);
  }
}

TEST_F(DecoderTest, legacy_and_typed_paths_produce_the_same_chunk)
{
  LegacyWire legacy(2, 6, 2);
  legacy.msg.header = make_header(42, 3, "panda_link0", "panda_hand");
  CartesianWire typed(2);
  for (std::size_t k = 0; k < 2; ++k) {
    for (std::size_t i = 0; i < 6; ++i) {
      typed.rows[k].delta[i] = legacy.data[k * 6 + i];
    }
  }
  expect_accepted(typed.msg);
  const AnyChunk from_typed = out_;
  expect_accepted(legacy.msg);
  EXPECT_EQ(flatten(out_), flatten(from_typed));
  EXPECT_EQ(chunk_header(out_).stamp_ns, chunk_header(from_typed).stamp_ns);
  EXPECT_STREQ(chunk_header(out_).ee_name.text.data(), "panda_hand");
}

// ---------------------------------------------------------------- validate() on typed chunks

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
  RobotDescription d = shipped_description();
  d.joints.pop_back();
  EXPECT_THROW(Decoder{d}, ConfigError);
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
}  // namespace openral::hal
