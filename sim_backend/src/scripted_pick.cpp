#include "openral_sim/scripted_pick.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "openral_sim/ros_mujoco_state.hpp"

namespace openral::sim
{

namespace
{

/// A ROS quaternion (x, y, z, w) as Eigen's, whose constructor takes MuJoCo's order. Tick-safe.
Eigen::Quaterniond to_quat(const std::array<double, 4> & xyzw) noexcept
{
  const std::array<double, 4> q = wxyz_from_xyzw(xyzw);
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

/// Tick-safe.
Eigen::Vector3d to_vec(const std::array<double, 3> & v) noexcept { return {v[0], v[1], v[2]}; }

/// Handle centre in the world from the object pose. Tick-safe.
Eigen::Vector3d handle_position(const Snapshot & s, const PickScriptParams & p) noexcept
{
  return to_vec(s.object_position) + to_quat(s.object_orientation) * to_vec(p.handle_offset);
}

}  // namespace

ScriptedPick::ScriptedPick(const PickScriptParams & params) noexcept : p_(params) {}

void ScriptedPick::enter(PickPhase phase) noexcept
{
  phase_ = phase;
  phase_ticks_ = 0;
}

hal::TickCommand ScriptedPick::next(const Snapshot & s) noexcept
{
  hal::TickCommand cmd;
  cmd.gripper_commanded = true;
  cmd.gripper_opening = p_.open_width;
  if (!have_orientation_) {
    hold_orientation_ = s.ee_orientation;
    have_orientation_ = true;
  }
  if (phase_ == PickPhase::kDone || phase_ == PickPhase::kFailed) {
    cmd.gripper_opening = phase_ == PickPhase::kDone ? p_.closed_width : p_.open_width;
    return cmd;
  }
  if (++phase_ticks_ > p_.phase_timeout) {
    enter(PickPhase::kFailed);
    return cmd;
  }

  const double yaw = s.base_pose[2];
  const Eigen::Vector3d handle = handle_position(s, p_);
  const Eigen::Vector3d ee = to_vec(s.ee_position);
  Eigen::Vector3d target = ee;  // kDrive: no EE motion, orientation held

  switch (phase_) {
    case PickPhase::kDrive: {
      const double ahead = std::cos(yaw) * (handle.x() - s.base_pose[0]) +
                           std::sin(yaw) * (handle.y() - s.base_pose[1]);
      const double err = ahead - p_.reach;
      cmd.base_twist.twist[0] = std::clamp(p_.k_base * err, 0.0, p_.v_base);
      if (std::abs(err) < p_.base_tol) {
        cmd.base_twist.twist[0] = 0.0;
        enter(PickPhase::kAlign);
      }
      break;
    }
    case PickPhase::kAlign:
      target = handle + Eigen::Vector3d(0.0, 0.0, p_.hover);
      if ((target - ee).norm() < p_.align_tol) {
        enter(PickPhase::kDescend);
        grasp_ = {handle.x(), handle.y(), handle.z() + p_.grasp_dz};
      }
      break;
    case PickPhase::kDescend:
      target = to_vec(grasp_);
      if ((target - ee).norm() < p_.descend_tol) {
        enter(PickPhase::kClose);
      }
      break;
    case PickPhase::kClose:
      target = to_vec(grasp_);
      cmd.gripper_opening = p_.closed_width;
      if (phase_ticks_ >= p_.close_ticks) {
        enter(PickPhase::kLift);
        lift_target_ = {grasp_[0], grasp_[1], grasp_[2] + p_.lift};
      }
      break;
    case PickPhase::kLift:
      target = to_vec(lift_target_);
      cmd.gripper_opening = p_.closed_width;
      if ((target - ee).norm() < p_.lift_tol) {
        enter(PickPhase::kHold);
      }
      break;
    case PickPhase::kHold:
      target = to_vec(lift_target_);
      cmd.gripper_opening = p_.closed_width;
      if (phase_ticks_ >= p_.hold_ticks) {
        enter(PickPhase::kDone);
      }
      break;
    case PickPhase::kDone:
    case PickPhase::kFailed:
      break;
  }

  // World errors -> arm-mount (base-yaw) frame -> normalized OSC delta.
  const Eigen::Matrix3d base_r =
      Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d e_pos = base_r.transpose() * (target - ee);
  const Eigen::AngleAxisd e_rot_aa(to_quat(hold_orientation_) *
                                   to_quat(s.ee_orientation).conjugate());
  Eigen::Vector3d e_rot = e_rot_aa.angle() * e_rot_aa.axis();
  if (e_rot_aa.angle() > M_PI) {
    e_rot = (e_rot_aa.angle() - 2.0 * M_PI) * e_rot_aa.axis();
  }
  e_rot = base_r.transpose() * e_rot;
  for (int i = 0; i < 3; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    cmd.cartesian.delta[ui] = std::clamp(p_.k_pos * e_pos[i] / 0.05, -p_.max_delta, p_.max_delta);
    cmd.cartesian.delta[ui + 3] =
        std::clamp(p_.k_rot * e_rot[i] / 0.5, -p_.max_delta, p_.max_delta);
  }
  return cmd;
}

}  // namespace openral::sim
