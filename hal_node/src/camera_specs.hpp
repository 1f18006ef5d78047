#ifndef OPENRAL_HAL__CAMERA_SPECS_HPP_
#define OPENRAL_HAL__CAMERA_SPECS_HPP_

/// @file
/// robot.yaml's `cameras` list. Configuration code: throws ConfigError, not tick-safe.

#include <yaml-cpp/yaml.h>

#include <vector>

#include "openral_hal/robot_description.hpp"
#include "yaml_fields.hpp"

namespace openral::hal
{

/// A sequence of {name, camera, width, height, rate_hz, depth}: names unique and usable in a
/// ROS topic name, sizes in [16, 4096], rate > 0. @throws ConfigError naming the field.
std::vector<CameraSpec> parse_camera_specs(const YAML::Node & node, const YamlSource & src);

}  // namespace openral::hal

#endif  // OPENRAL_HAL__CAMERA_SPECS_HPP_
