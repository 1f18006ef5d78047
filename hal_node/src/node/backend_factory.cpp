#include "openral_hal/node/backend_factory.hpp"

#include <spdlog/spdlog.h>

#include "openral_hal/config_error.hpp"
#include "openral_sim/digital_twin.hpp"
#include "openral_sim/mujoco_backend.hpp"

namespace openral::hal
{

bool is_backend_name(std::string_view name) noexcept
{
  for (const std::string_view n : kBackendNames) {
    if (n == name) return true;
  }
  return false;
}

std::string backend_names_text()
{
  std::string out;
  for (std::size_t i = 0; i < kBackendNames.size(); ++i) {
    out += (i == 0                          ? ""
            : i + 1 == kBackendNames.size() ? " or "
                                            : ", ") +
           std::string(kBackendNames[i]);
  }
  return out;
}

std::unique_ptr<sim::Backend> make_backend(const std::string & name,
                                           const RobotDescription & description,
                                           const std::string & layout, std::int64_t period_ns)
{
  if (name == kBackendNames[0]) {
    auto backend = std::make_unique<sim::MujocoBackend>(description, layout, period_ns);
    spdlog::info("MuJoCo: {} substeps of {:.9g} s per tick of {} ns{}", backend->substeps(),
                 backend->substep_s(), period_ns,
                 backend->substep_s() < backend->model_timestep_s()
                     ? fmt::format(" (the period is not a whole number of the model's {:.9g} s "
                                   "timestep: shorter substeps, never longer)",
                                   backend->model_timestep_s())
                     : "");
    return backend;
  }
  if (name == kBackendNames[1]) {
    sim::check_description_against_model(description);  // the same limits as the physics
    return std::make_unique<sim::DigitalTwin>(description, layout, period_ns);
  }
  throw ConfigError("field 'backend': expected " + backend_names_text() + ", got '" + name + "'");
}

}  // namespace openral::hal
