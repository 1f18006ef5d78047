#ifndef OPENRAL_HAL__DECODER_HPP_
#define OPENRAL_HAL__DECODER_HPP_

/// @file
/// Wire sample (idlc-generated C struct) -> validated typed chunk, or a typed refusal.
/// The per-mode topics carry fixed-size rows, so a wrong width cannot be expressed there; the
/// legacy flat ActionChunk_ is reshaped by the ADR-0028c rules (6 cartesian / twist,
/// 1 gripper, 7 | 10 | 11 joints) and refused on mismatch, never silently reshaped.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "openral_hal/commands.hpp"
#include "openral_hal/drop_reason.hpp"
#include "openral_hal/robot_description.hpp"
#include "openral_msgs/msg/ActionChunk.h"
#include "openral_msgs/msg/BodyTwistChunk.h"
#include "openral_msgs/msg/CartesianDeltaChunk.h"
#include "openral_msgs/msg/GripperPositionChunk.h"
#include "openral_msgs/msg/JointPositionChunk.h"

namespace openral::hal
{

class Decoder
{
public:
  /// Copy the limits and accepted names out of `description`. Not tick-safe (setup).
  explicit Decoder(const RobotDescription & description);

  /// Decode one per-mode sample. @return true and fill `out`, or false and fill `why`.
  /// Every decode_* and validate() is noexcept and allocation-free (safe on any thread).
  [[nodiscard]] bool decode(
    const openral_msgs_msg_dds__JointPositionChunk_ & in, AnyChunk & out, Refusal & why) const noexcept;
  [[nodiscard]] bool decode(
    const openral_msgs_msg_dds__CartesianDeltaChunk_ & in, AnyChunk & out, Refusal & why) const noexcept;
  [[nodiscard]] bool decode(
    const openral_msgs_msg_dds__GripperPositionChunk_ & in, AnyChunk & out, Refusal & why) const noexcept;
  [[nodiscard]] bool decode(
    const openral_msgs_msg_dds__BodyTwistChunk_ & in, AnyChunk & out, Refusal & why) const noexcept;
  /// Legacy flat chunk: control_mode + n_dof + data (horizon * n_dof values, row-major).
  [[nodiscard]] bool decode(
    const openral_msgs_msg_dds__ActionChunk_ & in, AnyChunk & out, Refusal & why) const noexcept;

  /// Check an already-typed chunk (header, horizon, finiteness, ranges, names, planarity).
  /// Used by every decode path and by chunks built in Python. Tick-safe.
  [[nodiscard]] bool validate(const AnyChunk & chunk, Refusal & why) const noexcept;

private:
  std::array<double, kJointCount> lower_{};
  std::array<double, kJointCount> upper_{};
  double max_linear_speed_{1.0};
  double max_angular_speed_{1.5};
  double max_cartesian_delta_{1.0};
  std::vector<std::string> frames_;  // read-only after construction
  std::vector<std::string> end_effectors_;
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__DECODER_HPP_
