#include "openral_hal/node/dds_graph.hpp"

#include <memory>
#include <stdexcept>
#include <string>

#include "geometry_msgs/msg/PoseStamped.h"
#include "openral_hal/ros_names.hpp"
#include "openral_hal/type_identity.hpp"
#include "openral_msgs/msg/DropEvent.h"
#include "openral_msgs/msg/HalStatus.h"
#include "openral_msgs/msg/ResetRequest.h"
#include "rosgraph_msgs/msg/Clock.h"
#include "sensor_msgs/msg/JointState.h"

namespace openral::hal
{
namespace
{

dds_entity_t check(dds_entity_t e, const std::string & what)
{
  if (e < 0) {
    throw std::runtime_error("DDS: cannot create " + what + ": " + dds_strretcode(e));
  }
  return e;
}

}  // namespace

DdsGraph::DdsGraph(std::uint32_t domain, std::uint32_t command_depth, const std::string & ns,
                   const dds_qos_t * participant_qos, bool with_object)
{
  participant_ = check(dds_create_participant(domain, participant_qos, nullptr),
                       "participant on domain " + std::to_string(domain));
  try {
    const QosPtr in = make_command_qos(static_cast<std::int32_t>(command_depth));
    const QosPtr out = make_qos(10);
    const auto topic = [&](const dds_topic_descriptor_t * d, const char * relative) {
      const std::string name = dds_topic_name(ns, relative);
      return check(dds_create_topic(participant_, d, name.c_str(), nullptr, nullptr),
                   "topic " + name);
    };
    for (const topics::CommandTopicSpec & t : topics::kCommandTopics) {
      readers_[static_cast<int>(t.id)] =
          check(dds_create_reader(participant_, topic(t.descriptor, t.name),
                                  with_type_hash(in.get(), t.descriptor).get(), nullptr),
                std::string("reader ") + t.name);
    }
    const QosPtr requests = make_qos(8);  // the ROS 2 default profile, as ros2 topic pub writes
    reset =
        check(dds_create_reader(
                  participant_, topic(&openral_msgs_msg_dds__ResetRequest__desc, topics::kReset),
                  with_type_hash(requests.get(), &openral_msgs_msg_dds__ResetRequest__desc).get(),
                  nullptr),
              std::string("reader ") + topics::kReset);
    const auto writer = [&](const dds_topic_descriptor_t * d, const char * name) {
      return check(dds_create_writer(participant_, topic(d, name),
                                     with_type_hash(out.get(), d).get(), nullptr),
                   std::string("writer ") + name);
    };
    joint_states = writer(&sensor_msgs_msg_dds__JointState__desc, topics::kJointStates);
    drops = writer(&openral_msgs_msg_dds__DropEvent__desc, topics::kDrops);
    ee_pose = writer(&geometry_msgs_msg_dds__PoseStamped__desc, topics::kEePose);
    if (with_object) {
      object_pose = writer(&geometry_msgs_msg_dds__PoseStamped__desc, topics::kObjectPose);
    }
    clock = writer(&rosgraph_msgs_msg_dds__Clock__desc, topics::kClock);
    // Status last: a peer learns of our writers in the order they were made (SEDP is reliable
    // and in order), so one that has a status knows every writer of that tick's state too: the
    // policy link knows whether there is an object before its first status.
    status = writer(&openral_msgs_msg_dds__HalStatus__desc, topics::kStatus);
  } catch (...) {
    dds_delete(participant_);
    throw;
  }
}

DdsGraph::~DdsGraph() { dds_delete(participant_); }

}  // namespace openral::hal
