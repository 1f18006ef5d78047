#ifndef OPENRAL_HAL__WRITER_RECORDS_HPP_
#define OPENRAL_HAL__WRITER_RECORDS_HPP_

/// @file
/// One record per command writer, keyed by its publication handle, in the DDS command input
/// (CommandReader's listener): the writer's RIHS01 verdict, its source and
/// the last `header.seq` it sent, so each sample costs one hash lookup for all three. No DDS
/// here: node/writer_table.hpp fills a record from one dds_get_matched_publication_data call
/// per writer.
///
/// Sequence numbers (`ChunkHeader.seq`): each writer numbers its own chunks 1, 2, 3, ... A gap
/// is chunks the writer sent that never reached the node (a KEEP_LAST writer overwrote them in
/// its own history before delivery); the node counts them received and dropped SEQUENCE_GAP.
/// 0 means unsequenced (a hand-written rclpy publisher): nothing to check, gaps go unseen.

#include <cstdint>
#include <optional>
#include <unordered_map>

#include "openral_hal/type_identity.hpp"

namespace openral::hal
{

enum class SeqStep : std::uint8_t
{
  kUnsequenced,  ///< seq 0: the writer does not number its chunks
  kInOrder,      ///< the next number, or the first one this node sees from the writer
  kGap,          ///< numbers were skipped: `missed` chunks sent, never taken
  kDuplicate,    ///< the same number again: the chunk is refused DUPLICATE
  kRestart,      ///< a smaller number: the writer started over; so does the count, no gap
};

struct SeqCheck
{
  SeqStep step{SeqStep::kInOrder};
  std::uint64_t missed{0};  ///< kGap only
};

struct WriterRecord
{
  WriterVerdict verdict{WriterVerdict::kNoHash};
  std::uint64_t source{0};    ///< the writer's participant (SourceArbiter's source id)
  std::uint64_t last_seq{0};  ///< 0: none seen yet
  std::uint64_t missed{0};    ///< all its gaps so far (for the log)

  /// Take `seq`, the number on the writer's next sample. The first number seen is the baseline:
  /// what a writer sent before this node matched it was never this node's to take (a restarted
  /// node under a running policy). Reliable writers deliver in order, so a smaller number is a
  /// restart, never a huge gap. No allocation; DDS command input.
  [[nodiscard]] SeqCheck next(std::uint64_t seq) noexcept;
};

/// Records by writer (publication) handle, for all command readers of one node (DDS instance
/// handles are unique per node). A new writer allocates one map node, in the DDS command input.
class WriterRecords
{
public:
  /// Writers remembered before the table starts over (each is then looked up once more and
  /// its sequence count restarts from a new baseline).
  static constexpr std::size_t kMaxWriters = 4096;

  /// The record of `writer`, or the one `look_up()` returns (then kept). `look_up` is called at
  /// most once per writer and returns std::optional<WriterRecord>: nullopt (the writer could not
  /// be looked up) is not kept and yields nullptr. The pointer stays valid until the next call
  /// that adds a writer. Not tick-safe (may allocate).
  template <typename LookUp>
  WriterRecord * find(std::uint64_t writer, LookUp && look_up)
  {
    if (const auto it = records_.find(writer); it != records_.end()) {
      return &it->second;
    }
    const std::optional<WriterRecord> r = look_up();
    if (!r) {
      return nullptr;
    }
    if (records_.size() >= kMaxWriters) {
      records_.clear();
    }
    return &records_.emplace(writer, *r).first->second;
  }
  /// @return whether `writer` has a record.
  bool known(std::uint64_t writer) const { return records_.count(writer) != 0; }
  std::size_t size() const noexcept { return records_.size(); }

private:
  std::unordered_map<std::uint64_t, WriterRecord> records_;
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__WRITER_RECORDS_HPP_
