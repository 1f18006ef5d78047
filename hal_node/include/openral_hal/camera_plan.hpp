#ifndef OPENRAL_HAL__CAMERA_PLAN_HPP_
#define OPENRAL_HAL__CAMERA_PLAN_HPP_

/// @file
/// Which of the description's cameras a node renders, and on which ticks. Configuration code:
/// plan_cameras throws ConfigError; the plan itself is plain data, read on the tick.

#include <cstdint>
#include <string>
#include <vector>

#include "openral_hal/robot_description.hpp"

namespace openral::hal
{

/// At most this many cameras per node: a frame state names its cameras in a 32-bit mask.
inline constexpr std::size_t kMaxCameras = 8;

struct PlannedCamera
{
  CameraSpec spec;
  std::uint32_t every_ticks{1};  ///< rendered on ticks that are multiples of this

  /// The rate this camera is actually published at [Hz]: the tick rate / every_ticks, which
  /// differs from spec.rate_hz when that does not divide the tick rate.
  [[nodiscard]] double published_rate_hz(double tick_rate_hz) const noexcept
  {
    return tick_rate_hz / static_cast<double>(every_ticks);
  }
};

/// Ticks between two frames of a camera asked for at `camera_rate_hz` on a `tick_rate_hz` tick:
/// max(1, round(tick rate / camera rate)). @throws ConfigError unless both rates are positive.
std::uint32_t frame_interval_ticks(double tick_rate_hz, double camera_rate_hz);

/// The cameras `selection` names, in its order, each with frame_interval_ticks between frames.
/// @throws ConfigError for a name the description lacks, a repeated name, more than kMaxCameras
/// or a non-positive rate; a rate that does not divide the tick rate is rounded, never refused.
std::vector<PlannedCamera> plan_cameras(const RobotDescription & description,
                                        const std::vector<std::string> & selection,
                                        double tick_rate_hz);

/// Parse the command line's --cameras value: "none" (or "") = no camera, else a comma list.
/// @throws ConfigError for an empty item.
std::vector<std::string> parse_camera_list(const std::string & text);

}  // namespace openral::hal

#endif  // OPENRAL_HAL__CAMERA_PLAN_HPP_
