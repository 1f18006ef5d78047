#include "openral_hal/decoder.hpp"

#include <cmath>
#include <cstring>
#include <type_traits>
#include <variant>

#include "openral_hal/config_error.hpp"
#include "wire_copy.hpp"

namespace openral::hal
{
namespace
{

constexpr std::size_t kGripperJoint = joints::kGripperFirst;
constexpr std::size_t kArmFirstJoint = joints::kArmFirst;

/// The refusal with everything but `reason`, which the failing rule decides.
Refusal make_refusal(std::uint64_t trace_id, std::uint8_t mode, std::size_t expected,
                     std::size_t received) noexcept
{
  Refusal r;
  r.trace_id = trace_id;
  r.mode = mode;
  r.expected_width = static_cast<std::uint32_t>(expected);
  r.received_width = static_cast<std::uint32_t>(received);
  return r;
}

/// Set the reason on a prefilled refusal; @return false for `return fail(...)`.
bool fail(Refusal & r, DropReason reason) noexcept
{
  r.reason = reason;
  return false;
}

/// Copy the prefilled `base` into the caller's `why` with `reason`; @return false.
bool refuse(Refusal & why, const Refusal & base, DropReason reason) noexcept
{
  why = base;
  why.reason = reason;
  return false;
}

/// `name` is "" or one of `accepted`. std::string::compare(const char *) does not allocate.
bool is_known(const std::vector<std::string> & accepted, const char * name) noexcept
{
  if (name[0] == '\0') {
    return true;
  }
  for (const auto & a : accepted) {
    if (a.compare(name) == 0) {
      return true;
    }
  }
  return false;
}

/// A typed Name must hold a NUL inside its array: a longer wire name is copied without one, and
/// a chunk built in Python might have none.
bool terminated(const Name & n) noexcept
{
  return std::memchr(n.text.data(), '\0', n.text.size()) != nullptr;
}

/// Row values of each wire row type.
const double * wire_values(const openral_msgs_msg_dds__JointRow7_ & r) noexcept { return r.q; }
const double * wire_values(const openral_msgs_msg_dds__JointRow10_ & r) noexcept { return r.q; }
const double * wire_values(const openral_msgs_msg_dds__JointRow11_ & r) noexcept { return r.q; }
const double * wire_values(const openral_msgs_msg_dds__CartesianDeltaRow_ & r) noexcept
{
  return r.delta;
}
const double * wire_values(const openral_msgs_msg_dds__BodyTwistRow_ & r) noexcept
{
  return r.twist;
}
const double * wire_values(const double & opening) noexcept { return &opening; }

/// A per-mode sample's header and row sequence copied into a Chunk<Row>.
template <typename Row, typename Seq>
AnyChunk copy_sample(const openral_msgs_msg_dds__ChunkHeader_ & header, const Seq & rows) noexcept
{
  AnyChunk copy{std::in_place_type<Chunk<Row>>};
  auto & c = std::get<Chunk<Row>>(copy);
  wire_copy::copy_header(header, c.header);
  wire_copy::copy_rows(
      rows._buffer == nullptr ? 0 : rows._length,
      [&rows](std::size_t k) { return wire_values(rows._buffer[k]); }, c);
  return copy;
}

}  // namespace

Decoder::Decoder(const RobotDescription & description)
    : max_linear_speed_(description.max_linear_speed),
      max_angular_speed_(description.max_angular_speed),
      max_cartesian_delta_(description.max_cartesian_delta),
      frames_(description.frames),
      end_effectors_(description.end_effectors),
      twist_frames_(description.body_twist_frames),
      delta_frames_(description.cartesian_delta_frames)
{
  if (description.joints.size() != kJointCount) {
    throw ConfigError("robot description '" + description.name + "': decoder needs " +
                      std::to_string(kJointCount) + " joints, got " +
                      std::to_string(description.joints.size()));
  }
  for (std::size_t i = 0; i < kJointCount; ++i) {
    lower_[i] = description.joints[i].lower;
    upper_[i] = description.joints[i].upper;
  }
}

bool Decoder::check_header(const ChunkHeader & header, Refusal & why) const noexcept
{
  if (!terminated(header.frame_id) || !terminated(header.ee_name)) {
    return fail(why, DropReason::kBadHeader);
  }
  if (header.trace_id == 0 || header.chunk_count < 1 || header.chunk_count > kMaxChunksPerTrace) {
    return fail(why, DropReason::kBadHeader);
  }
  const char * frame_id = header.frame_id.text.data();
  if (!is_known(frames_, frame_id)) {
    return fail(why, DropReason::kUnknownFrame);
  }
  // A declared frame the surface is not executed in is refused, never reinterpreted.
  const std::vector<std::string> * surface_frames =
      why.mode == static_cast<std::uint8_t>(Mode::kBodyTwist)        ? &twist_frames_
      : why.mode == static_cast<std::uint8_t>(Mode::kCartesianDelta) ? &delta_frames_
                                                                     : nullptr;
  if (surface_frames != nullptr && !surface_frames->empty() &&
      !is_known(*surface_frames, frame_id)) {
    return fail(why, DropReason::kUnknownFrame);
  }
  if (!is_known(end_effectors_, header.ee_name.text.data())) {
    return fail(why, DropReason::kUnknownEe);
  }
  return true;
}

template <typename RowAt>
bool Decoder::check_rows(Mode mode, std::size_t width, std::size_t horizon, RowAt row_at,
                         Refusal & why) const noexcept
{
  // 1. finiteness over the whole chunk: a NaN anywhere is NON_FINITE, whatever else is wrong.
  for (std::size_t k = 0; k < horizon; ++k) {
    const double * v = row_at(k);
    for (std::size_t i = 0; i < width; ++i) {
      if (!std::isfinite(v[i])) {
        return fail(why, DropReason::kNonFinite);
      }
    }
  }
  // 2. planarity (body twist only): vz, wx, wy must be exactly zero.
  if (mode == Mode::kBodyTwist) {
    for (std::size_t k = 0; k < horizon; ++k) {
      const double * v = row_at(k);
      if (v[2] != 0.0 || v[3] != 0.0 || v[4] != 0.0) {
        return fail(why, DropReason::kNonPlanarTwist);
      }
    }
  }
  // 3. ranges from the robot description (bounds inclusive).
  for (std::size_t k = 0; k < horizon; ++k) {
    const double * v = row_at(k);
    bool ok = true;
    switch (mode) {
      case Mode::kJointPosition: {
        const std::size_t first = width == 7 ? kArmFirstJoint : 0;
        for (std::size_t i = 0; i < width; ++i) {
          ok = ok && v[i] >= lower_[first + i] && v[i] <= upper_[first + i];
        }
        break;
      }
      case Mode::kCartesianDelta:
        for (std::size_t i = 0; i < width; ++i) {
          ok = ok && std::fabs(v[i]) <= max_cartesian_delta_;
        }
        break;
      case Mode::kGripperPosition:
        ok = v[0] >= lower_[kGripperJoint] && v[0] <= upper_[kGripperJoint];
        break;
      case Mode::kBodyTwist:
        ok = std::fabs(v[0]) <= max_linear_speed_ && std::fabs(v[1]) <= max_linear_speed_ &&
             std::fabs(v[5]) <= max_angular_speed_;
        break;
    }
    if (!ok) {
      return fail(why, DropReason::kOutOfRange);
    }
  }
  return true;
}

bool Decoder::check_twist(const BodyTwist & twist, Refusal & why) const noexcept
{
  return check_rows(
      Mode::kBodyTwist, BodyTwistChunk::kWidth, 1,
      [&twist](std::size_t) { return twist.twist.data(); }, why);
}

bool Decoder::validate(const AnyChunk & chunk, Refusal & why) const noexcept
{
  return std::visit(
      [&](const auto & c) -> bool {
        using C = std::decay_t<decltype(c)>;
        Refusal r = make_refusal(c.header.trace_id, static_cast<std::uint8_t>(C::kMode), C::kWidth,
                                 C::kWidth);
        if (!check_header(c.header, r)) {
          return refuse(why, r, r.reason);
        }
        if (c.horizon < 1 || c.horizon > kMaxHorizon) {
          return refuse(why, r, DropReason::kBadHorizon);
        }
        const auto row_at = [&c](std::size_t k) { return wire_copy::row_data(c.rows[k]); };
        if (!check_rows(C::kMode, C::kWidth, c.horizon, row_at, r)) {
          return refuse(why, r, r.reason);
        }
        return true;
      },
      chunk);
}

bool Decoder::accept(const openral_msgs_msg_dds__ChunkHeader_ & wire, const AnyChunk & copy,
                     AnyChunk & out, Refusal & why) const noexcept
{
  if (!wire_copy::stamp_is_normalized(wire)) {
    why = refusal_of(copy, DropReason::kBadHeader);
    return false;
  }
  if (!validate(copy, why)) {
    return false;
  }
  out = copy;
  return true;
}

bool Decoder::refuse_shape(const openral_msgs_msg_dds__ChunkHeader_ & wire, std::uint8_t mode,
                           std::size_t expected_width, std::size_t received_width, DropReason shape,
                           Refusal & why) const noexcept
{
  Refusal r = make_refusal(wire.trace_id, mode, expected_width, received_width);
  ChunkHeader header;
  wire_copy::copy_header(wire, header);
  if (!wire_copy::stamp_is_normalized(wire)) {
    return refuse(why, r, DropReason::kBadHeader);
  }
  if (!check_header(header, r)) {
    return refuse(why, r, r.reason);
  }
  return refuse(why, r, shape);
}

bool Decoder::decode(const openral_msgs_msg_dds__JointPositionChunk_ & in, AnyChunk & out,
                     Refusal & why) const noexcept
{
  const std::size_t present = (in.rows7._length > 0 ? 7U : 0U) +
                              (in.rows10._length > 0 ? 10U : 0U) +
                              (in.rows11._length > 0 ? 11U : 0U);
  switch (present) {
    case 7:
      return accept(in.header, copy_sample<JointPositions7>(in.header, in.rows7), out, why);
    case 10:
      return accept(in.header, copy_sample<JointPositions10>(in.header, in.rows10), out, why);
    case 11:
      return accept(in.header, copy_sample<JointPositions11>(in.header, in.rows11), out, why);
    default:  // expected: the full row
      return refuse_shape(in.header, static_cast<std::uint8_t>(Mode::kJointPosition),
                          JointPositionChunk11::kWidth, present, DropReason::kWrongWidth, why);
  }
}

bool Decoder::decode(const openral_msgs_msg_dds__CartesianDeltaChunk_ & in, AnyChunk & out,
                     Refusal & why) const noexcept
{
  return accept(in.header, copy_sample<CartesianDelta>(in.header, in.rows), out, why);
}

bool Decoder::decode(const openral_msgs_msg_dds__GripperPositionChunk_ & in, AnyChunk & out,
                     Refusal & why) const noexcept
{
  return accept(in.header, copy_sample<GripperPosition>(in.header, in.opening), out, why);
}

bool Decoder::decode(const openral_msgs_msg_dds__BodyTwistChunk_ & in, AnyChunk & out,
                     Refusal & why) const noexcept
{
  return accept(in.header, copy_sample<BodyTwist>(in.header, in.rows), out, why);
}

}  // namespace openral::hal
