#ifndef OPENRAL_SIM__BASE_SERVO_HPP_
#define OPENRAL_SIM__BASE_SERVO_HPP_

/// @file
/// Planar base: body twist (base frame) or pose target -> world-frame velocity commands for the
/// x slide, y slide and yaw hinge velocity actuators.

#include <array>

namespace openral::sim::detail
{

struct BaseLimits
{
  double max_linear{1.0};   ///< |vx|, |vy| [m/s]
  double max_angular{1.5};  ///< |wz| [rad/s]
};

/// Rotate a base-frame twist (vx, vy, wz) into world slide velocities, clamped to `limits`
/// (the linear part keeps its direction). Tick-safe.
std::array<double, 3> base_twist_to_world(double yaw, const std::array<double, 3> & twist,
                                          const BaseLimits & limits) noexcept;

/// Proportional pose servo: world velocity = kp (target - pose), clamped as above. Tick-safe.
std::array<double, 3> base_pose_servo(const std::array<double, 3> & pose,
                                      const std::array<double, 3> & target, double kp,
                                      const BaseLimits & limits) noexcept;

}  // namespace openral::sim::detail

#endif  // OPENRAL_SIM__BASE_SERVO_HPP_
