#ifndef OPENRAL_HAL__TYPE_IDENTITY_HPP_
#define OPENRAL_HAL__TYPE_IDENTITY_HPP_

/// @file
/// ROS 2 type identity (REP-2011): the RIHS01 hash an endpoint announces in its USER_DATA as
/// `typehash=RIHS01_<64 hex>;` and the verdict on a writer from it (kept per writer in
/// writer_records.hpp, so the check is one hash-map lookup per sample). No DDS here: the node's
/// glue (node/writer_gate.hpp) feeds it USER_DATA bytes.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace openral::hal
{

/// The build-time RIHS01 hash of a DDS type name such as `sensor_msgs::msg::dds_::JointState_`,
/// or nullopt if no .msg under idl/ defines it. Not tick-safe (linear scan; call at setup).
std::optional<std::string_view> rihs01_of(std::string_view dds_type_name) noexcept;

/// `typehash=<hash>;`: what our endpoints put in USER_DATA. Not tick-safe (allocates).
std::string type_hash_user_data(std::string_view rihs01);

/// The hash announced in a USER_DATA string of `key=value;` pairs, or nullopt if it names none
/// (ROS 2 Humble, plain DDS tools). A value that is not `RIHS01_` + 64 lower-case hex digits is
/// returned as it is, so the log shows what the writer announced. Not tick-safe in spirit (DDS
/// command input), but it does not allocate.
std::optional<std::string_view> announced_type_hash(std::string_view user_data) noexcept;

enum class WriterVerdict : std::uint8_t
{
  kAccepted,   ///< announces our hash
  kWrongHash,  ///< announces another type's hash: refused
  kNoHash,     ///< announces none: refused unless hash-less writers are allowed
};

/// @return true if samples of a writer with this verdict may reach the decoder.
[[nodiscard]] bool admitted(WriterVerdict v, bool allow_hashless) noexcept;

/// Verdict on a writer of a topic whose type hash is `ours`.
[[nodiscard]] WriterVerdict judge_writer(std::string_view ours,
                                         std::optional<std::string_view> announced) noexcept;

}  // namespace openral::hal

#endif  // OPENRAL_HAL__TYPE_IDENTITY_HPP_
