#ifndef OPENRAL_SIM__DIGITAL_TWIN_HPP_
#define OPENRAL_SIM__DIGITAL_TWIN_HPP_

/// @file
/// Digital twin (ADR-0028c `PandaMobileHAL` semantics), no physics:
/// - joint targets move qpos toward them: `joints.arm` -> q[3..9], `joints.base` -> q[0..2],
///   each joint at most its velocity limit (× JointLimiter's velocity_scale) per tick and kept
///   inside its range (arm joints with the limiter's margin): the twin holds the same joint
///   envelope as the physics, so a jump of a target is a ramp, not a teleport;
/// - `joints.hold_arm` (watchdog) leaves the arm where it is;
/// - the gripper slot sets the opening target q[10] travels to, at its velocity limit;
/// - a cartesian delta is recorded as `last_cartesian_delta` and does not move the arm
///   (the twin carries no kinematic chain);
/// - a body twist (base frame) integrates the base pose over one period (exact SE(2) motion
///   under a constant twist), unless `joints.base` sets the pose this tick.
/// The snapshot's end-effector pose stays identity at the origin and `has_object` is false.

#include <array>
#include <cstdint>
#include <string>

#include "openral_hal/packer.hpp"
#include "openral_sim/backend.hpp"
#include "openral_sim/joint_limiter.hpp"

namespace openral::sim
{

/// Initial twin state: base at the origin, arm in Franka's ready pose, hand open.
inline constexpr std::array<double, kJointCount> kTwinHomePosition{0.0,
                                                                   0.0,
                                                                   0.0,
                                                                   0.0,
                                                                   -0.785398163397448,
                                                                   0.0,
                                                                   -2.356194490192345,
                                                                   0.0,
                                                                   1.570796326794897,
                                                                   0.785398163397448,
                                                                   0.08};

class DigitalTwin final : public Backend
{
public:
  /// @param layout_name  env action layout ("" = the description's default)
  /// @param period_ns    tick period (> 0)
  /// @param initial      initial qpos in wire order
  /// @throws hal::ConfigError for an unknown layout or a non-positive period.
  /// @note Not tick-safe (setup).
  DigitalTwin(const hal::RobotDescription & description, const std::string & layout_name,
              std::int64_t period_ns,
              const std::array<double, kJointCount> & initial = kTwinHomePosition);

  /// Apply the ADR rules above. Wrong size / non-finite -> kRejectedAction: nothing is written,
  /// the previous base twist keeps integrating, time advances.
  /// @note Tick-safe: no allocation, no exceptions.
  [[nodiscard]] StepResult step(const EnvAction & action) noexcept override;
  /// @return true. @note Tick-safe.
  bool can_reset() const noexcept override { return true; }
  /// The initial qpos of construction with the base pose and arm joints from `state` (the twin
  /// has no object), at rest, gripper target and twist as at construction. Sim time and the tick
  /// count carry on. @return true. @note Tick-safe.
  [[nodiscard]] bool reset(const InitialState & state) noexcept override;
  /// @note Tick-safe.
  void snapshot(Snapshot & out) const noexcept override;
  /// @note Tick-safe.
  std::int64_t period_ns() const noexcept override { return period_ns_; }
  /// @return "twin". @note Tick-safe.
  const char * name() const noexcept override { return "twin"; }

private:
  hal::Packer packer_;
  std::int64_t period_ns_;
  double period_s_;
  JointLimiter limiter_;
  std::array<double, kJointCount> initial_{};
  std::array<double, kJointCount> q_{};
  double gripper_target_{q_[kJointCount - 1]};
  std::array<double, kJointCount> qd_{};
  std::array<double, 6> last_cartesian_delta_{};
  std::array<double, 3> twist_{};  ///< vx, vy, wz held from the last accepted action
  std::int64_t time_ns_{0};
  std::uint64_t ticks_{0};
};

}  // namespace openral::sim

#endif  // OPENRAL_SIM__DIGITAL_TWIN_HPP_
