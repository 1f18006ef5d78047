#ifndef OPENRAL_HAL__NODE__WRITER_SOURCES_HPP_
#define OPENRAL_HAL__NODE__WRITER_SOURCES_HPP_

/// @file
/// Which source (writer participant) each command sample comes from, and when a source's
/// writers are all gone (DESIGN §9), on the DDS input thread. A writer's participant is looked
/// up once (dds_get_matched_publication_data) and cached by publication handle; a source id is
/// the participant's instance handle: node-local, never reused while the node runs, and new for
/// a restarted policy. The arbitration itself is SourceArbiter, on the tick thread.

#include <dds/dds.h>

#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace openral::hal
{

class WriterSources
{
public:
  /// `readers`: the chunk readers whose writers are sources (not cmd_vel). Not tick-safe.
  explicit WriterSources(std::vector<dds_entity_t> readers) : readers_(std::move(readers)) {}

  /// The source of a sample of `reader` written by `publication`. A writer that is already
  /// unmatched cannot be looked up: its publication handle stands in (it never equals a source
  /// id). DDS input thread only; not tick-safe (a new writer allocates and logs once).
  std::uint64_t source_of(dds_entity_t reader, dds_instance_handle_t publication);

  /// Re-read the matched writers of every reader after a match change and call
  /// `gone(std::uint64_t source)` for each source that no longer has any. DDS input thread only.
  template <typename Gone>
  void refresh(Gone && gone)
  {
    std::unordered_set<std::uint64_t> alive;
    std::unordered_map<std::uint64_t, std::uint64_t> still_matched;
    for (const dds_entity_t reader : readers_) {
      for (const dds_instance_handle_t pub : matched(reader)) {
        const std::uint64_t source = source_of(reader, pub);
        alive.insert(source);
        still_matched.emplace(pub, source);
      }
    }
    for (const std::uint64_t source : alive_) {
      if (alive.count(source) == 0) {
        gone(source);
      }
    }
    alive_.swap(alive);
    participant_of_.swap(still_matched);  // forget unmatched writers: the map stays bounded
  }

private:
  static std::vector<dds_instance_handle_t> matched(dds_entity_t reader);

  std::vector<dds_entity_t> readers_;
  std::unordered_map<std::uint64_t, std::uint64_t> participant_of_;  ///< publication → source
  std::unordered_set<std::uint64_t> alive_;                          ///< sources with a matched writer
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__WRITER_SOURCES_HPP_
