#include "openral_hal/node/ros_discovery.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "rmw_dds_common/msg/ParticipantEntitiesInfo.h"

namespace openral::hal
{
namespace
{

using Gid = rmw_dds_common_msg_dds__Gid_;

Gid gid_of(dds_entity_t e)
{
  dds_guid_t guid;
  if (dds_get_guid(e, &guid) < 0) {
    throw std::runtime_error("DDS: cannot read an entity's GUID for ros_discovery_info");
  }
  Gid gid{};
  static_assert(sizeof(gid.data) == sizeof(guid.v), "rmw_dds_common Gid is the 16-byte DDS GUID");
  std::memcpy(gid.data, guid.v, sizeof(gid.data));
  return gid;
}

void copy_name(char * dst, std::size_t capacity, const std::string & src, const char * what)
{
  if (src.size() >= capacity) {
    throw std::runtime_error(std::string(what) + " is longer than ros_discovery_info allows");
  }
  std::memcpy(dst, src.c_str(), src.size() + 1);
}

}  // namespace

void announce_ros_node(const DdsGraph & graph, const std::string & node_name,
                       const std::string & node_namespace,
                       const std::vector<dds_entity_t> & more_writers)
{
  const dds_entity_t participant = graph.participant();
  // rmw_dds_common's profile for this topic: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1, no `rt/`.
  QosPtr base(dds_create_qos());
  dds_qset_reliability(base.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(base.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(base.get(), DDS_HISTORY_KEEP_LAST, 1);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(base.get(), 1, &xcdr1);
  const dds_topic_descriptor_t * type = &rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc;
  const dds_entity_t topic =
      dds_create_topic(participant, type, "ros_discovery_info", nullptr, nullptr);
  const dds_entity_t writer =
      topic < 0
          ? topic
          : dds_create_writer(participant, topic, with_type_hash(base.get(), type).get(), nullptr);
  if (writer < 0) {
    throw std::runtime_error(std::string("DDS: cannot create the ros_discovery_info writer: ") +
                             dds_strretcode(writer));
  }

  std::vector<Gid> readers;
  for (int t = 0; t < static_cast<int>(CommandTopic::kCount); ++t) {
    readers.push_back(gid_of(graph.reader(static_cast<CommandTopic>(t))));
  }
  std::vector<Gid> writers;
  for (dds_entity_t w : {graph.joint_states, graph.status, graph.drops, graph.ee_pose,
                         graph.object_pose, graph.clock}) {
    if (w != 0) writers.push_back(gid_of(w));
  }
  for (dds_entity_t w : more_writers) writers.push_back(gid_of(w));

  rmw_dds_common_msg_dds__NodeEntitiesInfo_ node{};
  copy_name(node.node_namespace, sizeof(node.node_namespace), node_namespace, "the node namespace");
  copy_name(node.node_name, sizeof(node.node_name), node_name, "the node name");
  node.reader_gid_seq._buffer = readers.data();
  node.reader_gid_seq._length = node.reader_gid_seq._maximum =
      static_cast<std::uint32_t>(readers.size());
  node.writer_gid_seq._buffer = writers.data();
  node.writer_gid_seq._length = node.writer_gid_seq._maximum =
      static_cast<std::uint32_t>(writers.size());

  rmw_dds_common_msg_dds__ParticipantEntitiesInfo_ info{};
  info.gid = gid_of(participant);
  info.node_entities_info_seq._buffer = &node;
  info.node_entities_info_seq._length = info.node_entities_info_seq._maximum = 1;
  const dds_return_t rc = dds_write(writer, &info);
  if (rc < 0) {
    throw std::runtime_error(std::string("DDS: cannot write ros_discovery_info: ") +
                             dds_strretcode(rc));
  }
}

}  // namespace openral::hal
