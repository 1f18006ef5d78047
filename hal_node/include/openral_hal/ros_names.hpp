#ifndef OPENRAL_HAL__ROS_NAMES_HPP_
#define OPENRAL_HAL__ROS_NAMES_HPP_

/// @file
/// ROS 2 names for a namespaced node (REP-144 / rmw_validate_namespace rules) and their DDS
/// topic names as rmw_cyclonedds spells them: ROS topic `/ns/joint_states` is DDS topic
/// `rt/ns/joint_states`. Configuration code: may throw ConfigError, nothing is tick-safe.

#include <string>
#include <string_view>

namespace openral::hal
{

/// Longest namespace accepted: rmw's RMW_NODE_NAME_MAX_NAME_LENGTH-style bound that leaves room
/// for `rt` and our longest relative topic inside DDS' 256-character topic names.
inline constexpr std::size_t kMaxNamespaceLength = 200;

/// `ns` as an absolute ROS 2 namespace: "" and "/" are the root; a relative "robot1" becomes
/// "/robot1" (as rcl expands it). Tokens are [A-Za-z_][A-Za-z0-9_]*, separated by single '/',
/// no trailing '/'. @throws ConfigError naming `field` and what was expected.
std::string normalize_namespace(std::string_view ns, std::string_view field = "namespace");

/// A ROS 2 node name: [A-Za-z_][A-Za-z0-9_]*, no "__", at most 255 characters.
/// @throws ConfigError naming `field` and what was expected.
void validate_node_name(std::string_view name, std::string_view field = "node_name");

/// DDS topic of a node-relative ROS topic (`joint_states`, `openral/hal/status`) under an
/// already normalized namespace: `rt` + namespace + `/` + relative.
std::string dds_topic_name(std::string_view normalized_namespace, std::string_view relative);

}  // namespace openral::hal

#endif  // OPENRAL_HAL__ROS_NAMES_HPP_
