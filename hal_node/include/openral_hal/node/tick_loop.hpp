#ifndef OPENRAL_HAL__NODE__TICK_LOOP_HPP_
#define OPENRAL_HAL__NODE__TICK_LOOP_HPP_

/// @file
/// The real-time tick: drain the input queue → accumulator → packer → exactly one
/// Backend::step() → snapshot → hand-off to the publisher. Never calls DDS, never allocates,
/// never blocks on a lock, never throws; the periodic loop around it sleeps to absolute
/// deadlines and counts overruns.

#include <atomic>
#include <cstdint>
#include <memory>

#include "openral_hal/accumulator.hpp"
#include "openral_hal/deadline_timer.hpp"
#include "openral_hal/lockstep_gate.hpp"
#include "openral_hal/node/camera_feed.hpp"
#include "openral_hal/node/channels.hpp"
#include "openral_hal/packer.hpp"
#include "openral_hal/source_arbiter.hpp"
#include "openral_hal/timing_histogram.hpp"
#include "openral_sim/backend.hpp"

namespace openral::hal
{

class TickLoop
{
public:
  /// Setup: builds the accumulator and packer. @throws ConfigError. Not tick-safe.
  TickLoop(sim::Backend & backend, const ActionLayout & layout, const AccumulatorConfig & config,
           Channels & channels, std::uint32_t status_every_ticks = 1);

  /// One tick. `lateness_ns` is how late the wake-up was. A queued reset request is handled
  /// first, under the real-time rule (performed only while the watchdog holds). Tick-safe.
  void tick(std::int64_t lateness_ns) noexcept;

  /// Periodic loop on CLOCK_MONOTONIC until `stop` or `max_ticks` ticks (0 = unbounded); sets
  /// the calling thread's timer slack to 1 ns (PR_SET_TIMERSLACK) so wake-ups are not 50 us late.
  /// Tick-safe once started (the loop itself only sleeps and ticks).
  void run(const std::atomic<bool> & stop, std::uint64_t max_ticks) noexcept;

  /// Setup: run() busy-waits the last `spin_ns` before each deadline (DeadlineTimer), trading that
  /// much CPU per tick for a wake-up within a clock read of the deadline. 0 = sleep only.
  void set_spin_ns(std::int64_t spin_ns) noexcept { timer_.set_spin_ns(spin_ns); }
  /// Setup: after each tick's snapshot, hand the state to `feed` when a camera is due (nullptr =
  /// no cameras). A lockstep loop then waits for that tick's frames before the next trace.
  void set_camera_feed(CameraFeed * feed) noexcept { cameras_ = feed; }

  /// Lockstep loop (sim backends only, hal_node/src/node/lockstep_loop.cpp): ticks when
  /// LockstepGate says so, never on the wall clock. NOT real-time: it blocks on the input
  /// doorbell (sem_clockwait, 100 ms slices) and logs once per watchdog silence.
  void run_lockstep(const std::atomic<bool> & stop, std::uint64_t max_ticks,
                    const LockstepConfig & config) noexcept;

  const Accumulator & accumulator() const noexcept { return *accumulator_; }
  const TickRecord & last_record() const noexcept { return record_; }
  std::uint64_t ticks() const noexcept { return ticks_; }

private:
  /// Queue → accumulator, showing each chunk to `gate` if there is one. Tick-safe.
  void drain_input(LockstepGate * gate) noexcept;
  /// Take one queued reset request and perform or refuse it; `realtime`: refused NOT_HELD unless
  /// the watchdog holds. Performed: the backend is in the new episode's initial state and the
  /// accumulator cleared, so the next resolve_step_and_record is the episode's first tick.
  /// @return kNone if nothing was queued, else the result acknowledged. Tick-safe.
  [[nodiscard]] ResetResult take_reset(bool realtime) noexcept;
  /// Source arbitration of one chunk; a refused one is counted SOURCE_CONFLICT. Tick-safe.
  [[nodiscard]] bool admit_source(const SourcedChunk & c) noexcept;
  /// accumulator → packer → one step → snapshot → hand-off; `start` = when the tick began.
  /// Tick-safe.
  void resolve_step_and_record(std::int64_t start, std::int64_t lateness_ns) noexcept;

  sim::Backend & backend_;
  Packer packer_;
  Channels & channels_;
  std::uint32_t status_every_;
  std::unique_ptr<Accumulator> accumulator_;
  SourceArbiter arbiter_;
  std::unique_ptr<InputEvent> event_;  // scratch: too big for a comfortable stack frame
  EnvAction action_{};
  TickRecord record_{};
  TimingHistogram lateness_;
  TimingHistogram work_;
  std::uint64_t ticks_{0};
  std::uint64_t input_lost_seen_{0};
  std::uint64_t cmd_vel_lost_seen_{0};
  std::uint64_t lost_in_transit_seen_{0};
  std::uint64_t sequence_gaps_seen_{0};
  std::uint64_t resets_lost_seen_{0};
  bool episode_starting_{false};  ///< the next record is an episode's first tick
  bool reset_answered_{false};    ///< the next record acknowledges a request: publish its status
  DeadlineTimer timer_;           // owned here so every tick record carries its overrun counts
  CameraFeed * cameras_{nullptr};
  bool frame_captured_{false};  // the last tick handed a state to the cameras
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__TICK_LOOP_HPP_
