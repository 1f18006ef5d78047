#ifndef OPENRAL_HAL__TICK_COMMAND_HPP_
#define OPENRAL_HAL__TICK_COMMAND_HPP_

/// @file
/// One tick's merged command (accumulator output, packer input) and the env action the packer
/// produces (backend input). Plain fixed-size data.

#include <array>
#include <cstddef>
#include <cstdint>

#include "openral_hal/commands.hpp"
#include "openral_hal/robot_description.hpp"

namespace openral::hal
{

/// Joint-space targets in wire order. Each flag says which part of `q` owns its surface this
/// tick; an unflagged part is driven by the velocity / OSC slots of the env action instead.
struct JointTarget
{
  bool arm{false};   ///< q[3..9] valid [rad]: the arm servos in joint space instead of OSC
  bool base{false};  ///< q[0..2] valid [m, m, rad]: the base servos to a pose instead of a twist
  /// Watchdog hold: the arm holds where it is. The backend latches the MEASURED arm position
  /// on the first tick of a hold and servos to it (not to the last target, which a trajectory
  /// may have left far ahead of the arm); overrides `arm` and the OSC slots.
  bool hold_arm{false};
  std::array<double, kJointCount> q{};
};

/// What the accumulator resolved for one tick, after hold / zero rules.
struct TickCommand
{
  std::uint64_t trace_id{0};      ///< trace whose rows drive this tick, 0 = none
  CartesianDelta cartesian;       ///< zero = hold pose
  BodyTwist base_twist;           ///< zero = stop (cmd_vel lands here while it overrides)
  bool gripper_commanded{false};  ///< false: the layout default applies
  double gripper_opening{0.0};    ///< [m], held from the last gripper row
  JointTarget joints;
  bool watchdog_tripped{false};
};

inline constexpr std::size_t kMaxEnvSlots = 64;

/// The env action vector (layout-defined slots) plus joint targets, which no env layout in
/// robosuite's OSC composite has slots for and so travel beside it.
struct EnvAction
{
  std::size_t size{0};
  std::array<double, kMaxEnvSlots> values{};
  JointTarget joints;
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__TICK_COMMAND_HPP_
