// Legacy flat ActionChunk_ (hal_node/src/legacy_decoder.cpp): mode and width rules, reshaping
// row-major data into the typed chunk, and the same validation as the typed topics.

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "decoder_wire.hpp"

namespace openral::hal::testing
{
namespace
{

TEST_F(DecoderTest, legacy_chunk_with_unknown_control_mode_is_refused_as_unknown_mode)
{
  LegacyWire w(5, 6);
  const Refusal why = expect_refused(w.msg, DropReason::kUnknownMode);
  EXPECT_EQ(why.mode, 5u);
  EXPECT_EQ(why.trace_id, 99u);
  EXPECT_EQ(why.expected_width, 0u);
  EXPECT_EQ(why.received_width, 6u);
}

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

}  // namespace
}  // namespace openral::hal::testing
