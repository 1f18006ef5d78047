#ifndef OPENRAL_HAL__NODE__BACKEND_FACTORY_HPP_
#define OPENRAL_HAL__NODE__BACKEND_FACTORY_HPP_

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "openral_hal/robot_description.hpp"
#include "openral_sim/backend.hpp"

namespace openral::hal
{

/// Every backend the node can build, by the name node.yaml and --backend use. Both are
/// simulations (lockstep needs one).
inline constexpr std::array<std::string_view, 2> kBackendNames{"mujoco", "twin"};

/// True if `name` is one of kBackendNames.
bool is_backend_name(std::string_view name) noexcept;

/// "mujoco or twin", for error messages.
std::string backend_names_text();

/// Build the named backend (one of kBackendNames). @throws ConfigError. Not tick-safe.
std::unique_ptr<sim::Backend> make_backend(const std::string & name,
                                           const RobotDescription & description,
                                           const std::string & layout, std::int64_t period_ns);

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__BACKEND_FACTORY_HPP_
