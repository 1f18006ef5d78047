#ifndef OPENRAL_HAL__TYPE_IDENTITY_HPP_
#define OPENRAL_HAL__TYPE_IDENTITY_HPP_

/// @file
/// ROS 2 type identity (REP-2011): the RIHS01 hash an endpoint announces in its USER_DATA as
/// `typehash=RIHS01_<64 hex>;`, the verdict on a writer from it, and a per-writer cache of
/// verdicts so the check is one hash-map lookup per sample. No DDS here: the node's glue
/// (node/writer_gate.hpp) feeds it USER_DATA bytes and writer handles.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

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
/// input thread), but it does not allocate.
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
[[nodiscard]] WriterVerdict judge_writer(std::string_view ours, std::optional<std::string_view> announced) noexcept;

/// Verdicts by writer (publication) handle, for one reader. Lives on the DDS input thread; a new
/// writer allocates one map node there, never on the tick thread.
class WriterVerdicts
{
public:
  /// Writers remembered before the cache starts over (each is then judged once more).
  static constexpr std::size_t kMaxWriters = 4096;

  /// The cached verdict for `writer`, or the one `judge()` returns (then cached). `judge` is
  /// called at most once per writer and returns std::optional<WriterVerdict>: nullopt (the
  /// writer could not be looked up) is not cached. Not tick-safe (may allocate).
  template <typename Judge>
  std::optional<WriterVerdict> verdict(std::uint64_t writer, Judge && judge)
  {
    if (const auto it = verdicts_.find(writer); it != verdicts_.end()) {
      return it->second;
    }
    const std::optional<WriterVerdict> v = judge();
    if (v) {
      if (verdicts_.size() >= kMaxWriters) {
        verdicts_.clear();
      }
      verdicts_.emplace(writer, *v);
    }
    return v;
  }
  /// @return whether `writer` has a cached verdict.
  bool known(std::uint64_t writer) const { return verdicts_.count(writer) != 0; }
  std::size_t size() const noexcept { return verdicts_.size(); }

private:
  std::unordered_map<std::uint64_t, WriterVerdict> verdicts_;
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__TYPE_IDENTITY_HPP_
