#include "joint_envelope.hpp"

#include <algorithm>

namespace openral::sim::detail
{

namespace
{

/// Largest s in [0, 1] with lo <= base + s delta <= hi in every component (1 if none binds,
/// 0 if base itself is outside). Tick-safe.
double feasible_scale(const Vec7 & base, const Vec7 & delta, const ModelMap & map) noexcept
{
  double s = 1.0;
  for (int k = 0; k < kArmJoints; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    if (delta[k] > 0.0) {
      s = std::min(s, (map.torque_hi[uk] - base[k]) / delta[k]);
    } else if (delta[k] < 0.0) {
      s = std::min(s, (map.torque_lo[uk] - base[k]) / delta[k]);
    }
  }
  return std::clamp(s, 0.0, 1.0);
}

}  // namespace

bool saturate_in_joint_space(const ArmDynamics & dyn, const JointLimiter & limiter, double dt,
                             const ModelMap & map, std::array<double, kArmJoints> & tau,
                             bool bound_always) noexcept
{
  const Eigen::Map<const Vec7> t(tau.data());
  const Vec7 a = dyn.mass_llt.solve(t - dyn.bias);
  const double a_max = limiter.max_acceleration();
  Vec7 held = Vec7::Zero();  // accelerations of the joints at a barrier bound
  Vec7 free = Vec7::Zero();  // the controller's accelerations of the others, within ±a_max
  bool active = false;
  for (int k = 0; k < kArmJoints; ++k) {
    const auto [lo, hi] = limiter.acceleration_bounds(static_cast<std::size_t>(kBaseJoints + k),
                                                      dyn.q[k], dyn.qd[k], dt);
    if (a[k] < lo || a[k] > hi) {
      held[k] = std::clamp(a[k], lo, hi);
      active = true;
    } else {
      free[k] = bound_always ? std::clamp(a[k], -a_max, a_max) : a[k];
      active = active || free[k] != a[k];
    }
  }
  if (!active) {
    return false;  // away from every bound the controller's torque stands, unchanged
  }
  free = free.cwiseMax(-a_max).cwiseMin(a_max);
  // Clipping a torque would hand the difference back to every joint through M's coupling, so
  // the accelerations are scaled into the torque limits instead, the held (barrier) part first:
  // tau = bias + s_h M held + s_f M free, both affine, so each scale is closed form.
  const Vec7 m_held = dyn.mass * held;
  const Vec7 m_free = dyn.mass * free;
  const double s_held = feasible_scale(dyn.bias, m_held, map);
  const Vec7 base = dyn.bias + s_held * m_held;
  const Vec7 out = base + feasible_scale(base, m_free, map) * m_free;
  for (int k = 0; k < kArmJoints; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    tau[uk] = std::clamp(out[k], map.torque_lo[uk], map.torque_hi[uk]);
  }
  return true;
}

}  // namespace openral::sim::detail
