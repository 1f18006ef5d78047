#include "osc_controller.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace openral::sim::detail
{

namespace
{

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat67 = Eigen::Matrix<double, 6, 7>;
using Mat76 = Eigen::Matrix<double, 7, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

/// x = A^-1 b for a symmetric positive semi-definite A: Cholesky when well conditioned
/// (pivot ratio >= 1e-4, i.e. condition <= 1e8), otherwise an eigenvalue pseudo-inverse that
/// drops eigenvalues below 1e-2 of the largest (mjctrl's pinv rcond). Tick-safe (fixed size).
template <int N>
Eigen::Matrix<double, N, 1> spd_solve(const Eigen::Matrix<double, N, N> & a,
                                      const Eigen::Matrix<double, N, 1> & b) noexcept
{
  using Mat = Eigen::Matrix<double, N, N>;
  const Eigen::LLT<Mat> llt(a);
  if (llt.info() == Eigen::Success) {
    const auto diag = llt.matrixLLT().diagonal();
    const double lo = diag.minCoeff();
    const double hi = diag.maxCoeff();
    if (lo > 0.0 && lo >= 1e-4 * hi) {
      return llt.solve(b);
    }
  }
  const Eigen::SelfAdjointEigenSolver<Mat> eig(a);
  const auto & values = eig.eigenvalues();
  const double cutoff = 1e-2 * values.cwiseAbs().maxCoeff();
  Eigen::Matrix<double, N, 1> y = eig.eigenvectors().transpose() * b;
  for (int i = 0; i < N; ++i) {
    y[i] = values[i] > cutoff ? y[i] / values[i] : 0.0;
  }
  return eig.eigenvectors() * y;
}

/// Rotation matrix of the axis-angle vector `v` (Rodrigues). Tick-safe.
Eigen::Matrix3d axis_angle_matrix(const Eigen::Vector3d & v) noexcept
{
  const double angle = v.norm();
  if (angle < 1e-12) {
    return Eigen::Matrix3d::Identity();
  }
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

}  // namespace

OscController::OscController(const mjModel * m, const ModelMap & /*map*/,
                             const hal::ControllerGains & gains,
                             const std::array<double, kArmJoints> & posture)
    : kp_(gains.kp),
      kd_(2.0 * gains.damping_ratio * std::sqrt(gains.kp)),
      kp_null_(gains.kp_null),
      kd_null_(2.0 * std::sqrt(gains.kp_null)),
      output_max_(gains.output_max),
      posture_(Eigen::Map<const Vec7>(posture.data())),
      jacp_(static_cast<std::size_t>(3 * m->nv), 0.0),
      jacr_(static_cast<std::size_t>(3 * m->nv), 0.0)
{}

void OscController::set_goal(const mjModel * /*m*/, const mjData * d, const ModelMap & map,
                             const std::array<double, 6> & delta) noexcept
{
  const Eigen::Map<const RowMat3> mount_r(d->xmat + 9 * map.mount_body);
  const Eigen::Map<const Eigen::Vector3d> mount_p(d->xpos + 3 * map.mount_body);
  const Eigen::Map<const RowMat3> ee_r(d->site_xmat + 9 * map.ee_site);
  const Eigen::Map<const Eigen::Vector3d> ee_p(d->site_xpos + 3 * map.ee_site);
  Eigen::Vector3d dp;
  Eigen::Vector3d dr;
  for (int i = 0; i < 3; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    dp[i] = std::clamp(delta[ui], -1.0, 1.0) * output_max_[ui];
    dr[i] = std::clamp(delta[ui + 3], -1.0, 1.0) * output_max_[ui + 3];
  }
  // robosuite: goal_pos = pos + dpos, goal_ori = R(axis-angle) * ori, both in the mount frame.
  goal_p_ = mount_r.transpose() * (ee_p - mount_p) + dp;
  goal_r_ = axis_angle_matrix(dr) * (mount_r.transpose() * ee_r);
}

void OscController::compute(const mjModel * m, const mjData * d, const ModelMap & map,
                            const ArmDynamics & dyn, std::array<double, kArmJoints> & tau) noexcept
{
  const Eigen::Map<const RowMat3> mount_r(d->xmat + 9 * map.mount_body);
  const Eigen::Map<const Eigen::Vector3d> mount_p(d->xpos + 3 * map.mount_body);
  const Eigen::Map<const RowMat3> ee_r(d->site_xmat + 9 * map.ee_site);
  const Eigen::Map<const Eigen::Vector3d> ee_p(d->site_xpos + 3 * map.ee_site);

  // Arm columns of the site Jacobian (world frame).
  mj_jacSite(m, d, jacp_.data(), jacr_.data(), map.ee_site);
  Mat67 jac;
  for (int k = 0; k < kArmJoints; ++k) {
    const int col = map.dof[static_cast<std::size_t>(kBaseJoints + k)];
    for (int r = 0; r < 3; ++r) {
      jac(r, k) = jacp_[static_cast<std::size_t>(r * m->nv + col)];
      jac(r + 3, k) = jacr_[static_cast<std::size_t>(r * m->nv + col)];
    }
  }

  // Errors in the world frame; the goal rides with the arm mount.
  const Eigen::Vector3d goal_p = mount_r * goal_p_ + mount_p;
  const Eigen::Matrix3d goal_r = mount_r * goal_r_;
  const Eigen::Vector3d e_p = goal_p - ee_p;
  const Eigen::Vector3d e_o =
      0.5 * (ee_r.col(0).cross(goal_r.col(0)) + ee_r.col(1).cross(goal_r.col(1)) +
             ee_r.col(2).cross(goal_r.col(2)));
  const Vec6 twist = jac * dyn.qd;
  const Eigen::Vector3d force = kp_ * e_p - kd_ * twist.head<3>();
  const Eigen::Vector3d moment = kp_ * e_o - kd_ * twist.tail<3>();

  // Task-space inertia inverse J M^-1 J^T = X^T X with X = L^-1 J^T (M = L L^T); the
  // position and orientation blocks are inverted separately (robosuite's uncoupled OSC).
  Mat76 x = jac.transpose();
  dyn.mass_llt.matrixL().solveInPlace(x);
  Mat6 lambda_inv;
  lambda_inv.noalias() = x.transpose() * x;
  Vec6 wrench;
  wrench.head<3>() = spd_solve<3>(lambda_inv.topLeftCorner<3, 3>(), force);
  wrench.tail<3>() = spd_solve<3>(lambda_inv.bottomRightCorner<3, 3>(), moment);

  // Nullspace posture: tau_0 = M a_0, N^T tau_0 = tau_0 - J^T Jbar^T tau_0 and
  // Jbar^T tau_0 = Lambda J M^-1 M a_0 = Lambda J a_0, so no extra M^-1 solve is needed.
  const Vec7 a0 = kp_null_ * (posture_ - dyn.q) - kd_null_ * dyn.qd;
  const Vec6 ja0 = jac * a0;
  wrench -= spd_solve<6>(lambda_inv, ja0);
  Vec7 out = dyn.mass * a0;
  out.noalias() += jac.transpose() * wrench;
  out += dyn.bias;
  for (int k = 0; k < kArmJoints; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    tau[uk] = std::clamp(out[k], map.torque_lo[uk], map.torque_hi[uk]);
  }
}

}  // namespace openral::sim::detail
