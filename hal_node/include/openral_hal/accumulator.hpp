#ifndef OPENRAL_HAL__ACCUMULATOR_HPP_
#define OPENRAL_HAL__ACCUMULATOR_HPP_

/// @file
/// Trace-id accumulator (docs/design.md §5): the typed chunks of one policy action, sharing a
/// trace_id, become one merged TickCommand; exactly one command per tick however many chunks
/// arrived. A plain class: no DDS, no threads, no clock — time is the tick index, so every
/// rule is deterministic and unit-testable.
///
/// Rules, in the order they are applied:
/// - offer(): horizon outside 1..64 → BAD_HORIZON; trace_id <= last applied → STALE;
///   chunk_count or stamp differing from the trace's first chunk → INCONSISTENT; a (trace,
///   mode) seen twice → DUPLICATE; more modes than chunk_count → INCONSISTENT; a new trace with
///   `pending_capacity` traces already pending evicts the oldest pending trace, or is itself
///   dropped if it is older than all of them → OVERFLOW.
/// - resolve(): a pending trace is ready when complete (chunk_count distinct modes), when a
///   newer trace has a chunk pending, or when it has waited max_wait_ticks. The newest ready
///   trace is taken (partial ones are counted in partial_flushes); older pending traces are
///   dropped SUPERSEDED. A taken trace replaces whatever rows were left (receding horizon).
/// - Row k of each chunk drives the k-th tick after the take. Exhausted or absent surfaces:
///   OSC delta and base twist zero, gripper and joint targets hold.
/// - Arm and base belong to the surface that last commanded them: CARTESIAN_DELTA puts the
///   arm in OSC, JOINT_POSITION in joint servo (JOINT_POSITION wins inside one trace);
///   BODY_TWIST / cmd_vel put the base in velocity mode, 10/11-wide joint rows in pose servo.
/// - cmd_vel: latest wins, overrides the policy's base surface while younger than
///   cmd_vel_timeout_ticks, and releases any base pose target for good. It is a teleop input
///   beside the chunks: its own counters (CmdVelCounters), outside the chunk identity.
/// - Watchdog (watchdog_expired(), the one place that decides it): no policy trace taken for
///   command_timeout_ticks, or none ever. Then the active trace is RETIRED — no further rows
///   of it, ever — the arm holds where it is (JointTarget::hold_arm: the measured position),
///   the gripper holds its last target (so a grasp keeps squeezing), the base stops (zero
///   twist, pose target released). Only a new policy trace clears it; the arm leaves the hold
///   when a trace commands an arm surface. cmd_vel never clears it and never revives rows: it
///   drives the base alone, while fresh, tripped or not. So a long-horizon policy must send a
///   new trace at least every command_timeout; rows beyond that are cut.
/// - begin_episode() (an episode reset): every pending chunk is dropped EPISODE_RESET, the
///   active trace retired, held targets and cmd_vel forgotten; the watchdog holds as before any
///   trace. Counters and trace order carry on, so conservation spans episodes.
/// - Conservation: received == applied + pending + Σ dropped, always; and for cmd_vel
///   cmd_vel.received == cmd_vel.applied + Σ cmd_vel.dropped.

#include <array>
#include <cstddef>
#include <cstdint>

#include "openral_hal/commands.hpp"
#include "openral_hal/drop_reason.hpp"
#include "openral_hal/tick_command.hpp"

namespace openral::hal
{

inline constexpr std::size_t kMaxPendingTraces = 16;
inline constexpr std::size_t kMaxDropEventsPerTick = 128;

struct AccumulatorConfig
{
  std::uint32_t max_wait_ticks{1};  ///< partial traces wait at most this long
  std::uint32_t cmd_vel_timeout_ticks{10};
  std::uint32_t command_timeout_ticks{20};
  std::size_t pending_capacity{8};  ///< 1..kMaxPendingTraces

  /// @throws ConfigError naming the field. Not tick-safe.
  void validate() const;
};

/// rt/cmd_vel accounting, separate from the chunks: applied = accepted as the latest twist.
struct CmdVelCounters
{
  std::uint64_t received{0};  ///< taken from DDS (accepted, refused, or lost to a full queue)
  std::uint64_t applied{0};
  DropCounters dropped{};  ///< NON_FINITE, OUT_OF_RANGE, NON_PLANAR_TWIST, QUEUE_FULL

  /// @return true when received == applied + Σ dropped. Tick-safe.
  bool conserved() const noexcept;
};

struct AccumulatorCounters
{
  std::uint64_t received{0};  ///< chunks offered, refused at decode, or lost to a full queue
  std::uint64_t applied{0};   ///< chunks of taken traces
  std::uint64_t pending{0};   ///< chunks waiting in pending traces
  DropCounters dropped{};
  std::uint64_t partial_flushes{0};
  std::uint64_t traces_taken{0};
  CmdVelCounters cmd_vel;
  std::uint64_t drop_events_lost{0};  ///< refusals counted but beyond the per-tick event buffer
  std::uint64_t last_applied_trace_id{0};

  /// @return true when received == applied + pending + Σ dropped. Tick-safe.
  bool conserved() const noexcept;
};

class Accumulator
{
public:
  /// @throws ConfigError on a bad config. Not tick-safe (the object is large: allocate once).
  explicit Accumulator(const AccumulatorConfig & config);

