#include "arm_dynamics.hpp"

#include <algorithm>

namespace openral::sim::detail
{

void ArmDynamics::update(const mjModel * m, const mjData * d, const ModelMap & map,
                         const Eigen::Vector3d & f_base) noexcept
{
  // Which base dof (0..2) `j` is, or -1.
  const auto base_index = [&map](int j) {
    for (int b = 0; b < kBaseJoints; ++b) {
      if (j == map.dof[static_cast<std::size_t>(b)]) return b;
    }
    return -1;
  };
  for (int k = 0; k < kArmJoints; ++k) {
    const auto w = static_cast<std::size_t>(kBaseJoints + k);
    q[k] = d->qpos[map.qpos[w]];
    qd[k] = d->qvel[map.dof[w]];
    bias[k] = d->qfrc_bias[map.dof[w]];
  }
  // qM row i holds M(i, j) for j = i, parent(i), parent(parent(i)), ... starting at dof_Madr[i];
  // the base dofs (x, y, yaw) are the arm's ancestors.
  Eigen::Matrix<double, 7, 3> base_coupling = Eigen::Matrix<double, 7, 3>::Zero();  // M(arm, base)
  for (int k = 0; k < kArmJoints; ++k) {
    const int i = map.dof[static_cast<std::size_t>(kBaseJoints + k)];
    int adr = m->dof_Madr[i];
    for (int j = i; j >= 0; j = m->dof_parentid[j], ++adr) {
      const int kk = map.arm_index_of_dof[static_cast<std::size_t>(j)];
      if (kk >= 0) {
        mass(k, kk) = d->qM[adr];
        mass(kk, k) = d->qM[adr];
      }
      if (const int b = base_index(j); b >= 0) {
        base_coupling(k, b) = d->qM[adr];
      }
    }
  }
  // The base block, from the base dofs' own ancestor rows (x -> y -> yaw in any order).
  Eigen::Matrix3d base_mass = Eigen::Matrix3d::Identity();  // M(base, base)
  Eigen::Vector3d base_bias;                                // qfrc_bias of the base dofs
  for (int b = 0; b < kBaseJoints; ++b) {
    const int i = map.dof[static_cast<std::size_t>(b)];
    base_bias[b] = d->qfrc_bias[i];
    int adr = m->dof_Madr[i];
    for (int j = i; j >= 0; j = m->dof_parentid[j], ++adr) {
      if (const int c = base_index(j); c >= 0) {
        base_mass(b, c) = d->qM[adr];
        base_mass(c, b) = d->qM[adr];
      }
    }
  }
  const Eigen::LLT<Eigen::Matrix3d> base_llt(base_mass);
  const Eigen::Matrix<double, 3, 7> k = base_llt.solve(base_coupling.transpose());  // M_bb⁻¹ M_ba
  mass.noalias() -= base_coupling * k;
  bias.noalias() += k.transpose() * (f_base - base_bias);
  mass_llt.compute(mass);
}

double actuator_force(const mjModel * m, const mjData * d, int a) noexcept
{
  double ctrl = d->ctrl[a];
  if (m->actuator_ctrllimited[a]) {
    ctrl = std::clamp(ctrl, m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1]);
  }
  const mjtNum * bias = m->actuator_biasprm + a * mjNBIAS;
  double force = m->actuator_gainprm[a * mjNGAIN] * ctrl + bias[0] +
                 bias[1] * d->actuator_length[a] + bias[2] * d->actuator_velocity[a];
  if (m->actuator_forcelimited[a]) {
    force = std::clamp(force, m->actuator_forcerange[2 * a], m->actuator_forcerange[2 * a + 1]);
  }
  return m->actuator_gear[6 * a] * force;
}

}  // namespace openral::sim::detail
