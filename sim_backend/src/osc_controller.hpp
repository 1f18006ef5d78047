#ifndef OPENRAL_SIM__OSC_CONTROLLER_HPP_
#define OPENRAL_SIM__OSC_CONTROLLER_HPP_

/// @file
/// OSC_POSE as robosuite 1.5 defines it (controllers/parts/arm/osc.py), for the arm's 7 joints:
///   goal  = current EE pose (+) clip(delta, -1, 1) * output_max, expressed in the arm-mount
///           frame, set once per tick and held over its substeps (so it follows the base);
///   e_p   = goal_p - p,  e_o = 1/2 sum_i r_i x r_goal_i  (robosuite orientation_error);
///   F     = kp e_p - kd v,  M_o = kp e_o - kd w,  kd = 2 zeta sqrt(kp);
///   Lambda_p = (J_p M^-1 J_p^T)^-1,  Lambda_o = (J_o M^-1 J_o^T)^-1  (uncoupled);
///   tau   = J^T [Lambda_p F; Lambda_o M_o]
///         + N^T M (kp_null (q_home - q) - kd_null qd),  N^T = I - J^T Jbar^T,
///           Jbar = M^-1 J^T Lambda,  Lambda = (J M^-1 J^T)^-1
///         + qfrc_bias,  clipped to the actuator torque limits.
/// Task-space inertias are applied by Cholesky solves (never formed explicitly); a near-
/// singular one (condition > 1e8) falls back to a pseudo-inverse that drops eigenvalues below
/// 1e-2 of the largest (as mjctrl does). The nullspace term uses M^-1 tau_0 = a_0, so the only
/// factorizations per substep are the 7x7 arm inertia and the 3x3 / 3x3 / 6x6 task inertias.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <vector>

#include "arm_dynamics.hpp"
#include "model_map.hpp"
#include "openral_hal/robot_description.hpp"

namespace openral::sim::detail
{

class OscController
{
public:
  /// @param posture  nullspace target (the reset posture) [rad]
  /// Allocates the Jacobian scratch (2 x 3 x nv). Not tick-safe (setup).
  OscController(const mjModel * m, const ModelMap & map, const hal::ControllerGains & gains,
                const std::array<double, kArmJoints> & posture);

  /// Goal = current EE pose moved by `delta` (normalized, clipped to [-1, 1]) in the arm-mount
  /// frame. Call once per tick after mj_step1. Tick-safe.
  void set_goal(const mjModel * m, const mjData * d, const ModelMap & map,
                const std::array<double, 6> & delta) noexcept;

  /// Arm torques for the current substep into `tau` (7). Requires mj_step1 and `dyn.update`.
  /// Tick-safe: fixed-size Eigen and the preallocated Jacobian buffers only.
  void compute(const mjModel * m, const mjData * d, const ModelMap & map, const ArmDynamics & dyn,
               std::array<double, kArmJoints> & tau) noexcept;

  /// The held goal in the arm-mount frame (tests / diagnostics). Tick-safe.
  const Eigen::Vector3d & goal_position_mount() const noexcept { return goal_p_; }

private:
  double kp_;
  double kd_;
  double kp_null_;
  double kd_null_;
  std::array<double, 6> output_max_;
  Vec7 posture_;
  Eigen::Vector3d goal_p_{Eigen::Vector3d::Zero()};      ///< arm-mount frame
  Eigen::Matrix3d goal_r_{Eigen::Matrix3d::Identity()};  ///< arm-mount frame
  std::vector<double> jacp_;                             ///< 3 x nv, allocated once
  std::vector<double> jacr_;
};

}  // namespace openral::sim::detail

#endif  // OPENRAL_SIM__OSC_CONTROLLER_HPP_
