#ifndef OPENRAL_HAL__COMMANDS_HPP_
#define OPENRAL_HAL__COMMANDS_HPP_

/// @file
/// Typed per-mode commands: one row type per control surface, fixed-size arrays, units in the
/// docs. A chunk is a header plus up to kMaxHorizon rows; row k is meant for tick k.

#include <array>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <variant>

#include "openral_msgs/action_chunk_constants.hpp"
#include "openral_msgs/chunk_header_constants.hpp"

namespace openral::hal
{

/// The chunk limits are ChunkHeader.msg's constants (idl/openral_msgs/msg/).
namespace chunk_limits = openral_msgs::msg::ChunkHeader_Constants;
inline constexpr std::size_t kMaxHorizon = chunk_limits::MAX_HORIZON;
inline constexpr std::size_t kMaxChunksPerTrace = chunk_limits::MAX_CHUNK_COUNT;

namespace action_chunk = openral_msgs::msg::ActionChunk_Constants;
inline constexpr std::size_t kModeCount = std::size(action_chunk::kAll);
/// Control surfaces; the values are ActionChunk.msg's constants.
enum class Mode : std::uint8_t
{
  kJointPosition = action_chunk::JOINT_POSITION,
  kCartesianDelta = action_chunk::CARTESIAN_DELTA,
  kGripperPosition = action_chunk::GRIPPER_POSITION,
  kBodyTwist = action_chunk::BODY_TWIST,
};
static_assert(kModeCount == 4 && static_cast<std::size_t>(Mode::kBodyTwist) == kModeCount,
              "mode_index() and the typed chunks need the modes 1..4 of ActionChunk.msg");
static_assert(kMaxChunksPerTrace == kModeCount, "a trace holds at most one chunk per mode");
/// Bounded names so a chunk stays a plain fixed-size struct that can cross a wait-free queue.
inline constexpr std::size_t kMaxNameLength = chunk_limits::MAX_NAME_LENGTH;

/// @return stable upper-case name, e.g. "CARTESIAN_DELTA". Tick-safe.
const char * mode_name(Mode mode) noexcept;
/// @return 0..3 index of a mode. Tick-safe.
constexpr std::size_t mode_index(Mode mode) noexcept { return static_cast<std::size_t>(mode) - 1; }

/// Arm joint targets: panda_joint1..7 [rad].
struct JointPositions7
{
  std::array<double, 7> q{};
};
/// Base + arm targets: base_x [m], base_y [m], base_yaw [rad], panda_joint1..7 [rad].
struct JointPositions10
{
  std::array<double, 10> q{};
};
/// Base + arm + gripper targets: JointPositions10 followed by panda_gripper opening [m].
struct JointPositions11
{
  std::array<double, 11> q{};
};
/// OSC_POSE delta (dx, dy, dz, ax, ay, az), normalized to [-1, 1]; scaled by the controller's
/// output limits (default 0.05 m, 0.5 rad per tick) in the arm-mount frame.
struct CartesianDelta
{
  std::array<double, 6> delta{};
};
/// Gripper opening (distance between the fingers) [m], 0 = closed.
struct GripperPosition
{
  double opening{0.0};
};
/// Base twist (vx, vy, vz [m/s], wx, wy, wz [rad/s]) in the base frame. A planar base only
/// executes vx, vy, wz; the others must be zero.
struct BodyTwist
{
  std::array<double, 6> twist{};
};

/// Maps a row type to its mode and wire width (libfranka's motion_generator_traits idea).
template <typename Row>
struct CommandTraits;
template <>
struct CommandTraits<JointPositions7>
{
  static constexpr Mode kMode = Mode::kJointPosition;
  static constexpr std::size_t kWidth = 7;
};
template <>
struct CommandTraits<JointPositions10>
{
  static constexpr Mode kMode = Mode::kJointPosition;
  static constexpr std::size_t kWidth = 10;
};
template <>
struct CommandTraits<JointPositions11>
{
  static constexpr Mode kMode = Mode::kJointPosition;
  static constexpr std::size_t kWidth = 11;
};
template <>
struct CommandTraits<CartesianDelta>
{
  static constexpr Mode kMode = Mode::kCartesianDelta;
  static constexpr std::size_t kWidth = 6;
};
template <>
struct CommandTraits<GripperPosition>
{
  static constexpr Mode kMode = Mode::kGripperPosition;
  static constexpr std::size_t kWidth = 1;
};
template <>
struct CommandTraits<BodyTwist>
{
  static constexpr Mode kMode = Mode::kBodyTwist;
  static constexpr std::size_t kWidth = 6;
};

/// Fixed-capacity, always NUL-terminated name (frame_id, ee_name).
struct Name
{
  std::array<char, kMaxNameLength + 1> text{};
};

/// What every chunk of one trace shares.
struct ChunkHeader
{
  std::uint64_t trace_id{0};
  std::uint8_t chunk_count{1};  ///< typed chunks in this trace, 1..4
  std::int64_t stamp_ns{0};     ///< producer stamp, builtin_interfaces/Time as nanoseconds
  Name frame_id;
  Name ee_name;
};

/// A typed chunk: header plus `horizon` valid rows (1..kMaxHorizon).
template <typename Row>
struct Chunk
{
  using RowType = Row;
  static constexpr Mode kMode = CommandTraits<Row>::kMode;
  static constexpr std::size_t kWidth = CommandTraits<Row>::kWidth;

  ChunkHeader header;
  std::size_t horizon{0};
  std::array<Row, kMaxHorizon> rows{};
};

using JointPositionChunk7 = Chunk<JointPositions7>;
using JointPositionChunk10 = Chunk<JointPositions10>;
using JointPositionChunk11 = Chunk<JointPositions11>;
using CartesianDeltaChunk = Chunk<CartesianDelta>;
using GripperPositionChunk = Chunk<GripperPosition>;
using BodyTwistChunk = Chunk<BodyTwist>;

/// Any decoded, validated chunk. Plain data, no heap: safe to copy through a wait-free queue.
using AnyChunk = std::variant<JointPositionChunk7, JointPositionChunk10, JointPositionChunk11,
                              CartesianDeltaChunk, GripperPositionChunk, BodyTwistChunk>;

/// @return the mode of whichever chunk `chunk` holds. Tick-safe.
Mode chunk_mode(const AnyChunk & chunk) noexcept;
/// @return the header of whichever chunk `chunk` holds. Tick-safe.
const ChunkHeader & chunk_header(const AnyChunk & chunk) noexcept;
/// @return the wire width of one row. Tick-safe.
std::size_t chunk_width(const AnyChunk & chunk) noexcept;

}  // namespace openral::hal

#endif  // OPENRAL_HAL__COMMANDS_HPP_
