#ifndef OPENRAL_BINDINGS__ROBOSUITE_OBSERVATION_HPP_
#define OPENRAL_BINDINGS__ROBOSUITE_OBSERVATION_HPP_

/// @file
/// One tick's state as robosuite 1.5 PandaOmron's observation vectors (the keys and conventions of
/// openral_client.observation.state_observation, its reference in Python): computed here so that
/// an env step builds its observation without a Python object per field. The same float
/// operations in the same order as the Python reference, compiled without fused multiply-adds.

#include <array>

namespace openral::bindings
{

/// Quaternions are (x, y, z, w); positions [m], angles [rad], velocities [m/s], [rad/s].
struct RobosuiteObservation
{
  std::array<double, 7> joint_pos{}, joint_pos_cos{}, joint_pos_sin{}, joint_vel{};
  std::array<double, 3> eef_pos{};
  std::array<double, 4> eef_quat{};
  std::array<double, 2> gripper_qpos{}, gripper_qvel{};  ///< finger 1, mirrored finger 2
  std::array<double, 3> base_pos{};                      ///< z = 0: the base on the floor
  std::array<double, 4> base_quat{};                     ///< yaw only
  std::array<double, 3> base_to_eef_pos{};
  std::array<double, 4> base_to_eef_quat{};
  bool has_object{false};
  std::array<double, 3> obj_pos{};
  std::array<double, 4> obj_quat{};
  std::array<double, 3> obj_to_eef_pos{};   ///< the object in the EE frame
  std::array<double, 4> obj_to_eef_quat{};  ///< w >= 0
};

/// From the wire-order state (11: base_x, base_y, base_yaw, panda_joint1..7, panda_gripper),
/// the EE pose and the optional object pose (x y z qx qy qz qw, world frame). Allocation-free.
RobosuiteObservation robosuite_observation(const std::array<double, 11> & position,
                                           const std::array<double, 11> & velocity,
                                           const std::array<double, 7> & ee,
                                           const std::array<double, 7> * obj) noexcept;

}  // namespace openral::bindings

#endif  // OPENRAL_BINDINGS__ROBOSUITE_OBSERVATION_HPP_
