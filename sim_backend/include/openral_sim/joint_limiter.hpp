#ifndef OPENRAL_SIM__JOINT_LIMITER_HPP_
#define OPENRAL_SIM__JOINT_LIMITER_HPP_

/// @file
/// The joint envelope both backends enforce: the robot description's position limits (minus a
/// margin) and velocity limits, for every wire joint. Plain arithmetic, no MuJoCo.
///
/// Two tools, anchored on libfranka (franka/rate_limiting.h, command_saturation.cpp):
/// - step_toward(): a joint target moves toward the commanded one by at most
///   velocity * dt per control sample, after clamping into [lower + margin, upper - margin]
///   (libfranka's limitRate for joint positions, velocity term only).
/// - acceleration_bounds(): the joint accelerations that keep the next sample's velocity inside
///   a ceiling that is the velocity limit far from the position limits and shrinks toward them
///   (min of sqrt(2 a_brake d) and k d, d = distance to limit - margin), so a torque controller
///   (OSC, joint PD) can be saturated in joint space: τ = M clamp(M⁻¹(τ_ctrl − bias)) + bias.
///   That is a velocity-and-position barrier: a joint approaching its limit is braked, a joint
///   beyond the margin is pulled back at k d, and no joint is ever commanded faster than the
///   limit. Joints not at their bound keep the controller's acceleration, so tracking away from
///   the limits is unchanged.

#include <array>
#include <cstddef>
#include <utility>

#include "openral_hal/robot_description.hpp"

namespace openral::sim
{

struct JointLimiterParams
{
  double arm_margin{0.02};         ///< [rad] kept clear of each arm joint's position limits
  double velocity_scale{0.9};      ///< commanded velocity ceiling as a fraction of the limit
  double brake_acceleration{5.0};  ///< [rad/s²] deceleration the barrier plans with
  double barrier_gain{20.0};       ///< [1/s] k: velocity ceiling = k d close to the limit
  /// [rad/s²] |a| bound on the joints the barrier leaves free once one is at a bound, and on
  /// every joint under the joint PD (libfranka's kMaxJointAcceleration is 7.5..20 for the real
  /// arm), see joint_envelope.hpp.
  double max_acceleration{15.0};
  /// [m/s², rad/s²] ramp of the base velocity commands: a stiff velocity servo stepping to a
  /// new twist would shake the arm through the base-arm inertia the arm controllers ignore.
  double base_acceleration{5.0};
};

class JointLimiter
{
public:
  /// From the description's joints (wire order, kJointCount of them): arm joints (3..9) get
  /// `arm_margin`, base and gripper none (the gripper must close onto an object at 0).
  /// Not tick-safe (setup).
  JointLimiter(const hal::RobotDescription & description, const JointLimiterParams & params = {});

  /// Position `q` clamped into joint `i`'s range minus margin. Tick-safe.
  double clamp(std::size_t i, double q) const noexcept;

  /// One control sample of length `dt` [s] from `last` toward `desired` (clamped first), at
  /// most velocity * velocity_scale * dt away from `last`. Tick-safe.
  double step_toward(std::size_t i, double last, double desired, double dt) const noexcept;

  /// [lo, hi] accelerations [rad/s²] for joint `i` at position `q`, velocity `qd` that keep
  /// the velocity after the next integration step `dt` (Euler: qd' = qd + a dt) under its
  /// ceiling. lo <= hi always. Tick-safe.
  std::pair<double, double> acceleration_bounds(std::size_t i, double q, double qd,
                                                double dt) const noexcept;

  /// Velocity limit of joint `i` [rad/s] or [m/s]. Tick-safe.
  double velocity(std::size_t i) const noexcept { return velocity_[i]; }
  /// The velocity ceiling commands are held to: velocity_scale × the limit. Tick-safe.
  double velocity_cap(std::size_t i) const noexcept { return p_.velocity_scale * velocity_[i]; }
  /// Base velocity command `last` ramped toward `desired` for one sample of `dt` [s]. Tick-safe.
  double ramp_base(double last, double desired, double dt) const noexcept;
  /// See JointLimiterParams::max_acceleration. Tick-safe.
  double max_acceleration() const noexcept { return p_.max_acceleration; }

private:
  /// Largest speed toward a limit `d` away (d < 0: already past it, negative = pull back).
  double ceiling(std::size_t i, double d) const noexcept;

  JointLimiterParams p_;
  std::array<double, hal::kJointCount> lower_{};  ///< with margin
  std::array<double, hal::kJointCount> upper_{};  ///< with margin
  std::array<double, hal::kJointCount> velocity_{};
};

}  // namespace openral::sim

#endif  // OPENRAL_SIM__JOINT_LIMITER_HPP_
