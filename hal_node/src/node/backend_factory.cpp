#include "openral_hal/node/backend_factory.hpp"

#include "openral_hal/config_error.hpp"
#include "openral_sim/digital_twin.hpp"
#include "openral_sim/mujoco_backend.hpp"

namespace openral::hal
{

std::unique_ptr<sim::Backend> make_backend(
  const std::string & name, const RobotDescription & description, const std::string & layout,
  std::int64_t period_ns)
{
  if (name == "mujoco") {
    return std::make_unique<sim::MujocoBackend>(description, layout, period_ns);
  }
  if (name == "twin") {
    sim::check_description_against_model(description);  // the same limits as the physics
    return std::make_unique<sim::DigitalTwin>(description, layout, period_ns);
  }
  throw ConfigError("field 'backend': expected mujoco or twin, got '" + name + "'");
}

}  // namespace openral::hal
