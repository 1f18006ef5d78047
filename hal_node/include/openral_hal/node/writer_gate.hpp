#ifndef OPENRAL_HAL__NODE__WRITER_GATE_HPP_
#define OPENRAL_HAL__NODE__WRITER_GATE_HPP_

/// @file
/// The RIHS01 check of a command reader's writers (DESIGN §8), on the DDS input thread: each
/// writer is looked up once (dds_get_matched_publication_data → USER_DATA), judged, logged
/// once, and its verdict cached by publication handle; every sample then costs one lookup in
/// that cache before it may reach the decoder. Also the log line for writers whose QoS can
/// never match. The rules themselves are in openral_hal/type_identity.hpp.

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

  /// May samples of writer `publication` be decoded? DDS input thread only; not tick-safe (a
  /// writer seen for the first time is looked up, and may allocate and log).
  [[nodiscard]] bool admit(dds_instance_handle_t publication);

  /// Judge newly matched writers while they are surely alive, and log a writer whose QoS cannot
  /// match. Call when the reader's status condition triggers. DDS input thread only.
  void on_status();

  const std::string & topic() const noexcept { return topic_; }

private:
  std::optional<WriterVerdict> judge(dds_instance_handle_t publication);

  dds_entity_t reader_;
  bool allow_hashless_;
  std::string topic_;
  std::string ours_;
  WriterVerdicts verdicts_;
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__WRITER_GATE_HPP_
