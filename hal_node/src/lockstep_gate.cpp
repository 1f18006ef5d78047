#include "openral_hal/lockstep_gate.hpp"

#include <bitset>

namespace openral::hal
{

void LockstepGate::observe(const AnyChunk & chunk, std::int64_t now_ns) noexcept
{
  const ChunkHeader & h = chunk_header(chunk);
  if (h.trace_id <= last_applied_ || h.trace_id < pending_id_) {
    return;  // stale, or an older trace the accumulator flushes or supersedes on its own
  }
  if (h.trace_id > pending_id_) {
    pending_id_ = h.trace_id;
    chunk_count_ = h.chunk_count;
    modes_ = 0;
    first_chunk_ns_ = now_ns;
  }
  if (h.chunk_count == chunk_count_) {  // the accumulator refuses the others INCONSISTENT
    modes_ |= static_cast<std::uint8_t>(1U << mode_index(chunk_mode(chunk)));
  }
}

LockstepWake LockstepGate::decide(std::int64_t now_ns) const noexcept
{
  if (pending_id_ != 0) {
    if (std::bitset<8>(modes_).count() >= chunk_count_) return LockstepWake::kTrace;
    return now_ns >= first_chunk_ns_ + config_.max_wait_ns ? LockstepWake::kMaxWait
                                                           : LockstepWake::kWait;
  }
  return now_ns >= next_expiry_ns() ? LockstepWake::kWatchdog : LockstepWake::kWait;
}

std::int64_t LockstepGate::next_expiry_ns() const noexcept
{
  if (pending_id_ != 0) return first_chunk_ns_ + config_.max_wait_ns;
  return armed_ && config_.command_timeout_ns > 0 ? last_tick_ns_ + config_.command_timeout_ns
                                                  : kNever;
}

void LockstepGate::ticked(std::uint64_t last_applied_trace_id, std::int64_t now_ns) noexcept
{
  last_applied_ = last_applied_trace_id;
  if (pending_id_ <= last_applied_) pending_id_ = 0;
  armed_ = armed_ || last_applied_ != 0;
  last_tick_ns_ = now_ns;
}

void LockstepGate::restart(std::uint64_t last_applied_trace_id) noexcept
{
  last_applied_ = last_applied_trace_id;
  pending_id_ = 0;
  modes_ = 0;
  armed_ = false;
}

}  // namespace openral::hal
