#include "openral_sim/digital_twin.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "openral_hal/config_error.hpp"
#include "openral_msgs/joints.hpp"

namespace openral::sim
{

namespace
{
constexpr std::size_t kBaseX = joints::kBaseFirst;
constexpr std::size_t kBaseY = joints::kBaseFirst + 1;
constexpr std::size_t kBaseYaw = joints::kBaseFirst + 2;
constexpr std::size_t kArmFirst = joints::kArmFirst;
constexpr std::size_t kArmCount = joints::kArmCount;
constexpr std::size_t kGripper = joints::kGripperFirst;

/// @return `period_ns`; @throws hal::ConfigError unless > 0. Not tick-safe (setup).
std::int64_t checked_period(std::int64_t period_ns)
{
  if (period_ns <= 0) {
    throw hal::ConfigError("digital twin: tick period must be > 0 ns, got " +
                           std::to_string(period_ns));
  }
  return period_ns;
}
}  // namespace

DigitalTwin::DigitalTwin(const hal::RobotDescription & description, const std::string & layout_name,
                         std::int64_t period_ns, const std::array<double, kJointCount> & initial)
    : packer_(description.layout(layout_name)),
      period_ns_(checked_period(period_ns)),
      period_s_(static_cast<double>(period_ns) * 1e-9),
      limiter_(description),
      initial_(initial),
      q_(initial)
{}

bool DigitalTwin::reset(const InitialState & state) noexcept
{
  q_ = initial_;
  for (std::size_t i = kBaseX; i <= kBaseYaw; ++i) {
    q_[i] = state.base_pose[i];
  }
  for (std::size_t k = 0; k < kArmCount; ++k) {
    q_[kArmFirst + k] = state.arm[k];
  }
  gripper_target_ = q_[kGripper];
  qd_ = {};
  last_cartesian_delta_ = {};
  twist_ = {};
  return true;
}

StepResult DigitalTwin::step(const EnvAction & action) noexcept
{
  const std::array<double, kJointCount> before = q_;
  hal::UnpackedAction u;
  const bool accepted = packer_.unpack(action, u);
  bool base_set = false;
  if (accepted) {
    last_cartesian_delta_ = u.cartesian.delta;  // observed, never actuated
    twist_ = {u.base_twist.twist[0], u.base_twist.twist[1], u.base_twist.twist[5]};
    if (u.has_gripper) {
      gripper_target_ = u.gripper_opening;
    }
    if (action.joints.arm && !action.joints.hold_arm) {  // a hold leaves the arm where it is
      for (std::size_t i = kArmFirst; i < kArmFirst + kArmCount; ++i) {
        q_[i] = limiter_.step_toward(i, q_[i], action.joints.q[i], period_s_);
      }
    }
    if (action.joints.base) {
      for (std::size_t i = kBaseX; i <= kBaseYaw; ++i) {
        q_[i] = limiter_.step_toward(i, q_[i], action.joints.q[i], period_s_);
      }
      base_set = true;
    }
  }
  // The gripper travels toward its held target at its velocity limit, like the fingers.
  q_[kGripper] = limiter_.step_toward(kGripper, q_[kGripper], gripper_target_, period_s_);
  if (!base_set) {
    // Constant base-frame twist over T: exact planar motion (arc), then rotate into the world.
    // Rotated into the world, a twist inside the command limits can exceed a slide's own
    // velocity limit (vx = vy = 1 at 45°): scale the linear part down together.
    const double cy = std::cos(q_[kBaseYaw]);
    const double sy = std::sin(q_[kBaseYaw]);
    const double over =
        std::max({1.0, std::abs(cy * twist_[0] - sy * twist_[1]) / limiter_.velocity_cap(kBaseX),
                  std::abs(sy * twist_[0] + cy * twist_[1]) / limiter_.velocity_cap(kBaseY)});
    const double vx = twist_[0] / over;
    const double vy = twist_[1] / over;
    const double wz =
        std::clamp(twist_[2], -limiter_.velocity_cap(kBaseYaw), limiter_.velocity_cap(kBaseYaw));
    const double theta = wz * period_s_;
    double dx = vx * period_s_;
    double dy = vy * period_s_;
    if (std::abs(theta) > 1e-12) {
      const double s = std::sin(theta);
      const double c = std::cos(theta);
      dx = (vx * s + vy * (c - 1.0)) / wz;
      dy = (vx * (1.0 - c) + vy * s) / wz;
    }
    const double yaw = q_[kBaseYaw];
    q_[kBaseX] += std::cos(yaw) * dx - std::sin(yaw) * dy;
    q_[kBaseY] += std::sin(yaw) * dx + std::cos(yaw) * dy;
    q_[kBaseYaw] += theta;
  }
  for (std::size_t i = 0; i < kJointCount; ++i) {
    qd_[i] = (q_[i] - before[i]) / period_s_;
  }
  ++ticks_;
  time_ns_ += period_ns_;
  return accepted ? StepResult::kOk : StepResult::kRejectedAction;
}

void DigitalTwin::snapshot(Snapshot & out) const noexcept
{
  out = Snapshot{};
  out.sim_time_ns = time_ns_;
  out.ticks = ticks_;
  out.physics_steps = ticks_;
  out.position = q_;
  out.velocity = qd_;
  out.base_pose = {q_[kBaseX], q_[kBaseY], q_[kBaseYaw]};
  out.gripper_opening = q_[kGripper];
  out.last_cartesian_delta = last_cartesian_delta_;
}

}  // namespace openral::sim
