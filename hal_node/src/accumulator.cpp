#include "openral_hal/accumulator.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include "openral_hal/config_error.hpp"

namespace openral::hal
{
namespace
{

constexpr std::uint8_t bit(Mode mode) noexcept
{
  return static_cast<std::uint8_t>(1U << mode_index(mode));
}

}  // namespace

void AccumulatorConfig::validate() const
{
  if (pending_capacity < 1 || pending_capacity > kMaxPendingTraces) {
    throw ConfigError("accumulator: field 'pending_capacity': expected 1.." +
                      std::to_string(kMaxPendingTraces) + ", got " +
                      std::to_string(pending_capacity));
  }
  if (command_timeout_ticks < 1) {
    throw ConfigError("accumulator: field 'command_timeout': expected at least one tick");
  }
}

bool AccumulatorCounters::conserved() const noexcept
{
  const std::uint64_t dropped_total =
      std::accumulate(dropped.begin(), dropped.end(), std::uint64_t{0});
  return received == applied + pending + dropped_total;
}

bool CmdVelCounters::conserved() const noexcept
{
  return received == applied + std::accumulate(dropped.begin(), dropped.end(), std::uint64_t{0});
}

std::size_t Accumulator::Trace::present() const noexcept
{
  std::size_t n = 0;
  for (std::size_t i = 0; i < kModeCount; ++i) {
    n += (modes >> i) & 1U;
  }
  return n;
}

Accumulator::Accumulator(const AccumulatorConfig & config) : config_(config) { config_.validate(); }

void Accumulator::drop(DropReason reason, const Refusal & what) noexcept
{
  counters_.dropped[static_cast<std::size_t>(reason)]++;
  if (drop_count_ < drops_.size()) {
    drops_[drop_count_] = what;
    drops_[drop_count_].reason = reason;
    ++drop_count_;
  } else {
    counters_.drop_events_lost++;
  }
}

void Accumulator::drop_trace(std::size_t slot, DropReason reason) noexcept
{
  Trace & t = pending_[slot];
  for (std::size_t m = 0; m < kModeCount; ++m) {
    if ((t.modes >> m) & 1U) {
      counters_.pending--;
      drop(reason, refusal_of(t.chunks[m], reason));
    }
  }
  // Slots are unordered: move the last one into the hole.
  pending_[slot] = pending_[pending_count_ - 1];
  --pending_count_;
}

void Accumulator::refuse(const Refusal & refusal) noexcept
{
  counters_.received++;
  drop(refusal.reason, refusal);
}

void Accumulator::lost(DropReason reason, std::uint64_t count) noexcept
{
  // What `count` refuse() calls would do, in time bounded by the drop-event buffer rather than
  // by the loss: a writer flooding flat out loses far more chunks per tick than the buffer holds
  // (SEQUENCE_GAP; the flood benchmark, docs/benchmarks.md).
  counters_.received += count;
  counters_.dropped[static_cast<std::size_t>(reason)] += count;
  const std::uint64_t events = std::min<std::uint64_t>(count, drops_.size() - drop_count_);
  for (std::uint64_t i = 0; i < events; ++i) {
    drops_[drop_count_] = Refusal{};
    drops_[drop_count_].reason = reason;
    ++drop_count_;
  }
  counters_.drop_events_lost += count - events;
}

void Accumulator::refuse_cmd_vel(DropReason reason) noexcept
{
  counters_.cmd_vel.received++;
  counters_.cmd_vel.dropped[static_cast<std::size_t>(reason)]++;
}

void Accumulator::cmd_vel_lost_to_full_queue(std::uint64_t count) noexcept
{
  counters_.cmd_vel.received += count;
  counters_.cmd_vel.dropped[static_cast<std::size_t>(DropReason::kQueueFull)] += count;
}

void Accumulator::restart_trace_order(std::uint64_t last_applied) noexcept
{
  for (std::size_t i = pending_count_; i-- > 0;) {
    drop_trace(i, DropReason::kSuperseded);
  }
  counters_.last_applied_trace_id = last_applied;
}

void Accumulator::begin_episode() noexcept
{
  for (std::size_t i = pending_count_; i-- > 0;) {
    drop_trace(i, DropReason::kEpisodeReset);
  }
  // What the last episode left must not steer the next: the same requests and traces have to
  // give the same episode whatever came before.
  has_active_ = false;
  gripper_opening_ = 0.0;
  gripper_commanded_ = false;
  joints_ = JointTarget{};
  cmd_vel_ = BodyTwist{};
  has_cmd_vel_ = false;
  cmd_vel_active_ = false;
  ever_commanded_ = false;
  watchdog_forced_ = false;
}

void Accumulator::offer_cmd_vel(const BodyTwist & twist) noexcept
{
  counters_.cmd_vel.received++;
  counters_.cmd_vel.applied++;
  cmd_vel_ = BodyTwist{};
  cmd_vel_.twist[0] = twist.twist[0];
  cmd_vel_.twist[1] = twist.twist[1];
  cmd_vel_.twist[5] = twist.twist[5];
  has_cmd_vel_ = true;
  cmd_vel_tick_ = tick_;
}

void Accumulator::offer(const AnyChunk & chunk) noexcept
{
  counters_.received++;
  const ChunkHeader & h = chunk_header(chunk);
  const Mode mode = chunk_mode(chunk);
  const std::size_t horizon = std::visit([](const auto & c) { return c.horizon; }, chunk);
  if (horizon < 1 || horizon > kMaxHorizon) {
    // A second check for a different layer: offer() takes any AnyChunk, and the bindings hand
    // it Python's chunks without the decoder. Past kMaxHorizon a row would be read beyond the
    // chunk's array; a chunk from the node's decoder never fails here.
    drop(DropReason::kBadHorizon, refusal_of(chunk, DropReason::kBadHorizon));
    return;
  }
  if (h.trace_id <= counters_.last_applied_trace_id) {
    drop(DropReason::kStale, refusal_of(chunk, DropReason::kStale));
    return;
  }
  std::size_t slot = 0;
  while (slot < pending_count_ && pending_[slot].trace_id != h.trace_id) {
    ++slot;
  }
  if (slot < pending_count_) {
    Trace & t = pending_[slot];
    if (t.chunk_count != h.chunk_count || t.stamp_ns != h.stamp_ns) {
      drop(DropReason::kInconsistent, refusal_of(chunk, DropReason::kInconsistent));
      return;
    }
    if (t.modes & bit(mode)) {
      drop(DropReason::kDuplicate, refusal_of(chunk, DropReason::kDuplicate));
      return;
    }
    if (t.present() >= t.chunk_count) {  // a mode more than the trace announced
      drop(DropReason::kInconsistent, refusal_of(chunk, DropReason::kInconsistent));
      return;
    }
    t.chunks[mode_index(mode)] = chunk;
    t.modes |= bit(mode);
    counters_.pending++;
    return;
  }
  if (pending_count_ == config_.pending_capacity) {
    std::size_t oldest = 0;
    for (std::size_t i = 1; i < pending_count_; ++i) {
      if (pending_[i].trace_id < pending_[oldest].trace_id) {
        oldest = i;
      }
    }
    if (h.trace_id < pending_[oldest].trace_id) {
      // The newcomer is the oldest of all: it goes, or it could later beat a newer trace.
      drop(DropReason::kOverflow, refusal_of(chunk, DropReason::kOverflow));
      return;
    }
    drop_trace(oldest, DropReason::kOverflow);
  }
  Trace & t = pending_[pending_count_++];
  t.trace_id = h.trace_id;
  t.chunk_count = h.chunk_count;
  t.stamp_ns = h.stamp_ns;
  t.first_tick = tick_;
  t.modes = bit(mode);
  t.chunks[mode_index(mode)] = chunk;
  counters_.pending++;
}

void Accumulator::take(std::size_t slot) noexcept
{
  const Trace & t = pending_[slot];
  const std::size_t n = t.present();
  counters_.applied += n;
  counters_.pending -= n;
  if (n < t.chunk_count) {
    counters_.partial_flushes++;
  }
  counters_.traces_taken++;
  counters_.last_applied_trace_id = t.trace_id;

  const auto has = [&t](Mode m) { return (t.modes & bit(m)) != 0; };
  const std::size_t joint_width =
      has(Mode::kJointPosition) ? chunk_width(t.chunks[mode_index(Mode::kJointPosition)]) : 0;
  if (joint_width > 0) {
    joints_.arm = true;
    if (joint_width >= 10) {
      joints_.base = true;
    }
  } else if (has(Mode::kCartesianDelta)) {
    joints_.arm = false;
  }
  if (joint_width > 0 || has(Mode::kCartesianDelta)) {
    joints_.hold_arm = false;  // an arm surface ends a watchdog hold
  }
  if (has(Mode::kBodyTwist) && joint_width < 10) {
    joints_.base = false;
  }

  active_ = t;
  has_active_ = true;
  active_since_ = tick_;
  ever_commanded_ = true;
  last_command_tick_ = tick_;
  watchdog_forced_ = false;

  pending_[slot] = pending_[pending_count_ - 1];
  --pending_count_;
}

void Accumulator::apply_rows(TickCommand & cmd) noexcept
{
  const std::uint64_t k = tick_ - active_since_;
  const auto held_row = [k](std::size_t horizon) {
    return std::min<std::uint64_t>(k, horizon - 1);
  };
  for (std::size_t m = 0; m < kModeCount; ++m) {
    if (((active_.modes >> m) & 1U) == 0) {
      continue;
    }
    std::visit(
        [&](const auto & c) {
          using Row = typename std::decay_t<decltype(c)>::RowType;
          if constexpr (std::is_same_v<Row, CartesianDelta>) {
            if (k < c.horizon) cmd.cartesian = c.rows[k];
          } else if constexpr (std::is_same_v<Row, BodyTwist>) {
            if (k < c.horizon) cmd.base_twist = c.rows[k];
          } else if constexpr (std::is_same_v<Row, GripperPosition>) {
            gripper_opening_ = c.rows[held_row(c.horizon)].opening;
            gripper_commanded_ = true;
          } else {
            const auto & q = c.rows[held_row(c.horizon)].q;
            const std::size_t first = q.size() == 7 ? 3 : 0;
            for (std::size_t i = 0; i < q.size(); ++i) {
              joints_.q[first + i] = q[i];
            }
            if (q.size() == kJointCount) {
              gripper_opening_ = q[kJointCount - 1];
              gripper_commanded_ = true;
            }
          }
        },
        active_.chunks[m]);
  }
}

TickCommand Accumulator::resolve() noexcept
{
  std::uint64_t newest_pending = 0;
  for (std::size_t i = 0; i < pending_count_; ++i) {
    newest_pending = std::max(newest_pending, pending_[i].trace_id);
  }
  std::uint64_t take_id = 0;
  for (std::size_t i = 0; i < pending_count_; ++i) {
    const Trace & t = pending_[i];
    const bool ready = t.present() >= t.chunk_count || t.trace_id < newest_pending ||
                       tick_ - t.first_tick >= config_.max_wait_ticks;
    if (ready && t.trace_id > take_id) {
      take_id = t.trace_id;
    }
  }
  if (take_id != 0) {
    // Older traces can never be taken once a newer one is applied: drop them now, newest first
    // so slot moves never skip one.
    for (std::size_t i = pending_count_; i-- > 0;) {
      if (pending_[i].trace_id < take_id) {
        drop_trace(i, DropReason::kSuperseded);
      }
    }
    std::size_t slot = 0;
    while (pending_[slot].trace_id != take_id) {
      ++slot;
    }
    take(slot);
  }

  if (watchdog_expired()) {
    retire_for_watchdog();
  }

  TickCommand cmd;
  if (has_active_) {
    apply_rows(cmd);
    cmd.trace_id = active_.trace_id;
  }
  cmd.gripper_commanded = gripper_commanded_;
  cmd.gripper_opening = gripper_opening_;
  cmd.watchdog_tripped = watchdog_expired();

  cmd_vel_active_ = has_cmd_vel_ && tick_ - cmd_vel_tick_ < config_.cmd_vel_timeout_ticks;
  if (cmd_vel_active_) {
    // Teleop takes the base for good: a stale pose target must not pull it back on expiry.
    joints_.base = false;
    cmd.base_twist = cmd_vel_;
  }
  cmd.joints = joints_;
  ++tick_;
  return cmd;
}

bool Accumulator::watchdog_expired() const noexcept
{
  // trip_watchdog() (lockstep's wall-clock silence) holds until the next trace is taken.
  return !ever_commanded_ || watchdog_forced_ ||
         tick_ - last_command_tick_ >= config_.command_timeout_ticks;
}

void Accumulator::retire_for_watchdog() noexcept
{
  // No rows of the old trace ever again (a later cmd_vel or gripper trace must not resume
  // them); the arm holds where it is, the base stops. The gripper target is kept on purpose.
  has_active_ = false;
  joints_.hold_arm = true;
  joints_.base = false;
}

}  // namespace openral::hal
