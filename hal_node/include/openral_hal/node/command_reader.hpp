#ifndef OPENRAL_HAL__NODE__COMMAND_READER_HPP_
#define OPENRAL_HAL__NODE__COMMAND_READER_HPP_

/// @file
/// The non-real-time DDS input: a data-available listener on each of the six command readers
/// (run by Cyclone's receive thread, so a command costs no extra thread wake-up on its way to the
/// tick), loaned takes, decode + validate, and a non-blocking push into the tick's input queue.
/// A small thread waits on the readers' statuses (matches, losses). Every taken sample
/// becomes exactly one InputEvent (or one counted queue loss); a sample whose writer has not
/// proven its type (WriterGate) becomes a WRONG_TYPE refusal without being decoded; chunks a
/// writer numbered but the node never took (a gap in header.seq) are counted SEQUENCE_GAP.

#include <dds/dds.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

#include "geometry_msgs/msg/Twist.h"
#include "openral_hal/decoder.hpp"
#include "openral_hal/node/channels.hpp"
#include "openral_hal/node/dds_graph.hpp"
#include "openral_hal/node/writer_table.hpp"
#include "openral_hal/stamp_check.hpp"

namespace openral::hal
{

class CommandReader
{
public:
  /// Setup: listeners, status waitset, guard condition, one WriterGate per reader
  /// (`allow_hashless_writers`: admit writers that announce no type hash). Chunks whose stamp
  /// fails `stamps` (against this host's CLOCK_REALTIME at take time) are refused TOO_OLD /
  /// FROM_FUTURE.
  /// @throws std::runtime_error. Not tick-safe.
  CommandReader(const DdsGraph & graph, const RobotDescription & description, Channels & channels,
                bool allow_hashless_writers, const StampLimits & stamps = StampLimits{});
  ~CommandReader();
  CommandReader(const CommandReader &) = delete;
  CommandReader & operator=(const CommandReader &) = delete;

  /// Status thread body: returns after stop(). Not tick-safe (blocks in the waitset).
  void run();
  /// Remove the listeners (waiting out a callback in progress), wake run() and make it return.
  /// Thread-safe; idempotent.
  void stop() noexcept;

private:
  /// What a reader's listener is given: whose reader, which topic. `self` is published with
  /// release and read with acquire: Cyclone's own hand-off of the listener to its receive thread
  /// is invisible to ThreadSanitizer (libddsc is not instrumented), this one is not.
  struct ListenerArg
  {
    std::atomic<CommandReader *> self{nullptr};
    CommandTopic topic{CommandTopic::kCount};
  };
  static void on_data_available(dds_entity_t reader, void * arg);
  /// Setup, from the constructor: the status waitset, then the listeners. @throws
  /// std::runtime_error.
  void attach_statuses();
  void install_listeners();
  /// Take everything `topic`'s reader holds. Caller holds mutex_.
  void take_topic(CommandTopic topic);
  /// Loaned takes until the reader is empty; `handle(const Sample&, WriterRecord&)` per valid
  /// sample of an admitted writer.
  template <typename Sample, typename Handler>
  void take_admitted(CommandTopic topic, Handler && handle);
  /// take_admitted, then each chunk sample checked for sequence, decoded, stamp-checked and
  /// queued for the tick (or its refusal queued).
  template <typename Sample>
  void take_and_decode(CommandTopic topic);
  void push(const InputEvent & event) noexcept;
  /// If the input queue is full, count the sample QUEUE_FULL now, before its decode: under a
  /// flood most samples meet a full queue, and a decode whose event is lost anyway only costs the
  /// reader (and the core it shares with the tick) time. @return whether it was counted.
  [[nodiscard]] bool lost_to_full_queue() noexcept;
  /// Check a chunk's header.seq against its writer's record. @return false if the chunk is a
  /// duplicate (refused DUPLICATE here); a gap is added to Channels::sequence_gaps.
  template <typename Sample>
  [[nodiscard]] bool in_sequence(CommandTopic topic, const Sample & sample, WriterRecord & writer);
  void on_cmd_vel(const geometry_msgs_msg_dds__Twist_ & twist);
  void refuse_cmd_vel(DropReason reason) noexcept;
  void push_cmd_vel(const CmdVel & cmd) noexcept;
  /// A reader's status triggered: count DDS-reported losses, tell the tick about gone sources.
  void on_source_status(CommandTopic topic);

  const DdsGraph & graph_;
  Decoder decoder_;
  StampLimits stamps_;
  Channels & channels_;
  dds_entity_t waitset_{0};
  dds_entity_t guard_{0};
  std::atomic<bool> stop_{false};
  /// Cyclone may run listeners on more than one receive thread, and the status thread shares the
  /// writer table: one producer at a time into the input queue. Never taken by the tick.
  std::mutex mutex_;
  std::array<ListenerArg, static_cast<std::size_t>(CommandTopic::kCount)> listener_args_{};
  /// Bumped (release) as each listener call ends, read (acquire) once stop() has removed the
  /// listeners: whatever the last call did happens before this object's destruction.
  std::atomic<std::uint64_t> listener_calls_{0};
  std::unique_ptr<InputEvent> event_;
  WriterTable writers_;
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__COMMAND_READER_HPP_
