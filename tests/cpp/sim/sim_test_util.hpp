#ifndef OPENRAL_TESTS__SIM_TEST_UTIL_HPP_
#define OPENRAL_TESTS__SIM_TEST_UTIL_HPP_

// Shared fixtures for the simulation backend tests: the shipped robot description, and a
// TickCommand -> EnvAction helper that goes through the real packer (so the backends are
// exercised exactly as the tick loop drives them).

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "openral_hal/packer.hpp"
#include "openral_hal/robot_description.hpp"
#include "openral_hal/tick_command.hpp"
#include "openral_sim/backend.hpp"

namespace openral::sim::testing
{

inline constexpr std::int64_t k20Hz = 50'000'000;  // [ns]
inline constexpr std::int64_t k500Hz = 2'000'000;  // [ns]

inline hal::RobotDescription description()
{
  return hal::RobotDescription::load(std::string(OPENRAL_SOURCE_DIR) +
                                     "/config/panda_mobile/robot.yaml");
}

/// Packs typed commands for one layout.
class ActionMaker
{
public:
  explicit ActionMaker(const hal::RobotDescription & d, const std::string & layout = "")
      : packer_(d.layout(layout))
  {}
  hal::EnvAction operator()(const hal::TickCommand & cmd) const
  {
    hal::EnvAction a;
    packer_.pack(cmd, a);
    return a;
  }
  hal::EnvAction idle() const { return (*this)(hal::TickCommand{}); }
  hal::EnvAction delta(const std::array<double, 6> & d) const
  {
    hal::TickCommand c;
    c.cartesian.delta = d;
    return (*this)(c);
  }
  hal::EnvAction twist(double vx, double vy, double wz) const
  {
    hal::TickCommand c;
    c.base_twist.twist = {vx, vy, 0.0, 0.0, 0.0, wz};
    return (*this)(c);
  }
  hal::EnvAction gripper(double opening) const
  {
    hal::TickCommand c;
    c.gripper_commanded = true;
    c.gripper_opening = opening;
    return (*this)(c);
  }

private:
  hal::Packer packer_;
};

/// A JOINT_POSITION command to `q` (wire order) as wide as a chunk of `width` values: 7 the arm,
/// 10 the base too, 11 the gripper too (its value travels in the gripper slot).
inline hal::TickCommand joint_targets(const std::array<double, hal::kJointCount> & q, int width = 7)
{
  hal::TickCommand c;
  c.joints.arm = true;
  c.joints.base = width >= 10;
  c.joints.q = q;
  if (width == 11) {
    c.gripper_commanded = true;
    c.gripper_opening = q[10];
  }
  return c;
}

inline Snapshot snap(const Backend & b)
{
  Snapshot s;
  b.snapshot(s);
  return s;
}

/// Steps `n` times with the same action; @return false if any step was not kOk.
inline bool run(Backend & b, const hal::EnvAction & a, int n)
{
  bool ok = true;
  for (int i = 0; i < n; ++i) {
    ok = (b.step(a) == StepResult::kOk) && ok;
  }
  return ok;
}

inline bool all_finite(const Snapshot & s)
{
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    if (!std::isfinite(s.position[i]) || !std::isfinite(s.velocity[i]) ||
        !std::isfinite(s.effort[i])) {
      return false;
    }
  }
  for (double v : s.ee_position) {
    if (!std::isfinite(v)) {
      return false;
    }
  }
  return true;
}

/// Rotation vector of q_b * q_a^-1 (quaternions x, y, z, w), world frame [rad].
inline std::array<double, 3> rotation_between(const std::array<double, 4> & a,
                                              const std::array<double, 4> & b)
{
  // r = b * conj(a)
  const double ax = -a[0], ay = -a[1], az = -a[2], aw = a[3];
  const double bx = b[0], by = b[1], bz = b[2], bw = b[3];
  double w = bw * aw - bx * ax - by * ay - bz * az;
  double x = bw * ax + bx * aw + by * az - bz * ay;
  double y = bw * ay - bx * az + by * aw + bz * ax;
  double z = bw * az + bx * ay - by * ax + bz * aw;
  if (w < 0) {
    w = -w, x = -x, y = -y, z = -z;
  }
  const double s = std::sqrt(x * x + y * y + z * z);
  if (s < 1e-12) {
    return {0.0, 0.0, 0.0};
  }
  const double angle = 2.0 * std::atan2(s, w);
  return {angle * x / s, angle * y / s, angle * z / s};
}

}  // namespace openral::sim::testing

#endif  // OPENRAL_TESTS__SIM_TEST_UTIL_HPP_
