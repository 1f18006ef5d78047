#ifndef OPENRAL_TESTS__HAL_FIXTURES_HPP_
#define OPENRAL_TESTS__HAL_FIXTURES_HPP_

// Shared by the core and node tests: typed-chunk builders and the shipped robot description.
// The builders take an initializer_list (or any range) of one value per row and never touch
// the heap for it, so the zero-allocation tick test can build chunks inside its counted loop.

#include <cstddef>
#include <cstdint>
#include <initializer_list>

#include "openral_hal/commands.hpp"
#include "openral_hal/robot_description.hpp"

namespace openral::hal::testing
{

inline RobotDescription shipped_description()
{
  return RobotDescription::load(OPENRAL_SOURCE_DIR "/config/panda_mobile/robot.yaml");
}

/// The stamp is derived from the trace, so chunks of one trace agree unless a test says not.
inline ChunkHeader trace_header(std::uint64_t trace, std::uint8_t count)
{
  ChunkHeader h;
  h.trace_id = trace;
  h.chunk_count = count;
  h.stamp_ns = static_cast<std::int64_t>(trace) * 1000;
  return h;
}

/// One row per value; `set(row, value)` writes the value into its row.
template <typename ChunkT, typename Values, typename Set>
AnyChunk chunk_of(std::uint64_t trace, std::uint8_t count, const Values & values, Set set)
{
  ChunkT c;
  c.header = trace_header(trace, count);
  for (const double v : values) {
    set(c.rows[c.horizon++], v);
  }
  return c;
}

/// CARTESIAN_DELTA rows with dx = each value.
template <typename Values = std::initializer_list<double>>
AnyChunk cartesian_chunk(std::uint64_t trace, std::uint8_t count, const Values & dx)
{
  return chunk_of<CartesianDeltaChunk>(trace, count, dx,
                                       [](CartesianDelta & r, double v) { r.delta[0] = v; });
}

/// BODY_TWIST rows with vx = each value.
template <typename Values = std::initializer_list<double>>
AnyChunk twist_chunk(std::uint64_t trace, std::uint8_t count, const Values & vx)
{
  return chunk_of<BodyTwistChunk>(trace, count, vx,
                                  [](BodyTwist & r, double v) { r.twist[0] = v; });
}

/// GRIPPER_POSITION rows with these openings [m].
template <typename Values = std::initializer_list<double>>
AnyChunk gripper_chunk(std::uint64_t trace, std::uint8_t count, const Values & openings)
{
  return chunk_of<GripperPositionChunk>(trace, count, openings,
                                        [](GripperPosition & r, double v) { r.opening = v; });
}

/// One JOINT_POSITION row (7, 10 or 11 wide by `ChunkT`) with every target = value.
template <typename ChunkT>
AnyChunk joint_chunk(std::uint64_t trace, std::uint8_t count, double value)
{
  const std::initializer_list<double> one{value};
  return chunk_of<ChunkT>(trace, count, one, [](auto & r, double v) { r.q.fill(v); });
}

}  // namespace openral::hal::testing

#endif  // OPENRAL_TESTS__HAL_FIXTURES_HPP_
