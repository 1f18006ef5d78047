#ifndef OPENRAL_HAL__NODE__WRITER_TABLE_HPP_
#define OPENRAL_HAL__NODE__WRITER_TABLE_HPP_

/// @file
/// The node's command writers, in the DDS command input (its listener and status thread, under
/// CommandReader's mutex): one WriterRecord per writer (RIHS01 verdict, source, last
/// header.seq) filled by one dds_get_matched_publication_data call, so a sample costs one hash
/// lookup (writer_records.hpp); and which sources (writer participants,
/// docs/design.md §9) still have a matched writer. A source id is the participant's instance
/// handle: node-local, never reused while the node runs, and new for a restarted policy. The
/// arbitration itself is SourceArbiter, on the tick thread.

#include <dds/dds.h>

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "openral_hal/node/dds_graph.hpp"
#include "openral_hal/node/writer_gate.hpp"
#include "openral_hal/writer_records.hpp"

namespace openral::hal
{

class WriterTable
{
public:
  /// One WriterGate per command reader of `graph` (`allow_hashless`: admit writers that
  /// announce no type hash). @throws std::runtime_error. Not tick-safe.
  WriterTable(const DdsGraph & graph, bool allow_hashless);

  /// The record of the writer of a sample of `topic`, or nullptr if that writer was never
  /// looked up and is no longer matched (its type is unproven). DDS command input only
  /// (CommandReader's mutex); not tick-safe (a new writer allocates and logs once).
  WriterRecord * record(CommandTopic topic, dds_instance_handle_t publication)
  {
    return records_.find(publication, [&] { return look_up(topic, publication); });
  }

  /// May samples of `writer` be decoded? Tick-safe.
  [[nodiscard]] bool admits(CommandTopic topic, const WriterRecord * writer) const noexcept
  {
    return writer != nullptr && gates_[static_cast<std::size_t>(topic)].admits(writer->verdict);
  }

  /// The reader of `topic` reported a status: look up newly matched writers while they are
  /// surely alive and, after a match change on a chunk topic, call `gone(std::uint64_t source)`
  /// for each source that no longer has a matched writer. DDS command input only
  /// (CommandReader's mutex).
  template <typename Gone>
  void on_status(CommandTopic topic, Gone && gone)
  {
    if (!gates_[static_cast<std::size_t>(topic)].on_status()) {
      return;
    }
    for (const dds_instance_handle_t pub : matched(topic)) {
      (void)record(topic, pub);
    }
    if (topic == CommandTopic::kCmdVel) {
      return;  // teleop is not a source
    }
    std::unordered_set<std::uint64_t> alive;
    for (const CommandTopic t : kChunkTopics) {
      for (const dds_instance_handle_t pub : matched(t)) {
        if (const WriterRecord * w = record(t, pub)) {
          alive.insert(w->source);
        }
      }
    }
    for (const std::uint64_t source : alive_) {
      if (alive.count(source) == 0) {
        gone(source);
      }
    }
    alive_.swap(alive);
  }

  const std::string & topic_name(CommandTopic topic) const
  {
    return gates_[static_cast<std::size_t>(topic)].topic();
  }

private:
  static constexpr CommandTopic kChunkTopics[] = {
      CommandTopic::kJointPosition, CommandTopic::kCartesianDelta, CommandTopic::kGripperPosition,
      CommandTopic::kBodyTwist, CommandTopic::kLegacy};

  std::optional<WriterRecord> look_up(CommandTopic topic, dds_instance_handle_t publication);
  std::vector<dds_instance_handle_t> matched(CommandTopic topic) const;

  std::vector<WriterGate> gates_;  ///< by CommandTopic
  WriterRecords records_;
  std::unordered_set<std::uint64_t> alive_;  ///< sources with a matched writer
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__WRITER_TABLE_HPP_
