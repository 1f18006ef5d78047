#include "openral_hal/node/writer_gate.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <stdexcept>

namespace openral::hal
{
namespace
{

constexpr std::uint32_t kStatusMask =
    DDS_SUBSCRIPTION_MATCHED_STATUS | DDS_REQUESTED_INCOMPATIBLE_QOS_STATUS;

/// The topic name or type name (`get` = dds_get_name / dds_get_type_name) of a reader's topic.
std::string topic_string(dds_entity_t reader, dds_return_t (*get)(dds_entity_t, char *, size_t),
                         const char * what)
{
  std::array<char, 256> buf{};
  const dds_entity_t topic = dds_get_topic(reader);
  if (topic < 0 || get(topic, buf.data(), buf.size()) < 0) {
    throw std::runtime_error(std::string("DDS: cannot read the ") + what + " of a command reader");
  }
  return buf.data();
}

std::string guid_hex(const dds_guid_t & g)
{
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s;
  for (unsigned char b : g.v) {
    s += kHex[b >> 4];
    s += kHex[b & 15];
  }
  return s;
}

const char * policy_name(std::uint32_t id)
{
  switch (id) {
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY (commands need a RELIABLE writer)";
    case DDS_DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case DDS_DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case DDS_LIVELINESS_QOS_POLICY_ID:
      return "LIVELINESS";
    case DDS_OWNERSHIP_QOS_POLICY_ID:
      return "OWNERSHIP";
    case DDS_PRESENTATION_QOS_POLICY_ID:
      return "PRESENTATION";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID:
      return "DESTINATION_ORDER";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION (the node speaks XCDR1)";
    case DDS_PARTITION_QOS_POLICY_ID:
      return "PARTITION";
    default:
      return "another policy";
  }
}

}  // namespace

WriterGate::WriterGate(dds_entity_t reader, bool allow_hashless)
    : reader_(reader),
      allow_hashless_(allow_hashless),
      topic_(topic_string(reader, dds_get_name, "topic name"))
{
  const std::string type = topic_string(reader, dds_get_type_name, "type name");
  const std::optional<std::string_view> ours = rihs01_of(type);
  if (!ours) {
    throw std::runtime_error("type " + type + " of " + topic_ +
                             " has no build-time RIHS01 hash (no .msg under idl/)");
  }
  ours_ = std::string(*ours);
  if (dds_set_status_mask(reader_, kStatusMask) < 0) {
    throw std::runtime_error("DDS: cannot enable the match statuses of " + topic_);
  }
}

WriterVerdict WriterGate::judge(const dds_builtintopic_endpoint_t & writer) const
{
  void * data = nullptr;
  std::size_t size = 0;
  std::string user_data;
  if (writer.qos != nullptr && dds_qget_userdata(writer.qos, &data, &size) && data != nullptr) {
    user_data.assign(static_cast<const char *>(data), size);
  }
  dds_free(data);
  const std::optional<std::string_view> theirs = announced_type_hash(user_data);
  const WriterVerdict v = judge_writer(ours_, theirs);
  const std::string who = guid_hex(writer.key);
  switch (v) {
    case WriterVerdict::kAccepted:
      spdlog::debug("{}: writer {} announces our type hash {}", topic_, who, ours_);
      break;
    case WriterVerdict::kWrongHash:
      spdlog::warn(
          "{}: refusing writer {} ({}): its type hash {} is not ours {}; every sample it sends is "
          "dropped WRONG_TYPE",
          topic_, who, writer.type_name, *theirs, ours_);
      break;
    case WriterVerdict::kNoHash:
      if (allow_hashless_) {
        spdlog::info(
            "{}: writer {} announces no type hash (ours {}); accepted: allow_hashless_writers is "
            "on",
            topic_, who, ours_);
      } else {
        spdlog::warn(
            "{}: refusing writer {}: it announces no type hash (ROS 2 Humble or a plain DDS tool; "
            "ours is {}); every "
            "sample it sends is dropped WRONG_TYPE. Set allow_hashless_writers: true in node.yaml "
            "to accept such writers",
            topic_, who, ours_);
      }
      break;
  }
  return v;
}

bool WriterGate::on_status()
{
  std::uint32_t status = 0;
  if (dds_take_status(reader_, &status, kStatusMask) < 0) {
    return false;
  }
  if (status & DDS_REQUESTED_INCOMPATIBLE_QOS_STATUS) {
    dds_requested_incompatible_qos_status_t q{};
    if (dds_get_requested_incompatible_qos_status(reader_, &q) == 0 && q.total_count_change > 0) {
      spdlog::warn(
          "{}: {} writer(s) offer QoS that cannot match this reader ({}); the node never sees "
          "their samples "
          "(command readers ask for RELIABLE writers and XCDR1 data)",
          topic_, q.total_count_change, policy_name(q.last_policy_id));
    }
  }
  return (status & DDS_SUBSCRIPTION_MATCHED_STATUS) != 0;
}

}  // namespace openral::hal
