#include "arm_dynamics.hpp"

namespace openral::sim::detail
{

void ArmDynamics::update(const mjModel * m, const mjData * d, const ModelMap & map) noexcept
{
  for (int k = 0; k < kArmJoints; ++k) {
    const auto w = static_cast<std::size_t>(kBaseJoints + k);
    q[k] = d->qpos[map.qpos[w]];
    qd[k] = d->qvel[map.dof[w]];
    bias[k] = d->qfrc_bias[map.dof[w]];
  }
  // qM row i holds M(i, j) for j = i, parent(i), parent(parent(i)), ... starting at dof_Madr[i].
  for (int k = 0; k < kArmJoints; ++k) {
    const int i = map.dof[static_cast<std::size_t>(kBaseJoints + k)];
    int adr = m->dof_Madr[i];
    for (int j = i; j >= 0; j = m->dof_parentid[j], ++adr) {
      const int kk = map.arm_index_of_dof[static_cast<std::size_t>(j)];
      if (kk >= 0) {
        mass(k, kk) = d->qM[adr];
        mass(kk, k) = d->qM[adr];
      }
    }
  }
  mass_llt.compute(mass);
}

}  // namespace openral::sim::detail
