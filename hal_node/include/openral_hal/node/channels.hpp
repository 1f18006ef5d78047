#ifndef OPENRAL_HAL__NODE__CHANNELS_HPP_
#define OPENRAL_HAL__NODE__CHANNELS_HPP_

/// @file
/// The hand-offs between the node's threads: DDS input → tick (Channels::input, cmd_vel,
/// sources_gone, resets), tick → DDS output (Channels::records, drops, doorbell). Fixed-size plain
/// structs in SpscQueues only; a full queue is a counted loss on the producer side.

#include <semaphore.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <system_error>
#include <variant>

#include "openral_hal/accumulator.hpp"
#include "openral_hal/commands.hpp"
#include "openral_hal/drop_reason.hpp"
#include "openral_hal/episode.hpp"
#include "openral_hal/node/tick_phases.hpp"
#include "openral_hal/spsc_queue.hpp"
#include "openral_sim/backend.hpp"

namespace openral::hal
{

/// A teleop twist from rt/cmd_vel: accepted (finite, planar, in limits) or refused for `reason`.
/// It travels in its own queue, so a teleop flood never costs policy chunks their slots.
struct CmdVel
{
  BodyTwist twist;
  bool accepted{true};
  DropReason reason{DropReason::kNonFinite};
};

/// A decoded chunk and the source (writer participant, node-local id; 0 = unknown) it came from.
struct SourcedChunk
{
  SourcedChunk() = default;
  SourcedChunk(const AnyChunk & c, std::uint64_t from = 0) noexcept
      : chunk(c), source(from) {}  // NOLINT: implicit
  AnyChunk chunk;
  std::uint64_t source{0};
  std::int64_t queued_ns{0};  ///< CLOCK_MONOTONIC when the reader queued it (TickPhases)
};

/// An episode reset request, checked by the reader: `refused` is kNone and `state` the state to
/// reset to, or `refused` says why not (the tick only acknowledges it).
struct ResetOrder
{
  std::uint64_t request_id{0};
  ResetResult refused{ResetResult::kNone};
  InitialState state;
};

/// The episode fields of HalStatus, kept by the tick across records.
struct EpisodeStatus
{
  std::uint64_t episode_id{0};        ///< resets performed
  std::uint64_t reset_request_id{0};  ///< the last request handled, done or refused
  ResetResult last_result{ResetResult::kNone};
  std::uint64_t resets_refused{0};   ///< refused for any reason, or lost to a full queue
  std::int64_t episode_start_ns{0};  ///< stamp of the episode's first tick
};

/// One received chunk sample, decoded: a typed chunk (with its source) or its refusal.
using InputEvent = std::variant<SourcedChunk, Refusal>;

/// Timing figures of the tick loop [ns]; quantiles refreshed at status rate.
struct TickTiming
{
  std::int64_t lateness_ns{0};
  std::int64_t work_ns{0};
  std::int64_t lateness_p50_ns{0}, lateness_p99_ns{0}, lateness_max_ns{0};
  std::int64_t work_p50_ns{0}, work_p99_ns{0}, work_max_ns{0};
  std::uint64_t overruns{0};
  std::uint64_t missed_ticks{0};
};

/// Everything the publisher needs about one tick.
struct TickRecord
{
  std::uint64_t tick{0};
  sim::Snapshot snapshot;
  std::uint64_t trace_id{0};
  bool watchdog_tripped{true};
  bool cmd_vel_active{false};
  bool publish_status{true};
  AccumulatorCounters counters;
  std::uint64_t active_source{0};     ///< SourceArbiter: the commanding source, 0 = none yet
  std::uint64_t source_takeovers{0};  ///< changes of the commanding source
  EpisodeStatus episode;
  TickTiming timing;
  TickPhases phases;
  std::uint64_t rejected_actions{0};  ///< backend refused the env action
  std::uint64_t diverged_steps{0};    ///< backend restored a non-finite state
  std::uint64_t records_lost{0};      ///< records the publisher could not take in time
  std::uint64_t drop_events_lost{0};  ///< drop events the publisher could not take in time
};

struct DropRecord
{
  std::uint64_t tick{0};
  Refusal refusal;
};

/// Wakes a waiting thread. ring() is sem_post: async-signal-safe, never blocks.
class Doorbell
{
public:
  /// @throws std::system_error if the semaphore cannot be created. Not tick-safe.
  Doorbell()
  {
    if (sem_init(&sem_, 0, 0) != 0) {
      throw std::system_error(errno, std::generic_category(), "sem_init");
    }
  }
  ~Doorbell() { sem_destroy(&sem_); }
  Doorbell(const Doorbell &) = delete;
  Doorbell & operator=(const Doorbell &) = delete;
  /// @note Tick-safe.
  void ring() noexcept { sem_post(&sem_); }
  /// Wait up to `timeout_ns`. @return true if rung. Not tick-safe (blocks).
  bool wait_for(std::int64_t timeout_ns) noexcept;

private:
  sem_t sem_;
};

inline constexpr std::size_t kInputQueueCapacity = 64;
inline constexpr std::size_t kCmdVelQueueCapacity = 32;  ///< latest wins: depth only smooths bursts
inline constexpr std::size_t kRecordQueueCapacity = 256;
inline constexpr std::size_t kDropQueueCapacity = 512;
inline constexpr std::size_t kSourcesGoneCapacity = 16;
inline constexpr std::size_t kResetQueueCapacity = 8;  ///< the reset topic's KEEP_LAST depth

/// All hand-offs of one node; large, so allocate it once (make_unique) at setup.
struct Channels
{
  SpscQueue<InputEvent, kInputQueueCapacity> input;
  std::atomic<std::uint64_t> input_lost{0};  ///< samples the reader could not queue
  SpscQueue<CmdVel, kCmdVelQueueCapacity> cmd_vel;
  std::atomic<std::uint64_t> cmd_vel_lost{0};     ///< cmd_vel samples the reader could not queue
  std::atomic<std::uint64_t> lost_in_transit{0};  ///< samples DDS reports lost before the reader
  std::atomic<std::uint64_t> sequence_gaps{0};    ///< chunks missing from writers' header.seq
  /// Sources whose writers are all gone; a full queue only delays a takeover to command_timeout.
  SpscQueue<std::uint64_t, kSourcesGoneCapacity> sources_gone;
  /// Reset requests; the tick takes one per tick. A full queue is a counted refusal.
  SpscQueue<ResetOrder, kResetQueueCapacity> resets;
  std::atomic<std::uint64_t> resets_lost{0};
  SpscQueue<TickRecord, kRecordQueueCapacity> records;
  SpscQueue<DropRecord, kDropQueueCapacity> drops;
  Doorbell doorbell;        ///< tick → publisher: a record or drop is queued
  Doorbell input_doorbell;  ///< reader → a lockstep tick loop: an input event is queued
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__CHANNELS_HPP_
