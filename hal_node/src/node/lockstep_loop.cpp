// TickLoop::run_lockstep: the tick thread of a lockstep node (docs/design.md §10). Each tick is the
// normal one (TickLoop::resolve_step_and_record); only what starts it differs from TickLoop::run.
#include <spdlog/spdlog.h>

#include <algorithm>

#include "openral_hal/node/stop_slice.hpp"
#include "openral_hal/node/tick_loop.hpp"

namespace openral::hal
{

void TickLoop::run_lockstep(const std::atomic<bool> & stop, std::uint64_t max_ticks,
                            const LockstepConfig & config) noexcept
{
  // Bounds how long a stop request waits.
  constexpr std::int64_t kSlice = kStopSliceNs;
  // How often the tick-0 state is re-sent until the first trace: a policy that has just matched
  // waits this long at most for a state to act on, twice for the copy after it (OpenRalEnv's
  // start), so it is a start-up time of every env; 40 Hz of idle state is cheap. Its images
  // are rendered again only once a slice: a render can take longer than the state's period,
  // and a frame superseded before it is out counts as skipped.
  constexpr std::int64_t kInitialResendNs = 25'000'000;
  LockstepGate gate(config);
  bool in_watchdog_episode = false;  // logged once per episode
  std::int64_t last_initial_ns = 0;
  std::int64_t last_initial_frames_ns = 0;
  while (!stop.load(std::memory_order_acquire) && (max_ticks == 0 || ticks_ < max_ticks)) {
    drain_input(&gate);
    const ResetResult reset = take_reset(false);
    if (reset == ResetResult::kDone) {
      // The episode's first tick runs at once, with the hold command; the next trace drives
      // its second.
      gate.restart(accumulator_->counters().last_applied_trace_id);
      resolve_step_and_record(monotonic_now_ns(), 0);
      if (frame_captured_) cameras_->wait_published(ticks_, stop);
      continue;
    }
    if (reset != ResetResult::kNone) {
      // A refusal moves nothing, so no tick: the last record goes out again with the answer.
      record_.publish_status = true;
      reset_answered_ = false;
      if (channels_.records.try_push(record_)) channels_.doorbell.ring();
    }
    const std::int64_t now = monotonic_now_ns();
    const LockstepWake wake = gate.decide(now);
    if (wake == LockstepWake::kWait) {
      if (ticks_ == 0 && now - last_initial_ns >= kInitialResendNs) {
        // Nothing moves before the first trace, but a policy needs the initial state to
        // compute it: re-send tick 0's record (the same stamp) until then.
        if (channels_.records.try_push(record_)) channels_.doorbell.ring();
        if (cameras_ != nullptr && now - last_initial_frames_ns >= kSlice) {
          (void)cameras_->capture(0, record_.snapshot.sim_time_ns);
          last_initial_frames_ns = now;
        }
        last_initial_ns = now;
      }
      const std::int64_t until = std::min(
          gate.next_expiry_ns(), ticks_ == 0 ? last_initial_ns + kInitialResendNs : now + kSlice);
      (void)channels_.input_doorbell.wait_for(std::max<std::int64_t>(until - now, 0));
      continue;
    }
    if (wake == LockstepWake::kWatchdog) {
      accumulator_->trip_watchdog();
      if (!in_watchdog_episode) {
        spdlog::warn(
            "lockstep: no trace for {:.3f} s of wall time: stepping with the watchdog command "
            "(base stops, arm holds) every {:.3f} s until a trace arrives",
            static_cast<double>(config.command_timeout_ns) * 1e-9,
            static_cast<double>(config.command_timeout_ns) * 1e-9);
      }
      in_watchdog_episode = true;
    } else if (in_watchdog_episode) {
      spdlog::info("lockstep: traces again after the watchdog, at tick {}", ticks_);
      in_watchdog_episode = false;
    }
    resolve_step_and_record(now, 0);
    // The policy sees the image of the state it acts on: tick k's frames are out before tick
    // k+1's trace is taken.
    if (frame_captured_) cameras_->wait_published(ticks_, stop);
    gate.ticked(accumulator_->counters().last_applied_trace_id, monotonic_now_ns());
  }
}

}  // namespace openral::hal
