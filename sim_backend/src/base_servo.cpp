#include "base_servo.hpp"

#include <algorithm>
#include <cmath>

namespace openral::sim::detail
{

namespace
{
/// Scale (vx, vy) down together so neither exceeds the limit; clamp wz.
std::array<double, 3> clamp_world(double vx, double vy, double wz,
                                  const BaseLimits & limits) noexcept
{
  const double speed = std::max(std::abs(vx), std::abs(vy));
  if (speed > limits.max_linear) {
    const double s = limits.max_linear / speed;
    vx *= s;
    vy *= s;
  }
  return {vx, vy, std::clamp(wz, -limits.max_angular, limits.max_angular)};
}
}  // namespace

std::array<double, 3> base_twist_to_world(double yaw, const std::array<double, 3> & twist,
                                          const BaseLimits & limits) noexcept
{
  // Clamp in the base frame (where the limits are declared), then rotate into the world.
  const std::array<double, 3> b = clamp_world(twist[0], twist[1], twist[2], limits);
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  return {c * b[0] - s * b[1], s * b[0] + c * b[1], b[2]};
}

std::array<double, 3> base_pose_servo(const std::array<double, 3> & pose,
                                      const std::array<double, 3> & target, double kp,
                                      const BaseLimits & limits) noexcept
{
  return clamp_world(kp * (target[0] - pose[0]), kp * (target[1] - pose[1]),
                     kp * (target[2] - pose[2]), limits);
}

}  // namespace openral::sim::detail