  /// Take in a validated chunk during the current tick. Refusals are counted and queued as
  /// drop events. Tick-safe.
  void offer(const AnyChunk & chunk) noexcept;
  /// Account a chunk refused before the accumulator (decoder). Tick-safe.
  void refuse(const Refusal & refusal) noexcept;
  /// Account `count` chunks lost because the input queue was full. Tick-safe.
  void lost_to_full_queue(std::uint64_t count) noexcept { lost(DropReason::kQueueFull, count); }
  /// Account `count` chunks a writer sent that DDS reports never reached the reader. Tick-safe.
  void lost_in_transit(std::uint64_t count) noexcept { lost(DropReason::kLostInTransit, count); }
  /// Account `count` chunks missing from a writer's header.seq numbering. Tick-safe.
  void lost_to_sequence_gap(std::uint64_t count) noexcept { lost(DropReason::kSequenceGap, count); }
  /// A new command source took over (SourceArbiter): trace order restarts after `last_applied`
  /// (that source's own last applied trace, 0 if none), and the previous source's pending
  /// traces are dropped SUPERSEDED so no trace mixes two sources. Held targets and the rows left
  /// of the active trace stay until the new source's first trace is taken. Tick-safe.
  void restart_trace_order(std::uint64_t last_applied) noexcept;
  /// Latest-wins teleop base twist (only vx, vy, wz are used). Tick-safe.
  void offer_cmd_vel(const BodyTwist & twist) noexcept;
  /// Account a cmd_vel refused by the decoder (its own counters, no drop event). Tick-safe.
  void refuse_cmd_vel(DropReason reason) noexcept;
  /// Account `count` cmd_vel lost to a full teleop queue. Tick-safe.
  void cmd_vel_lost_to_full_queue(std::uint64_t count) noexcept;

  /// An episode reset between ticks: pending chunks are dropped EPISODE_RESET (counted, with
  /// drop events), the active trace and every held target (gripper, joints, cmd_vel) are
  /// forgotten, and the watchdog holds until the episode's first trace, as in a fresh
  /// accumulator. The counters and the last applied trace id are kept. Tick-safe.
  void begin_episode() noexcept;

  /// Resolve this tick's command and advance to the next tick. Tick-safe.
  [[nodiscard]] TickCommand resolve() noexcept;

  /// Lockstep's wall-clock watchdog: from the next resolve() on, the watchdog has tripped as if
  /// command_timeout had passed (the active trace is retired, base stops, arm holds,
  /// `watchdog_tripped`) until a new trace is taken; a trace taken by that very resolve() wins.
  /// Tick-safe.
  void trip_watchdog() noexcept { watchdog_forced_ = true; }

  /// Hand each drop event of this tick to `sink(const Refusal&)`, then forget them.
  /// Template callable, no std::function: tick-safe if `sink` is.
  template <typename Sink>
  void drain_drops(Sink && sink) noexcept
  {
    for (std::size_t i = 0; i < drop_count_; ++i) {
      sink(drops_[i]);
    }
    drop_count_ = 0;
  }

  const AccumulatorCounters & counters() const noexcept { return counters_; }
  std::uint64_t tick() const noexcept { return tick_; }
  bool cmd_vel_active() const noexcept { return cmd_vel_active_; }
  /// The watchdog rule: no policy trace taken for command_timeout_ticks (or none ever).
  /// Evaluated for the tick resolve() is about to run. Tick-safe.
  bool watchdog_expired() const noexcept;
  std::size_t pending_traces() const noexcept { return pending_count_; }

private:
  struct Trace
  {
    std::uint64_t trace_id{0};
    std::uint8_t chunk_count{0};
    std::int64_t stamp_ns{0};
    std::uint64_t first_tick{0};
    std::uint8_t modes{0};  ///< bit per mode_index
    std::array<AnyChunk, kModeCount> chunks{};
    std::size_t present() const noexcept;
  };

  void drop(DropReason reason, const Refusal & what) noexcept;
  void lost(DropReason reason, std::uint64_t count) noexcept;
  void drop_trace(std::size_t slot, DropReason reason) noexcept;
  void take(std::size_t slot) noexcept;
  void apply_rows(TickCommand & cmd) noexcept;
  void retire_for_watchdog() noexcept;

  AccumulatorConfig config_;
  AccumulatorCounters counters_;
  std::uint64_t tick_{0};

  std::array<Trace, kMaxPendingTraces> pending_{};
  std::size_t pending_count_{0};

  Trace active_{};
  bool has_active_{false};
  std::uint64_t active_since_{0};

  // Held state (survives traces).
  double gripper_opening_{0.0};
  bool gripper_commanded_{false};
  JointTarget joints_{};

  BodyTwist cmd_vel_{};
  bool has_cmd_vel_{false};
  bool cmd_vel_active_{false};
  std::uint64_t cmd_vel_tick_{0};
  bool ever_commanded_{false};
  std::uint64_t last_command_tick_{0};
  bool watchdog_forced_{false};  ///< trip_watchdog(), cleared by the next trace taken

  std::array<Refusal, kMaxDropEventsPerTick> drops_{};
  std::size_t drop_count_{0};
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__ACCUMULATOR_HPP_
