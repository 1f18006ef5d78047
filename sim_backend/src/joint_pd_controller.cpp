#include "joint_pd_controller.hpp"

#include <algorithm>

namespace openral::sim::detail
{

void joint_pd_torques(const ArmDynamics & dyn, const std::array<double, kArmJoints> & target,
                      const JointPdGains & gains, const ModelMap & map,
                      std::array<double, kArmJoints> & tau) noexcept
{
  const Eigen::Map<const Vec7> q_star(target.data());
  const Vec7 out = dyn.mass * (gains.kp * (q_star - dyn.q) - gains.kd * dyn.qd) + dyn.bias;
  for (int k = 0; k < kArmJoints; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    tau[uk] = std::clamp(out[k], map.torque_lo[uk], map.torque_hi[uk]);
  }
}

}  // namespace openral::sim::detail
