#ifndef OPENRAL_HAL__NODE__BACKEND_FACTORY_HPP_
#define OPENRAL_HAL__NODE__BACKEND_FACTORY_HPP_

#include <cstdint>
#include <memory>
#include <string>

#include "openral_hal/robot_description.hpp"
#include "openral_sim/backend.hpp"

namespace openral::hal
{

/// Build the named backend ("mujoco" | "twin"). @throws ConfigError. Not tick-safe.
std::unique_ptr<sim::Backend> make_backend(
  const std::string & name, const RobotDescription & description, const std::string & layout,
  std::int64_t period_ns);

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__BACKEND_FACTORY_HPP_
