#ifndef OPENRAL_TESTS__DECODER_WIRE_HPP_
#define OPENRAL_TESTS__DECODER_WIRE_HPP_

// Shared by the decoder tests (tests/cpp/core/test_decoder*.cpp, test_legacy_decoder.cpp):
// hand-built wire samples (idlc C structs whose `_buffer` points at arrays they own, `_release`
// false), valid reference values and the DecoderTest fixture.

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "hal_fixtures.hpp"
#include "openral_hal/decoder.hpp"

namespace openral::hal::testing
{

using WireHeader = openral_msgs_msg_dds__ChunkHeader_;
using WireJoint = openral_msgs_msg_dds__JointPositionChunk_;

inline constexpr std::size_t kCapacity = kMaxHorizon + 8;  // room for an oversized chunk

// A posture inside every limit of config/panda_mobile/robot.yaml, in wire order.
inline constexpr std::array<double, 11> kHome11 = {0.5,  -0.25, 0.1, 0.0, -0.3, 0.0,
                                                   -2.0, 0.0,   1.8, 0.7, 0.04};
inline constexpr std::array<double, 6> kCartesian = {0.1, -0.2, 0.3, -0.4, 0.5, -0.6};
inline constexpr std::array<double, 6> kTwist = {0.4, -0.3, 0.0, 0.0, 0.0, 0.9};
inline constexpr double kOpening = 0.03;

/// Loaded once for the whole test program.
inline const RobotDescription & shipped_robot()
{
  static const RobotDescription d = shipped_description();
  return d;
}

inline WireHeader make_header(std::uint64_t trace_id = 42, std::uint8_t chunk_count = 3,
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
inline double valid_value(std::uint8_t mode, std::size_t width, std::size_t row, std::size_t i)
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
inline const double * values_of(const JointPositions7 & r) { return r.q.data(); }
inline const double * values_of(const JointPositions10 & r) { return r.q.data(); }
inline const double * values_of(const JointPositions11 & r) { return r.q.data(); }
inline const double * values_of(const CartesianDelta & r) { return r.delta.data(); }
inline const double * values_of(const GripperPosition & r) { return &r.opening; }
inline const double * values_of(const BodyTwist & r) { return r.twist.data(); }

/// All rows of a decoded chunk, row-major (test-only: allocates).
inline std::vector<double> flatten(const AnyChunk & chunk)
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
  /// `n` rows of `width` (7, 10 or 11).
  WireJoint & with(std::size_t width, std::size_t n)
  {
    return width == 7 ? with7(n) : width == 10 ? with10(n) : with11(n);
  }
  /// The values of row `k` of `width` (7, 10 or 11).
  double * row(std::size_t width, std::size_t k)
  {
    return width == 7 ? rows7[k].q : width == 10 ? rows10[k].q : rows11[k].q;
  }
};

struct CartesianWire
{
  std::array<openral_msgs_msg_dds__CartesianDeltaRow_, kCapacity> rows{};
  openral_msgs_msg_dds__CartesianDeltaChunk_ msg{};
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
  openral_msgs_msg_dds__GripperPositionChunk_ msg{};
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
  openral_msgs_msg_dds__BodyTwistChunk_ msg{};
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
  openral_msgs_msg_dds__ActionChunk_ msg{};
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
  DecoderTest() : decoder_(shipped_robot()) {}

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

  /// Decode `msg`, which must be accepted as a `C`. @return the decoded chunk.
  template <typename C, typename Msg>
  const C & decoded_as(const Msg & msg)
  {
    expect_accepted(msg);
    if (!std::holds_alternative<C>(out_)) {
      ADD_FAILURE() << "decoded as alternative " << out_.index();
      out_ = C{};
    }
    return std::get<C>(out_);
  }

  Decoder decoder_;
  AnyChunk out_;
};

/// Every way a double is not finite, for the sweeps over each slot.
class NonFiniteSweep : public DecoderTest, public ::testing::WithParamInterface<double>
{
};

}  // namespace openral::hal::testing

#endif  // OPENRAL_TESTS__DECODER_WIRE_HPP_
