#ifndef OPENRAL_HAL__NODE__ROS_DISCOVERY_HPP_
#define OPENRAL_HAL__NODE__ROS_DISCOVERY_HPP_

/// @file
/// The node in the ROS 2 graph (docs/design.md §8): what rmw publishes on `ros_discovery_info`
/// (rmw_dds_common/msg/ParticipantEntitiesInfo): this participant's gid, one node under its
/// name and namespace, and the gids of the node's readers and writers. ROS 2 tools map
/// endpoints to nodes through it (rclpy get_node_names_and_namespaces, get_*_info_by_topic).

#include <string>
#include <vector>

#include "openral_hal/node/dds_graph.hpp"

namespace openral::hal
{

/// Create the TRANSIENT_LOCAL `ros_discovery_info` writer on the graph's participant (it lives
/// as long as the participant) and publish the node's entities once; late joiners get that
/// sample. `node_name` / `node_namespace` follow ROS 2 naming rules (NodeConfig checks them).
/// `more_writers`: the node's writers outside the graph (the cameras').
/// @throws std::runtime_error. Not tick-safe.
void announce_ros_node(const DdsGraph & graph, const std::string & node_name,
                       const std::string & node_namespace,
                       const std::vector<dds_entity_t> & more_writers = {});

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__ROS_DISCOVERY_HPP_
