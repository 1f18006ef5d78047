#ifndef OPENRAL_HAL__NODE__TICK_PHASES_HPP_
#define OPENRAL_HAL__NODE__TICK_PHASES_HPP_

/// @file
/// When each phase of one tick happened, on CLOCK_MONOTONIC [ns] (0 = not taken). Published in
/// rt/openral/hal/status so a client on the same host can break its end-to-end latency down
/// into DDS in, wait for the tick, tick work, publisher wake-up, write and DDS out
/// (bench/e2e_breakdown.py). A few clock reads per tick; plain data, tick-safe.

#include <cstdint>

namespace openral::hal
{

struct TickPhases
{
  std::int64_t deadline_ns{0};       ///< when the tick was due (0 in lockstep: no deadline)
  std::int64_t start_ns{0};          ///< woke up; drains its input queue from here
  std::int64_t input_queued_ns{0};   ///< latest reader-queue time of the chunks this tick drained
  std::int64_t step_start_ns{0};     ///< accumulator resolved, action packed
  std::int64_t step_end_ns{0};       ///< Backend::step returned (physics and joint limiter)
  std::int64_t record_queued_ns{0};  ///< tick record handed to the publisher
  std::int64_t joint_states_write_ns{0};    ///< publisher: joint_states dds_write called
  std::int64_t joint_states_written_ns{0};  ///< publisher: that dds_write returned
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__TICK_PHASES_HPP_
