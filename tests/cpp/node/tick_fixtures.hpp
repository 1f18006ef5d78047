#ifndef OPENRAL_TESTS__TICK_FIXTURES_HPP_
#define OPENRAL_TESTS__TICK_FIXTURES_HPP_

// Shared by the tick-loop tests: chunk builders and the shipped robot description.

#include "openral_hal/commands.hpp"
#include "openral_hal/robot_description.hpp"

namespace openral::hal::testing
{

inline RobotDescription shipped_description()
{
  return RobotDescription::load(OPENRAL_SOURCE_DIR "/config/panda_mobile/robot.yaml");
}

inline ChunkHeader trace_header(std::uint64_t trace, std::uint8_t count)
{
  ChunkHeader h;
  h.trace_id = trace;
  h.chunk_count = count;
  h.stamp_ns = static_cast<std::int64_t>(trace) * 1000;
  return h;
}

inline AnyChunk cartesian_chunk(std::uint64_t trace, std::uint8_t count, double dx)
{
  CartesianDeltaChunk c;
  c.header = trace_header(trace, count);
  c.horizon = 1;
  c.rows[0].delta[0] = dx;
  return c;
}

inline AnyChunk twist_chunk(std::uint64_t trace, std::uint8_t count, double vx)
{
  BodyTwistChunk c;
  c.header = trace_header(trace, count);
  c.horizon = 1;
  c.rows[0].twist[0] = vx;
  return c;
}

inline AnyChunk gripper_chunk(std::uint64_t trace, std::uint8_t count, double opening)
{
  GripperPositionChunk c;
  c.header = trace_header(trace, count);
  c.horizon = 1;
  c.rows[0].opening = opening;
  return c;
}

}  // namespace openral::hal::testing

#endif  // OPENRAL_TESTS__TICK_FIXTURES_HPP_
