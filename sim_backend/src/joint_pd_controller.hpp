#ifndef OPENRAL_SIM__JOINT_PD_CONTROLLER_HPP_
#define OPENRAL_SIM__JOINT_PD_CONTROLLER_HPP_

/// @file
/// JOINT_POSITION for the arm: inertia-weighted joint PD with bias compensation,
///   tau = M (kp (q* - q) - kd qd) + qfrc_bias,  kd = 2 zeta sqrt(kp),
/// clipped to the torque limits (robosuite's JOINT_POSITION law).

#include <array>

#include "arm_dynamics.hpp"
#include "model_map.hpp"

namespace openral::sim::detail
{

struct JointPdGains
{
  double kp{100.0};  ///< [1/s²]
  double kd{20.0};   ///< [1/s]
};

/// Arm torques toward `target` [rad] into `tau`. Requires `dyn.update` this substep. Tick-safe.
void joint_pd_torques(const ArmDynamics & dyn, const std::array<double, kArmJoints> & target,
                      const JointPdGains & gains, const ModelMap & map,
                      std::array<double, kArmJoints> & tau) noexcept;

}  // namespace openral::sim::detail

#endif  // OPENRAL_SIM__JOINT_PD_CONTROLLER_HPP_
