#include "robosuite_observation.hpp"

#include <cmath>

namespace openral::bindings
{
namespace
{

using Quat = std::array<double, 4>;
using Vec3 = std::array<double, 3>;

Quat unit(double x, double y, double z, double w) noexcept
{
  const double n = std::sqrt(x * x + y * y + z * z + w * w);
  if (!(n > 0.0)) return {0.0, 0.0, 0.0, 1.0};
  return {x / n, y / n, z / n, w / n};
}

/// The world pose (p, q) in the frame (fp, fq): R_f^T (p - p_f) and conj(q_f) q, w >= 0.
void pose_in(const Vec3 & fp, const Quat & fq, const Vec3 & p, const Quat & q, Vec3 & rel,
             Quat & rel_q) noexcept
{
  const auto [fx, fy, fz, fw] = unit(fq[0], fq[1], fq[2], fq[3]);
  const auto [x, y, z, w] = unit(q[0], q[1], q[2], q[3]);
  const double dx = p[0] - fp[0], dy = p[1] - fp[1], dz = p[2] - fp[2];
  const double r00 = 1 - 2 * (fy * fy + fz * fz), r01 = 2 * (fx * fy - fz * fw),
               r02 = 2 * (fx * fz + fy * fw);
  const double r10 = 2 * (fx * fy + fz * fw), r11 = 1 - 2 * (fx * fx + fz * fz),
               r12 = 2 * (fy * fz - fx * fw);
  const double r20 = 2 * (fx * fz - fy * fw), r21 = 2 * (fy * fz + fx * fw),
               r22 = 1 - 2 * (fx * fx + fy * fy);
  rel = {r00 * dx + r10 * dy + r20 * dz, r01 * dx + r11 * dy + r21 * dz,
         r02 * dx + r12 * dy + r22 * dz};
  const double qx = fw * x - fx * w - fy * z + fz * y;
  const double qy = fw * y + fx * z - fy * w - fz * x;
  const double qz = fw * z - fx * y + fy * x - fz * w;
  const double qw = fw * w + fx * x + fy * y + fz * z;
  const double s = qw < 0 ? -1.0 : 1.0;
  const double n = s / std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
  rel_q = {qx * n, qy * n, qz * n, qw * n};
}

}  // namespace

RobosuiteObservation robosuite_observation(const std::array<double, 11> & position,
                                           const std::array<double, 11> & velocity,
                                           const std::array<double, 7> & ee,
                                           const std::array<double, 7> * obj) noexcept
{
  RobosuiteObservation o;
  for (std::size_t i = 0; i < 7; ++i) {
    const double q = position[3 + i];
    o.joint_pos[i] = q;
    o.joint_pos_cos[i] = std::cos(q);
    o.joint_pos_sin[i] = std::sin(q);
    o.joint_vel[i] = velocity[3 + i];
  }
  const double opening = position[10], opening_vel = velocity[10];
  o.gripper_qpos = {opening / 2.0, -opening / 2.0};
  o.gripper_qvel = {opening_vel / 2.0, -opening_vel / 2.0};
  o.eef_pos = {ee[0], ee[1], ee[2]};
  o.eef_quat = {ee[3], ee[4], ee[5], ee[6]};
  const double yaw = position[2];
  o.base_pos = {position[0], position[1], 0.0};
  o.base_quat = {0.0, 0.0, std::sin(yaw / 2.0), std::cos(yaw / 2.0)};
  pose_in(o.base_pos, o.base_quat, o.eef_pos, o.eef_quat, o.base_to_eef_pos, o.base_to_eef_quat);
  if (obj != nullptr) {
    const std::array<double, 7> & b = *obj;
    o.has_object = true;
    o.obj_pos = {b[0], b[1], b[2]};
    o.obj_quat = {b[3], b[4], b[5], b[6]};
    pose_in(o.eef_pos, o.eef_quat, o.obj_pos, o.obj_quat, o.obj_to_eef_pos, o.obj_to_eef_quat);
  }
  return o;
}

}  // namespace openral::bindings
