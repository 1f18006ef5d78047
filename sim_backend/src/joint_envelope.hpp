#ifndef OPENRAL_SIM__JOINT_ENVELOPE_HPP_
#define OPENRAL_SIM__JOINT_ENVELOPE_HPP_

/// @file
/// Joint-space saturation of an arm torque command (OSC or joint PD): a = M⁻¹(τ − bias); a
/// joint outside the JointLimiter's barrier bounds gets the nearest bound (held), the others
/// keep the controller's a within ±max_acceleration (free); both are scaled into the torque
/// limits, held first (clipping would hand the excess to every joint through M's coupling);
/// τ = M a + bias. When no bound is active τ is returned unchanged.

#include <array>

#include "arm_dynamics.hpp"
#include "model_map.hpp"
#include "openral_sim/joint_limiter.hpp"

namespace openral::sim::detail
{

/// Saturate `tau` [N·m] in place for one substep of `dt` [s]. Requires `dyn.update` this
/// substep. `bound_always`: hold every joint to ±max_acceleration even when no barrier is
/// active (the joint PD: its reference may reverse anywhere; the OSC is left exactly as it is
/// away from the bounds, so its tracking does not change). @return true if any bound was
/// active. Tick-safe (fixed-size Eigen only).
bool saturate_in_joint_space(const ArmDynamics & dyn, const JointLimiter & limiter, double dt,
                             const ModelMap & map, std::array<double, kArmJoints> & tau,
                             bool bound_always) noexcept;

}  // namespace openral::sim::detail

#endif  // OPENRAL_SIM__JOINT_ENVELOPE_HPP_
