#ifndef OPENRAL_SIM__MODEL_MAP_HPP_
#define OPENRAL_SIM__MODEL_MAP_HPP_

/// @file
/// Robot description names -> MuJoCo indices (qpos / dof addresses, actuators, sites), resolved
/// once at load so the tick never looks up a name.

#include <mujoco/mujoco.h>

#include <array>
#include <filesystem>
#include <tuple>
#include <vector>

#include "openral_hal/robot_description.hpp"
#include "openral_sim/mujoco_backend.hpp"
#include "openral_sim/ros_mujoco_state.hpp"

namespace openral::sim::detail
{

inline constexpr int kBaseJoints = static_cast<int>(joints::kBaseCount);
inline constexpr int kArmJoints = static_cast<int>(joints::kArmCount);
inline constexpr int kBodyJoints =
    kBaseJoints + kArmJoints;  ///< wire joints 0..9 (not the gripper)

static_assert(kBodyJoints == std::tuple_size_v<decltype(QposLayout::qpos)>);

/// The qpos of the wire's state (QposLayout) and everything else the controllers address.
struct ModelMap : QposLayout
{
  std::array<int, kBodyJoints> dof{};       ///< dof address of wire joint i
  std::array<int, kBodyJoints> actuator{};  ///< the one actuator driving wire joint i
  std::array<int, 2> finger_dof{};
  std::array<int, 2> finger_actuator{};
  std::array<double, 2> finger_ctrl_lo{};
  std::array<double, 2> finger_ctrl_hi{};
  std::array<double, kArmJoints>
      torque_lo{};  ///< arm torque limits [N·m] (ctrlrange ∩ description)
  std::array<double, kArmJoints> torque_hi{};
  std::vector<int> arm_index_of_dof;  ///< nv entries: 0..6 for arm dofs, -1 otherwise (read-only)
  int ee_site{-1};
  int mount_body{-1};
  int home_key{-1};
};

/// Resolve every name. @throws hal::ConfigError naming `path` and the missing / malformed item.
/// Not tick-safe (setup).
ModelMap resolve_model(const mjModel * m, const hal::RobotDescription & description,
                       const MujocoOptions & options, const std::filesystem::path & path);

}  // namespace openral::sim::detail

#endif  // OPENRAL_SIM__MODEL_MAP_HPP_
