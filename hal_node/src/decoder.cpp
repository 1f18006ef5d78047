#include "openral_hal/decoder.hpp"

#include <cmath>
#include <cstring>
#include <type_traits>
#include <variant>

#include "openral_hal/config_error.hpp"

namespace openral::hal
{
namespace
{

constexpr std::size_t kGripperJoint = kJointCount - 1;  // panda_gripper, last in wire order
constexpr std::size_t kArmFirstJoint = 3;               // panda_joint1
/// expected_width reported when a joint chunk's width is refused: the full 11-wide row.
constexpr std::uint32_t kJointExpectedWidth = 11;

/// The refusal every decode path fills up front; only `reason` is decided later.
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

/// strlen capped at `cap + 1`: an unterminated or huge wire name costs O(cap), not O(length).
std::size_t bounded_length(const char * s, std::size_t cap) noexcept
{
  std::size_t n = 0;
  while (n <= cap && s[n] != '\0') {
    ++n;
  }
  return n;
}

/// Wire names are unbounded C strings; null means "".
const char * or_empty(const char * s) noexcept { return s == nullptr ? "" : s; }

/// A typed Name must hold a NUL inside its array (Python-built chunks might not).
bool terminated(const Name & n) noexcept
{
  return std::memchr(n.text.data(), '\0', n.text.size()) != nullptr;
}

void copy_name(const char * src, Name & dst) noexcept
{
  const std::size_t n = std::strlen(src);  // already checked <= kMaxNameLength
  std::memcpy(dst.text.data(), src, n);
  dst.text[n] = '\0';
}

void copy_header(const openral_msgs_msg_dds__ChunkHeader_ & in, ChunkHeader & out) noexcept
{
  out.trace_id = in.trace_id;
  out.chunk_count = in.chunk_count;
  out.stamp_ns = static_cast<std::int64_t>(in.stamp.sec) * 1'000'000'000LL +
                 static_cast<std::int64_t>(in.stamp.nanosec);
  copy_name(or_empty(in.frame_id), out.frame_id);
  copy_name(or_empty(in.ee_name), out.ee_name);
}

/// A wire sequence's length is a usable horizon: 1..kMaxHorizon and backed by a buffer.
template <typename Seq>
bool horizon_ok(const Seq & seq) noexcept
{
  return seq._length >= 1 && seq._length <= kMaxHorizon && seq._buffer != nullptr;
}

/// Copy `horizon` rows of `Chunk<Row>::kWidth` values into the chunk held by `out`.
template <typename Row, typename RowAt>
void emplace_chunk(const openral_msgs_msg_dds__ChunkHeader_ & header, std::size_t horizon,
                   RowAt row_at, AnyChunk & out) noexcept
{
  auto & c = out.emplace<Chunk<Row>>();
  copy_header(header, c.header);
  c.horizon = horizon;
  for (std::size_t k = 0; k < horizon; ++k) {
    const double * src = row_at(k);
    if constexpr (std::is_same_v<Row, GripperPosition>) {
      c.rows[k].opening = src[0];
    } else if constexpr (std::is_same_v<Row, CartesianDelta>) {
      std::memcpy(c.rows[k].delta.data(), src, sizeof(c.rows[k].delta));
    } else if constexpr (std::is_same_v<Row, BodyTwist>) {
      std::memcpy(c.rows[k].twist.data(), src, sizeof(c.rows[k].twist));
    } else {
      std::memcpy(c.rows[k].q.data(), src, sizeof(c.rows[k].q));
    }
  }
}

/// Typed row -> pointer to its contiguous values.
const double * row_values(const JointPositions7 & r) noexcept { return r.q.data(); }
const double * row_values(const JointPositions10 & r) noexcept { return r.q.data(); }
const double * row_values(const JointPositions11 & r) noexcept { return r.q.data(); }
const double * row_values(const CartesianDelta & r) noexcept { return r.delta.data(); }
const double * row_values(const GripperPosition & r) noexcept { return &r.opening; }
const double * row_values(const BodyTwist & r) noexcept { return r.twist.data(); }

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

bool Decoder::check_header(std::uint64_t trace_id, std::uint8_t chunk_count, const char * frame_id,
                           const char * ee_name, Refusal & why) const noexcept
{
  frame_id = or_empty(frame_id);
  ee_name = or_empty(ee_name);
  if (trace_id == 0 || chunk_count < 1 || chunk_count > kMaxChunksPerTrace) {
    return fail(why, DropReason::kBadHeader);
  }
  if (bounded_length(frame_id, kMaxNameLength) > kMaxNameLength ||
      bounded_length(ee_name, kMaxNameLength) > kMaxNameLength) {
    return fail(why, DropReason::kBadHeader);
  }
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
  if (!is_known(end_effectors_, ee_name)) {
    return fail(why, DropReason::kUnknownEe);
  }
  return true;
}

bool Decoder::check_wire_header(const openral_msgs_msg_dds__ChunkHeader_ & h,
                                Refusal & why) const noexcept
{
  // A non-normalized stamp would let two different stamps alias and slip past INCONSISTENT.
  if (h.stamp.nanosec >= 1'000'000'000U) {
    return fail(why, DropReason::kBadHeader);
  }
  return check_header(h.trace_id, h.chunk_count, h.frame_id, h.ee_name, why);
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

bool Decoder::decode(const openral_msgs_msg_dds__JointPositionChunk_ & in, AnyChunk & out,
                     Refusal & why) const noexcept
{
  const std::size_t present = (in.rows7._length > 0 ? 7U : 0U) +
                              (in.rows10._length > 0 ? 10U : 0U) +
                              (in.rows11._length > 0 ? 11U : 0U);
  const bool one_width = present == 7 || present == 10 || present == 11;
  Refusal r = make_refusal(in.header.trace_id, static_cast<std::uint8_t>(Mode::kJointPosition),
                           one_width ? present : kJointExpectedWidth, present);
  if (!check_wire_header(in.header, r)) {
    return refuse(why, r, r.reason);
  }
  if (!one_width) {
    return refuse(why, r, DropReason::kWrongWidth);
  }
  const auto decode_rows = [&](const auto & seq, auto row_tag) -> bool {
    using Row = decltype(row_tag);
    if (!horizon_ok(seq)) {
      return refuse(why, r, DropReason::kBadHorizon);
    }
    const auto row_at = [&seq](std::size_t k) -> const double * { return seq._buffer[k].q; };
    if (!check_rows(Mode::kJointPosition, Chunk<Row>::kWidth, seq._length, row_at, r)) {
      return refuse(why, r, r.reason);
    }
    emplace_chunk<Row>(in.header, seq._length, row_at, out);
    return true;
  };
  if (present == 7) {
    return decode_rows(in.rows7, JointPositions7{});
  }
  if (present == 10) {
    return decode_rows(in.rows10, JointPositions10{});
  }
  return decode_rows(in.rows11, JointPositions11{});
}

bool Decoder::decode(const openral_msgs_msg_dds__CartesianDeltaChunk_ & in, AnyChunk & out,
                     Refusal & why) const noexcept
{
  Refusal r = make_refusal(in.header.trace_id, static_cast<std::uint8_t>(Mode::kCartesianDelta),
                           CartesianDeltaChunk::kWidth, CartesianDeltaChunk::kWidth);
  if (!check_wire_header(in.header, r)) {
    return refuse(why, r, r.reason);
  }
  if (!horizon_ok(in.rows)) {
    return refuse(why, r, DropReason::kBadHorizon);
  }
  const auto row_at = [&in](std::size_t k) -> const double * { return in.rows._buffer[k].delta; };
  if (!check_rows(Mode::kCartesianDelta, CartesianDeltaChunk::kWidth, in.rows._length, row_at, r)) {
    return refuse(why, r, r.reason);
  }
  emplace_chunk<CartesianDelta>(in.header, in.rows._length, row_at, out);
  return true;
}

bool Decoder::decode(const openral_msgs_msg_dds__GripperPositionChunk_ & in, AnyChunk & out,
                     Refusal & why) const noexcept
{
  Refusal r = make_refusal(in.header.trace_id, static_cast<std::uint8_t>(Mode::kGripperPosition),
                           GripperPositionChunk::kWidth, GripperPositionChunk::kWidth);
  if (!check_wire_header(in.header, r)) {
    return refuse(why, r, r.reason);
  }
  if (!horizon_ok(in.opening)) {
    return refuse(why, r, DropReason::kBadHorizon);
  }
  const auto row_at = [&in](std::size_t k) -> const double * { return &in.opening._buffer[k]; };
  if (!check_rows(Mode::kGripperPosition, GripperPositionChunk::kWidth, in.opening._length, row_at,
                  r)) {
    return refuse(why, r, r.reason);
  }
  emplace_chunk<GripperPosition>(in.header, in.opening._length, row_at, out);
  return true;
}

bool Decoder::decode(const openral_msgs_msg_dds__BodyTwistChunk_ & in, AnyChunk & out,
                     Refusal & why) const noexcept
{
  Refusal r = make_refusal(in.header.trace_id, static_cast<std::uint8_t>(Mode::kBodyTwist),
                           BodyTwistChunk::kWidth, BodyTwistChunk::kWidth);
  if (!check_wire_header(in.header, r)) {
    return refuse(why, r, r.reason);
  }
  if (!horizon_ok(in.rows)) {
    return refuse(why, r, DropReason::kBadHorizon);
  }
  const auto row_at = [&in](std::size_t k) -> const double * { return in.rows._buffer[k].twist; };
  if (!check_rows(Mode::kBodyTwist, BodyTwistChunk::kWidth, in.rows._length, row_at, r)) {
    return refuse(why, r, r.reason);
  }
  emplace_chunk<BodyTwist>(in.header, in.rows._length, row_at, out);
  return true;
}

bool Decoder::decode(const openral_msgs_msg_dds__ActionChunk_ & in, AnyChunk & out,
                     Refusal & why) const noexcept
{
  const std::size_t n = in.n_dof;
  Refusal r = make_refusal(in.header.trace_id, in.control_mode, 0, n);
  if (!check_wire_header(in.header, r)) {
    return refuse(why, r, r.reason);
  }
  // ADR-0028c per-mode width: 6 cartesian / twist, 1 gripper, 7 | 10 | 11 joints.
  bool width_ok = false;
  switch (in.control_mode) {
    case static_cast<std::uint8_t>(Mode::kJointPosition):
      width_ok = n == 7 || n == 10 || n == 11;
      r.expected_width = width_ok ? r.received_width : kJointExpectedWidth;
      break;
    case static_cast<std::uint8_t>(Mode::kCartesianDelta):
      r.expected_width = CartesianDeltaChunk::kWidth;
      width_ok = n == CartesianDeltaChunk::kWidth;
      break;
    case static_cast<std::uint8_t>(Mode::kGripperPosition):
      r.expected_width = GripperPositionChunk::kWidth;
      width_ok = n == GripperPositionChunk::kWidth;
      break;
    case static_cast<std::uint8_t>(Mode::kBodyTwist):
      r.expected_width = BodyTwistChunk::kWidth;
      width_ok = n == BodyTwistChunk::kWidth;
      break;
    default:
      return refuse(why, r, DropReason::kUnknownMode);
  }
  if (!width_ok) {
    return refuse(why, r, DropReason::kWrongWidth);
  }
  // Whole rows only: a trailing partial row is refused, never truncated or padded.
  const std::size_t len = in.data._length;
  if (len == 0 || len % n != 0 || len / n > kMaxHorizon || in.data._buffer == nullptr) {
    return refuse(why, r, DropReason::kBadHorizon);
  }
  const std::size_t horizon = len / n;
  const Mode mode = static_cast<Mode>(in.control_mode);
  const double * data = in.data._buffer;
  const auto row_at = [data, n](std::size_t k) -> const double * { return data + k * n; };
  if (!check_rows(mode, n, horizon, row_at, r)) {
    return refuse(why, r, r.reason);
  }
  switch (mode) {
    case Mode::kJointPosition:
      if (n == 7) {
        emplace_chunk<JointPositions7>(in.header, horizon, row_at, out);
      } else if (n == 10) {
        emplace_chunk<JointPositions10>(in.header, horizon, row_at, out);
      } else {
        emplace_chunk<JointPositions11>(in.header, horizon, row_at, out);
      }
      break;
    case Mode::kCartesianDelta:
      emplace_chunk<CartesianDelta>(in.header, horizon, row_at, out);
      break;
    case Mode::kGripperPosition:
      emplace_chunk<GripperPosition>(in.header, horizon, row_at, out);
      break;
    case Mode::kBodyTwist:
      emplace_chunk<BodyTwist>(in.header, horizon, row_at, out);
      break;
  }
  return true;
}

bool Decoder::validate(const AnyChunk & chunk, Refusal & why) const noexcept
{
  return std::visit(
      [&](const auto & c) -> bool {
        using C = std::decay_t<decltype(c)>;
        Refusal r = make_refusal(c.header.trace_id, static_cast<std::uint8_t>(C::kMode), C::kWidth,
                                 C::kWidth);
        if (!terminated(c.header.frame_id) || !terminated(c.header.ee_name)) {
          return refuse(why, r, DropReason::kBadHeader);
        }
        if (!check_header(c.header.trace_id, c.header.chunk_count, c.header.frame_id.text.data(),
                          c.header.ee_name.text.data(), r)) {
          return refuse(why, r, r.reason);
        }
        if (c.horizon < 1 || c.horizon > kMaxHorizon) {
          return refuse(why, r, DropReason::kBadHorizon);
        }
        const auto row_at = [&c](std::size_t k) -> const double * { return row_values(c.rows[k]); };
        if (!check_rows(C::kMode, C::kWidth, c.horizon, row_at, r)) {
          return refuse(why, r, r.reason);
        }
        return true;
      },
      chunk);
}

}  // namespace openral::hal
