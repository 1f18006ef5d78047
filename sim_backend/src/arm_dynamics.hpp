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

  /// Gather the arm block of d->qM (sparse, ancestor rows) and factor it. Requires mj_step1 (or
  /// mj_forward) to have run on `d`. Tick-safe: fixed-size Eigen, no allocation.
  void update(const mjModel * m, const mjData * d, const ModelMap & map) noexcept;
};

}  // namespace openral::sim::detail

#endif  // OPENRAL_SIM__ARM_DYNAMICS_HPP_
