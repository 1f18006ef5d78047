#ifndef OPENRAL_HAL__NODE__WRITER_GATE_HPP_
#define OPENRAL_HAL__NODE__WRITER_GATE_HPP_

/// @file
/// The RIHS01 check of one command reader's writers (docs/design.md §8), in the DDS command input:
/// a writer's USER_DATA is judged and logged once, when WriterTable first looks the writer up; the
/// verdict is kept in its WriterRecord. Also the log line for writers whose QoS can never match.
/// The rules themselves are in openral_hal/type_identity.hpp.

#include <dds/dds.h>

#include <string>

#include "openral_hal/type_identity.hpp"

namespace openral::hal
{

class WriterGate
{
public:
  /// The reader's topic and type come from DDS; its type must have a build-time hash.
  /// Enables the reader's SUBSCRIPTION_MATCHED and REQUESTED_INCOMPATIBLE_QOS statuses, so the
  /// reader itself can be attached to a waitset for on_status(). @throws std::runtime_error.
  /// Not tick-safe.
  WriterGate(dds_entity_t reader, bool allow_hashless);

  /// The verdict on matched `writer` from the type hash in its USER_DATA, logged. Once per
  /// writer; DDS command input only; not tick-safe (allocates, logs).
  WriterVerdict judge(const dds_builtintopic_endpoint_t & writer) const;

  /// May samples of a writer with verdict `v` be decoded? Tick-safe.
  [[nodiscard]] bool admits(WriterVerdict v) const noexcept { return admitted(v, allow_hashless_); }

  /// Take the reader's match statuses and log a writer whose QoS cannot match. Call when the
  /// reader's status condition triggers. @return whether the matched writers changed. DDS
  /// command input only.
  [[nodiscard]] bool on_status();

  dds_entity_t reader() const noexcept { return reader_; }
  const std::string & topic() const noexcept { return topic_; }

private:
  dds_entity_t reader_;
  bool allow_hashless_;
  std::string topic_;
  std::string ours_;
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__WRITER_GATE_HPP_
