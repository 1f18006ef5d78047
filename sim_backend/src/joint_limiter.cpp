#include "openral_sim/joint_limiter.hpp"

#include <algorithm>
#include <cmath>

#include "openral_hal/config_error.hpp"

namespace openral::sim
{

namespace
{
constexpr std::size_t kFirstArm = 3;
constexpr std::size_t kLastArm = 9;
}  // namespace

JointLimiter::JointLimiter(const hal::RobotDescription & description,
                           const JointLimiterParams & params)
    : p_(params)
{
  if (description.joints.size() != hal::kJointCount) {
    throw hal::ConfigError("joint limiter: expected " + std::to_string(hal::kJointCount) +
                           " joints");
  }
  for (std::size_t i = 0; i < hal::kJointCount; ++i) {
    const hal::JointSpec & j = description.joints[i];
    const double margin = i >= kFirstArm && i <= kLastArm ? p_.arm_margin : 0.0;
    if (!(j.upper - j.lower > 2.0 * margin)) {
      throw hal::ConfigError("robot description: field 'joints[" + std::to_string(i) +
                             "]': range narrower than twice the " + "joint-limit margin " +
                             std::to_string(margin));
    }
    lower_[i] = j.lower + margin;
    upper_[i] = j.upper - margin;
    velocity_[i] = j.velocity;
  }
}

double JointLimiter::clamp(std::size_t i, double q) const noexcept
{
  return std::clamp(q, lower_[i], upper_[i]);
}

double JointLimiter::step_toward(std::size_t i, double last, double desired,
                                 double dt) const noexcept
{
  const double max_step = p_.velocity_scale * velocity_[i] * dt;
  return clamp(i, last + std::clamp(clamp(i, desired) - last, -max_step, max_step));
}

double JointLimiter::ramp_base(double last, double desired, double dt) const noexcept
{
  const double step = p_.base_acceleration * dt;
  return last + std::clamp(desired - last, -step, step);
}

double JointLimiter::ceiling(std::size_t i, double d) const noexcept
{
  if (d <= 0.0) {
    return p_.barrier_gain * d;
  }
  const double v = p_.velocity_scale * velocity_[i];
  return std::min({v, std::sqrt(2.0 * p_.brake_acceleration * d), p_.barrier_gain * d});
}

std::pair<double, double> JointLimiter::acceleration_bounds(std::size_t i, double q, double qd,
                                                            double dt) const noexcept
{
  const double v_hi = ceiling(i, upper_[i] - q);
  const double v_lo = -ceiling(i, q - lower_[i]);
  // Both bounds cross only if the range were narrower than the margins (refused at setup).
  return {(std::min(v_lo, v_hi) - qd) / dt, (std::max(v_lo, v_hi) - qd) / dt};
}

}  // namespace openral::sim
