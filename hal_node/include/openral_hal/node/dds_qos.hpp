#ifndef OPENRAL_HAL__NODE__DDS_QOS_HPP_
#define OPENRAL_HAL__NODE__DDS_QOS_HPP_

/// @file
/// The node's QoS profiles (docs/design.md §3), header-only so that clients of the node (bench/
/// e2e_client.cpp) speak exactly the node's profile without linking the node. Setup code, not
/// tick-safe.

#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "openral_hal/type_identity.hpp"

namespace openral::hal
{

struct QosDeleter
{
  void operator()(dds_qos_t * q) const noexcept { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

/// ROS 2 default profile (RELIABLE, KEEP_LAST `depth`, VOLATILE) in XCDR1, which is what
/// rmw_cyclonedds speaks. The node's outputs use it with depth 10.
inline QosPtr make_qos(std::int32_t depth)
{
  QosPtr owner(dds_create_qos());
  dds_qos_t * q = owner.get();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  return owner;
}

/// Commands: KEEP_ALL bounded at `depth` samples, so a reader that falls behind makes the
/// reliable protocol hold the writer back instead of overwriting unread samples (no
/// uncounted loss). History kind does not take part in matching: every writer still matches.
inline QosPtr make_command_qos(std::int32_t depth)
{
  QosPtr q = make_qos(depth);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(q.get(), depth, DDS_LENGTH_UNLIMITED, depth);
  return q;
}

/// `base` plus USER_DATA `typehash=RIHS01_…;` of `type`, as ROS 2 endpoints announce it (the
/// node obeys only command writers that do).
/// @throws std::runtime_error if the type has no build-time hash.
inline QosPtr with_type_hash(const dds_qos_t * base, const dds_topic_descriptor_t * type)
{
  const std::optional<std::string_view> hash = rihs01_of(type->m_typename);
  if (!hash) {
    throw std::runtime_error(std::string("type ") + type->m_typename +
                             " has no build-time RIHS01 hash (no .msg under idl/)");
  }
  const std::string user_data = type_hash_user_data(*hash);
  QosPtr q(dds_create_qos());
  dds_copy_qos(q.get(), base);
  dds_qset_userdata(q.get(), user_data.data(), user_data.size());
  return q;
}

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__DDS_QOS_HPP_
