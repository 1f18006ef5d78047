#ifndef OPENRAL_HAL__NODE__DDS_GRAPH_HPP_
#define OPENRAL_HAL__NODE__DDS_GRAPH_HPP_

/// @file
/// The node's DDS entities (one participant, its topics, readers and writers) with the QoS of
/// docs/design.md §3. Topic names follow rmw_cyclonedds: the node-relative ROS names below, under
/// the node's namespace, with the `rt` prefix (`rt/<ns>/joint_states`). Setup code: throws
/// std::runtime_error with Cyclone's message when an entity cannot be created.

#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <string>

#include "openral_hal/node/dds_qos.hpp"
#include "openral_msgs/topics.hpp"

namespace openral::hal
{

/// The topic table (idl/topics.json): node-relative ROS names (dds_topic_name() places them under
/// the namespace), the command readers, their types and modes.
namespace topics = openral::topics;
using topics::CommandTopic;

class DdsGraph
{
public:
  /// Create everything on `domain`, every topic under the normalized ROS namespace `ns`;
  /// `participant_qos` (may be null) carries e.g. the DDS Security properties
  /// (participant_security.hpp); `with_object`: the scene has an object, so there is an
  /// object_pose writer (none otherwise: a peer tells "no object" from discovery, not from
  /// samples that may still be on their way). @throws std::runtime_error. Not tick-safe.
  DdsGraph(std::uint32_t domain, std::uint32_t command_depth, const std::string & ns = "/",
           const dds_qos_t * participant_qos = nullptr, bool with_object = true);
  ~DdsGraph();
  DdsGraph(const DdsGraph &) = delete;
  DdsGraph & operator=(const DdsGraph &) = delete;

  dds_entity_t participant() const noexcept { return participant_; }
  dds_entity_t reader(CommandTopic t) const noexcept { return readers_[static_cast<int>(t)]; }

  dds_entity_t reset{0};  ///< reader of episode reset requests (RELIABLE, KEEP_LAST 8)

  dds_entity_t joint_states{0};
  dds_entity_t status{0};
  dds_entity_t drops{0};
  dds_entity_t ee_pose{0};
  dds_entity_t object_pose{0};  ///< 0 without an object
  dds_entity_t clock{0};

private:
  dds_entity_t participant_{0};
  dds_entity_t readers_[static_cast<int>(CommandTopic::kCount)]{};
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__DDS_GRAPH_HPP_
