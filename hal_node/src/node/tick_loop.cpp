#include "openral_hal/node/tick_loop.hpp"

#include <sys/prctl.h>

#include <algorithm>
#include <atomic>
#include <cstdint>

#include "openral_hal/node/stop_slice.hpp"

namespace openral::hal
{
namespace
{

// Bounded drain: a flood on the input cannot stretch one tick; the rest waits a tick.
constexpr std::size_t kMaxEventsPerTick = kInputQueueCapacity;

template <class... Ts>
struct Overloaded : Ts...
{
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

/// How much the DDS input's monotonic loss counter grew since the tick last looked.
std::uint64_t growth(const std::atomic<std::uint64_t> & counter, std::uint64_t & seen) noexcept
{
  const std::uint64_t now = counter.load(std::memory_order_acquire);
  const std::uint64_t grown = now - seen;
  seen = now;
  return grown;
}

}  // namespace

TickLoop::TickLoop(sim::Backend & backend, const ActionLayout & layout,
                   const AccumulatorConfig & config, Channels & channels,
                   std::uint32_t status_every_ticks)
    : backend_(backend),
      packer_(layout),
      channels_(channels),
      status_every_(status_every_ticks == 0 ? 1 : status_every_ticks),
      accumulator_(std::make_unique<Accumulator>(config)),
      arbiter_(config.command_timeout_ticks),
      event_(std::make_unique<InputEvent>()),
      timer_(backend.period_ns(), 0)
{
  backend_.snapshot(record_.snapshot);
}

void TickLoop::tick(std::int64_t lateness_ns) noexcept
{
  const std::int64_t start = monotonic_now_ns();
  drain_input(nullptr);
  (void)take_reset(true);
  resolve_step_and_record(start, lateness_ns);
}

ResetResult TickLoop::take_reset(bool realtime) noexcept
{
  EpisodeStatus & e = record_.episode;
  // A request the reader could not queue has no id to echo, but it is a refusal all the same.
  e.resets_refused += growth(channels_.resets_lost, resets_lost_seen_);
  ResetOrder order;
  if (!channels_.resets.try_pop(order)) {
    return ResetResult::kNone;
  }
  ResetResult result = order.refused;
  if (result == ResetResult::kNone && !backend_.can_reset()) {
    result = ResetResult::kRefusedUnsupported;
  }
  if (result == ResetResult::kNone && realtime && !accumulator_->watchdog_expired()) {
    result = ResetResult::kRefusedNotHeld;  // never yank a robot that a policy is driving
  }
  if (result == ResetResult::kNone) {
    result = backend_.reset(order.state) ? ResetResult::kDone : ResetResult::kRefusedUnsupported;
  }
  if (result == ResetResult::kDone) {
    accumulator_->begin_episode();
    ++e.episode_id;
    episode_starting_ = true;
  } else {
    ++e.resets_refused;
  }
  e.reset_request_id = order.request_id;
  e.last_result = result;
  reset_answered_ = true;
  return result;
}

void TickLoop::drain_input(LockstepGate * gate) noexcept
{
  Accumulator & acc = *accumulator_;
  // A count of 0 accounts nothing.
  acc.lost_to_full_queue(growth(channels_.input_lost, input_lost_seen_));
  acc.lost_in_transit(growth(channels_.lost_in_transit, lost_in_transit_seen_));
  acc.lost_to_sequence_gap(growth(channels_.sequence_gaps, sequence_gaps_seen_));
  std::uint64_t gone = 0;
  while (channels_.sources_gone.try_pop(gone)) {
    arbiter_.gone(gone);
  }
  const std::int64_t now = gate ? monotonic_now_ns() : 0;
  for (std::size_t n = 0; n < kMaxEventsPerTick && channels_.input.try_pop(*event_); ++n) {
    std::visit(Overloaded{[&](const SourcedChunk & c) {
                            if (!admit_source(c)) return;
                            if (gate) gate->observe(c.chunk, now);
                            acc.offer(c.chunk);
                            record_.phases.input_queued_ns =
                                std::max(record_.phases.input_queued_ns, c.queued_ns);
                          },
                          [&acc](const Refusal & r) { acc.refuse(r); }},
               *event_);
  }
  acc.cmd_vel_lost_to_full_queue(growth(channels_.cmd_vel_lost, cmd_vel_lost_seen_));
  CmdVel teleop;
  for (std::size_t n = 0; n < kCmdVelQueueCapacity && channels_.cmd_vel.try_pop(teleop); ++n) {
    if (teleop.accepted) {
      acc.offer_cmd_vel(teleop.twist);
    } else {
      acc.refuse_cmd_vel(teleop.reason);
    }
  }
}

bool TickLoop::admit_source(const SourcedChunk & c) noexcept
{
  Accumulator & acc = *accumulator_;
  switch (arbiter_.offer(c.source, acc.tick(), acc.counters().last_applied_trace_id)) {
    case SourceVerdict::kActive:
      return true;
    case SourceVerdict::kTakeover:
      acc.restart_trace_order(arbiter_.resumed_trace_id());
      return true;
    case SourceVerdict::kConflict:
      break;
  }
  Refusal why;
  why.reason = DropReason::kSourceConflict;
  why.trace_id = chunk_header(c.chunk).trace_id;
  why.mode = static_cast<std::uint8_t>(chunk_mode(c.chunk));
  why.expected_width = why.received_width = static_cast<std::uint32_t>(chunk_width(c.chunk));
  acc.refuse(why);
  return false;
}

void TickLoop::resolve_step_and_record(std::int64_t start, std::int64_t lateness_ns) noexcept
{
  Accumulator & acc = *accumulator_;
  TickPhases & phases = record_.phases;
  phases.start_ns = start;
  const TickCommand cmd = acc.resolve();
  packer_.pack(cmd, action_);
  phases.step_start_ns = monotonic_now_ns();
  const sim::StepResult stepped = backend_.step(action_);
  phases.step_end_ns = monotonic_now_ns();
  switch (stepped) {
    case sim::StepResult::kOk:
      break;
    case sim::StepResult::kRejectedAction:
      record_.rejected_actions++;
      break;
    case sim::StepResult::kDiverged:
      record_.diverged_steps++;
      break;
  }
  ++ticks_;

  acc.drain_drops([this](const Refusal & r) {
    if (!channels_.drops.try_push(DropRecord{ticks_, r})) {
      record_.drop_events_lost++;
    }
  });

  TickRecord & rec = record_;
  backend_.snapshot(rec.snapshot);
  // An episode's first tick is its first observation: every camera renders it.
  frame_captured_ =
      cameras_ != nullptr && cameras_->capture(ticks_, rec.snapshot.sim_time_ns, episode_starting_);
  rec.tick = ticks_;
  rec.trace_id = cmd.trace_id;
  rec.watchdog_tripped = cmd.watchdog_tripped;
  rec.cmd_vel_active = acc.cmd_vel_active();
  rec.counters = acc.counters();
  rec.active_source = arbiter_.active();
  rec.source_takeovers = arbiter_.takeovers();

  const std::int64_t work = monotonic_now_ns() - start;
  lateness_.add(lateness_ns);
  work_.add(work);
  rec.timing.lateness_ns = lateness_ns;
  rec.timing.work_ns = work;
  rec.timing.overruns = timer_.overruns();
  rec.timing.missed_ticks = timer_.missed();
  rec.publish_status = ticks_ % status_every_ == 0 || reset_answered_;
  reset_answered_ = false;
  if (episode_starting_) {
    rec.episode.episode_start_ns = rec.snapshot.sim_time_ns;
    episode_starting_ = false;
  }
  if (rec.publish_status) {
    rec.timing.lateness_p50_ns = lateness_.quantile(0.5);
    rec.timing.lateness_p99_ns = lateness_.quantile(0.99);
    rec.timing.lateness_max_ns = lateness_.max();
    rec.timing.work_p50_ns = work_.quantile(0.5);
    rec.timing.work_p99_ns = work_.quantile(0.99);
    rec.timing.work_max_ns = work_.max();
  }
  phases.record_queued_ns = monotonic_now_ns();
  if (!channels_.records.try_push(rec)) {
    rec.records_lost++;
  }
  channels_.doorbell.ring();
  phases.input_queued_ns = 0;  // lockstep drains several times per tick: reset only here
}

void TickLoop::run(const std::atomic<bool> & stop, std::uint64_t max_ticks) noexcept
{
  // At slow rates the wait is sliced so a stop request is seen within kStopSliceNs.
  // A normal thread's sleeps may end up to its timer slack late (50 us by default), and every
  // command waits for the tick: ask for the tightest wake-up (SCHED_FIFO ignores the slack).
  (void)prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  timer_.restart(monotonic_now_ns());
  while (!stop.load(std::memory_order_acquire) && (max_ticks == 0 || ticks_ < max_ticks)) {
    while (timer_.deadline_ns() - monotonic_now_ns() > kStopSliceNs &&
           !stop.load(std::memory_order_acquire)) {
      sleep_until_ns(monotonic_now_ns() + kStopSliceNs);
    }
    if (stop.load(std::memory_order_acquire)) {
      break;
    }
    record_.phases.deadline_ns = timer_.deadline_ns();
    const std::int64_t late = timer_.wait();
    tick(late);
    (void)timer_.advance(monotonic_now_ns());
  }
}

}  // namespace openral::hal
