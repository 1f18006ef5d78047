#include "openral_hal/source_arbiter.hpp"

namespace openral::hal
{

SourceVerdict SourceArbiter::offer(std::uint64_t source, std::uint64_t tick,
                                   std::uint64_t outgoing_last_trace) noexcept
{
  if (has_active_ && source == active_) {
    last_seen_tick_ = tick;
    return SourceVerdict::kActive;
  }
  const bool silent = tick - last_seen_tick_ >= timeout_;
  if (has_active_ && !active_gone_ && !silent) {
    return SourceVerdict::kConflict;
  }
  if (has_active_) {
    remember(active_, outgoing_last_trace);
    ++takeovers_;
  }
  has_active_ = true;
  active_gone_ = false;
  active_ = source;
  last_seen_tick_ = tick;
  resumed_ = recall(source);
  return SourceVerdict::kTakeover;
}

void SourceArbiter::gone(std::uint64_t source) noexcept
{
  if (has_active_ && source == active_) {
    active_gone_ = true;
  }
}

void SourceArbiter::remember(std::uint64_t source, std::uint64_t last_trace) noexcept
{
  for (Memory & m : memory_) {
    if (m.source == source) {
      m.last_trace = last_trace;
      return;
    }
  }
  memory_[next_memory_] = Memory{source, last_trace};
  next_memory_ = (next_memory_ + 1) % memory_.size();
}

std::uint64_t SourceArbiter::recall(std::uint64_t source) const noexcept
{
  for (const Memory & m : memory_) {
    if (m.source == source && m.last_trace != 0) {
      return m.last_trace;
    }
  }
  return 0;
}

}  // namespace openral::hal
