#ifndef OPENRAL_HAL__NODE__CAMERA_PUBLISHER_HPP_
#define OPENRAL_HAL__NODE__CAMERA_PUBLISHER_HPP_

/// @file
/// The render thread: takes tick states from the CameraFeed, renders each due camera with its
/// own GL context and MuJoCo renderer, and publishes ROS 2 images under the node's namespace:
///   camera/<name>/image_raw        sensor_msgs/Image rgb8
///   camera/<name>/camera_info      sensor_msgs/CameraInfo (K, P from the MJCF fovy; plumb_bob, D =
///   0) camera/<name>/depth/image_raw  sensor_msgs/Image 32FC1 [m] (cameras with depth)
/// stamped with the tick's sim time (its joint_states stamp), frame_id <camera>_optical_frame.
/// Nothing here is tick-safe: this thread is the non-real-time side of CameraFeed.

#include <dds/dds.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "openral_hal/camera_plan.hpp"
#include "openral_hal/node/camera_feed.hpp"
#include "openral_hal/node/node_config.hpp"

namespace openral::hal
{

class CameraPublisher
{
public:
  /// Starts the render thread, which makes its GL context and renderer (`model_path`, `render`)
  /// and checks every planned camera against the model; returns once it is ready.
  /// @throws sim::GlUnavailable (no GL at all) or ConfigError (a camera the MJCF lacks).
  CameraPublisher(const std::filesystem::path & model_path, std::vector<PlannedCamera> plan,
                  const CameraRender & render, CameraFeed & feed);
  /// Stops and joins the render thread.
  ~CameraPublisher();
  CameraPublisher(const CameraPublisher &) = delete;
  CameraPublisher & operator=(const CameraPublisher &) = delete;

  /// Creates the writers on `participant`, topics under the normalized namespace `ns`; call once,
  /// before the first tick. @throws std::runtime_error with Cyclone's message.
  void create_writers(dds_entity_t participant, const std::string & ns);
  /// Every writer, for the node's ROS graph announcement.
  const std::vector<dds_entity_t> & writers() const noexcept { return writers_; }
  /// The GL back end and renderer, for the start-up log.
  const std::string & gl_description() const noexcept { return gl_; }
  std::vector<std::string> names() const;
  /// Each camera's published rate [Hz] on a tick of `tick_rate_hz`, in names()' order.
  std::vector<double> published_rates_hz(double tick_rate_hz) const;

private:
  struct Camera;
  /// image_raw, camera_info and depth of one frame. @return false if a write failed.
  [[nodiscard]] bool publish(Camera & camera, const FrameState & state);

  CameraFeed & feed_;
  std::vector<std::unique_ptr<Camera>> cameras_;
  std::vector<dds_entity_t> writers_;
  std::string gl_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__CAMERA_PUBLISHER_HPP_
