#ifndef OPENRAL_SIM__ARM_DYNAMICS_HPP_
#define OPENRAL_SIM__ARM_DYNAMICS_HPP_

/// @file
/// The arm's joint-space quantities for one substep, read from what mj_step1 already computed
/// (qM, qfrc_bias): no second forward pass, no dense nv x nv copy.

#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "model_map.hpp"

namespace openral::sim::detail
{

using Vec7 = Eigen::Matrix<double, 7, 1>;
using Mat7 = Eigen::Matrix<double, 7, 7>;

struct ArmDynamics
{
  Vec7 q{Vec7::Zero()};     ///< arm joint positions [rad]
  Vec7 qd{Vec7::Zero()};    ///< arm joint velocities [rad/s]
  Vec7 bias{Vec7::Zero()};  ///< qfrc_bias (gravity + Coriolis) [N·m]
  Mat7 mass{Mat7::Identity()};  ///< the arm block of the joint-space inertia (with armature)
  Eigen::LLT<Mat7> mass_llt{7};  ///< its Cholesky factor
  /// M(arm, base): the base dofs (x, y, yaw) are the arm's ancestors.
  Eigen::Matrix<double, 7, 3> base_coupling{Eigen::Matrix<double, 7, 3>::Zero()};
  Eigen::Matrix3d base_mass{Eigen::Matrix3d::Identity()};  ///< M(base, base)
  Eigen::Vector3d base_bias{Eigen::Vector3d::Zero()};     ///< qfrc_bias of the base dofs

  /// Gather the arm block of d->qM (sparse, ancestor rows) and factor it. Requires mj_step1 (or
  /// mj_forward) to have run on `d`. Tick-safe: fixed-size Eigen, no allocation.
  void update(const mjModel * m, const mjData * d, const ModelMap & map) noexcept;

  /// Make `mass` and `bias` those of the arm on a base driven by the known generalized forces
  /// `f_base` (its velocity servos' output this substep): from [M_bb M_ba; M_ab M_aa] [a_b; a]
  /// = [f_b − c_b; τ − c_a], a = M_eff⁻¹ (τ − bias) with M_eff = M_aa − M_ab M_bb⁻¹ M_ba and
  /// bias = c_a + M_ab M_bb⁻¹ (f_b − c_b). Why: with the arm block alone, a base turning or
  /// recoiling from the arm's own torque moved joint1 (base-relative) past the joint-space
  /// saturation, to 1.07x its velocity limit; every arm controller then works in the same,
  /// coupled model. Requires update() this substep; refactors mass_llt. Tick-safe.
  void couple_base(const Eigen::Vector3d & f_base) noexcept;
};

/// The generalized force joint actuator `a` (fixed gain, affine bias: motor, position,
/// velocity) applies in the coming mj_step2 for its current ctrl: gear · clamp(gain · ctrl +
/// b0 + b1 · length + b2 · velocity, forcerange), as mj_fwdActuation will compute it. Requires
/// mj_step1 this substep. Tick-safe.
double actuator_force(const mjModel * m, const mjData * d, int a) noexcept;

}  // namespace openral::sim::detail

#endif  // OPENRAL_SIM__ARM_DYNAMICS_HPP_
