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
  Mat7 mass{
      Mat7::Identity()};  ///< the arm's joint-space inertia on the driven base (with armature)
  Eigen::LLT<Mat7> mass_llt{7};  ///< its Cholesky factor

  /// Gather the arm's and the base's blocks of d->qM (sparse, ancestor rows) and qfrc_bias, and
  /// make `mass` and `bias` those of the arm on a base driven by the known generalized forces
  /// `f_base` (its velocity servos' output this substep), then factor `mass`. From
  /// [M_bb M_ba; M_ab M_aa] [a_b; a] = [f_b − c_b; τ − c_a]: a = M_eff⁻¹ (τ − bias) with
  /// M_eff = M_aa − M_ab M_bb⁻¹ M_ba and bias = c_a + M_ab M_bb⁻¹ (f_b − c_b). Why: with the arm
  /// block alone, a base turning or recoiling from the arm's own torque moved joint1
  /// (base-relative) past the joint-space saturation, to 1.07x its velocity limit; every arm
  /// controller works in this one coupled model. Requires mj_step1 (or mj_forward) on `d`.
  /// Tick-safe: fixed-size Eigen, no allocation.
  void update(const mjModel * m, const mjData * d, const ModelMap & map,
              const Eigen::Vector3d & f_base) noexcept;
};

/// The generalized force joint actuator `a` (fixed gain, affine bias: motor, position,
/// velocity) applies in the coming mj_step2 for its current ctrl: gear · clamp(gain · ctrl +
/// b0 + b1 · length + b2 · velocity, forcerange), as mj_fwdActuation will compute it. Requires
/// mj_step1 this substep. Tick-safe.
double actuator_force(const mjModel * m, const mjData * d, int a) noexcept;

}  // namespace openral::sim::detail

#endif  // OPENRAL_SIM__ARM_DYNAMICS_HPP_
