#include "substep_plan.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "openral_hal/config_error.hpp"

namespace openral::sim::detail
{

SubstepPlan plan_substeps(std::int64_t period_ns, double timestep_s)
{
  if (period_ns <= 0) {
    throw hal::ConfigError("tick period: expected > 0 ns, got " + std::to_string(period_ns));
  }
  if (!(timestep_s > 0.0) || !std::isfinite(timestep_s)) {
    throw hal::ConfigError("MuJoCo model option timestep: expected a positive time [s], got " +
                           std::to_string(timestep_s));
  }
  const double period_s = static_cast<double>(period_ns) * 1e-9;
  const double ratio = period_s / timestep_s;
  const double whole = std::round(ratio);
  // Within a nanosecond per tick of a whole multiple: the model's timestep, bit for bit, so the
  // rates that always ran (20, 100, 500 Hz on 2 ms) keep exactly their physics.
  if (whole >= 1.0 && std::abs(period_s - whole * timestep_s) < 1e-9) {
    return {static_cast<int>(whole), timestep_s, timestep_s};
  }
  const int count = std::max(1, static_cast<int>(std::ceil(ratio)));
  return {count, period_s / count, timestep_s};
}

}  // namespace openral::sim::detail
