#ifndef OPENRAL_SIM__ROS_MUJOCO_STATE_HPP_
#define OPENRAL_SIM__ROS_MUJOCO_STATE_HPP_

/// @file
/// The one mapping between the robot's state as the ROS messages carry it and MuJoCo's qpos:
/// each wire joint but the gripper (base x, y, yaw, panda_joint1..7) is one qpos, the gripper
/// opening is shared equally by two finger slides, and the object's pose is its free joint. ROS
/// orders a quaternion x, y, z, w; MuJoCo (and Eigen's constructor) w, x, y, z. The MuJoCo
/// backend (snapshot and reset), the scripted pick and panda_mobile_render go through it.
/// Every function is noexcept and allocation-free (tick-safe).

#include <array>
#include <cstddef>

#include "openral_hal/robot_description.hpp"

namespace openral::sim
{

/// A ROS quaternion (x, y, z, w) in MuJoCo's order (w, x, y, z).
constexpr std::array<double, 4> wxyz_from_xyzw(const std::array<double, 4> & xyzw) noexcept
{
  return {xyzw[3], xyzw[0], xyzw[1], xyzw[2]};
}

/// A MuJoCo quaternion (w, x, y, z; 4 values at `wxyz`) in ROS order (x, y, z, w).
constexpr std::array<double, 4> xyzw_from_wxyz(const double * wxyz) noexcept
{
  return {wxyz[1], wxyz[2], wxyz[3], wxyz[0]};
}

/// Where the wire's state lives in one model's qpos, resolved by name once at load.
struct QposLayout
{
  /// qpos address of wire joint i, every wire joint but the gripper (docs/design.md §4 order).
  std::array<int, hal::kJointCount - 1> qpos{};
  std::array<int, 2> finger_qpos{};  ///< the two finger slides, each half the opening
  int object_qpos{-1};  ///< the object's free joint (x, y, z, qw, qx, qy, qz); -1 = no object
};

/// Base pose (x [m], y [m], yaw [rad]) and panda_joint1..7 [rad] into `qpos`.
inline void write_base_and_arm(const QposLayout & layout, const std::array<double, 3> & base_pose,
                               const std::array<double, 7> & arm, double * qpos) noexcept
{
  static_assert(hal::kJointCount - 1 == 3 + 7,
                "the wire's body joints: base x, y, yaw and 7 arm joints");
  for (std::size_t i = 0; i < base_pose.size(); ++i) {
    qpos[layout.qpos[i]] = base_pose[i];
  }
  for (std::size_t k = 0; k < arm.size(); ++k) {
    qpos[layout.qpos[base_pose.size() + k]] = arm[k];
  }
}

/// The gripper opening [m] into the two finger slides.
inline void write_gripper(const QposLayout & layout, double opening, double * qpos) noexcept
{
  for (const int finger : layout.finger_qpos) {
    qpos[finger] = 0.5 * opening;
  }
}

/// @return the gripper opening [m], the sum of the two finger slides.
inline double read_gripper(const QposLayout & layout, const double * qpos) noexcept
{
  return qpos[layout.finger_qpos[0]] + qpos[layout.finger_qpos[1]];
}

/// An object pose in ROS order (x, y, z, qx, qy, qz, qw) onto the object's free joint; nothing
/// for a model without an object.
inline void write_object_pose(const QposLayout & layout, const std::array<double, 7> & pose,
                              double * qpos) noexcept
{
  if (layout.object_qpos < 0) {
    return;
  }
  double * q = qpos + layout.object_qpos;
  const std::array<double, 4> wxyz = wxyz_from_xyzw({pose[3], pose[4], pose[5], pose[6]});
  for (std::size_t i = 0; i < 3; ++i) {
    q[i] = pose[i];
  }
  for (std::size_t i = 0; i < 4; ++i) {
    q[3 + i] = wxyz[i];
  }
}

/// The object's position [m] and orientation (ROS order). @return false (nothing written) for a
/// model without an object.
inline bool read_object_pose(const QposLayout & layout, const double * qpos,
                             std::array<double, 3> & position,
                             std::array<double, 4> & orientation) noexcept
{
  if (layout.object_qpos < 0) {
    return false;
  }
  const double * q = qpos + layout.object_qpos;
  position = {q[0], q[1], q[2]};
  orientation = xyzw_from_wxyz(q + 3);
  return true;
}

}  // namespace openral::sim

#endif  // OPENRAL_SIM__ROS_MUJOCO_STATE_HPP_
