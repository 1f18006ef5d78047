#ifndef OPENRAL_SIM__SUBSTEP_PLAN_HPP_
#define OPENRAL_SIM__SUBSTEP_PLAN_HPP_

/// @file
/// How one tick of period T is cut into MuJoCo substeps when T is not a whole number of the
/// model's timestep dt: n = ceil(T / dt) substeps of T / n each, so a substep is never longer
/// (never less stable) than the model's own, and n substeps sum to T.

#include <cstdint>

namespace openral::sim::detail
{

struct SubstepPlan
{
  int count{1};                  ///< substeps per tick
  double substep_s{0.0};         ///< each substep's length [s]: T / count, at most the model's
  double model_timestep_s{0.0};  ///< the model's own timestep dt [s]
};

/// The plan for a tick of `period_ns` on a model of `timestep_s`. A period within 1 ns per
/// substep of a whole multiple of dt keeps dt itself (20 Hz on a 2 ms model: 25 x 2 ms).
/// @throws hal::ConfigError unless both are positive and finite. Not tick-safe (setup).
SubstepPlan plan_substeps(std::int64_t period_ns, double timestep_s);

}  // namespace openral::sim::detail

#endif  // OPENRAL_SIM__SUBSTEP_PLAN_HPP_
