#ifndef OPENRAL_HAL__NODE__STATE_PUBLISHER_HPP_
#define OPENRAL_HAL__NODE__STATE_PUBLISHER_HPP_

/// @file
/// The non-real-time DDS output thread: takes TickRecords and DropRecords from the tick and
/// publishes rt/joint_states (every tick), rt/clock, rt/openral/hal/{status, ee_pose,
/// object_pose, drops}, plus a throttled log line per drop reason. Camera images have their own
/// thread (camera_publisher.hpp); their counters go out in the status.

#include <array>
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "openral_hal/node/camera_feed.hpp"
#include "openral_hal/node/channels.hpp"
#include "openral_hal/node/dds_graph.hpp"
#include "openral_hal/robot_description.hpp"

namespace openral::hal
{

class StatePublisher
{
public:
  /// Not tick-safe (setup).
  StatePublisher(const DdsGraph & graph, const RobotDescription & description, Channels & channels,
                 std::string backend_name, std::int64_t period_ns);

  /// Setup, before run(): report `feed`'s frame counters in HalStatus under `names`, with each
  /// camera's published rate `rates_hz` (the same order).
  void set_cameras(const CameraFeed * feed, std::vector<std::string> names,
                   std::vector<double> rates_hz);

  /// Thread body: publishes until stop() and then drains what is left. Not tick-safe.
  void run();
  /// Make run() drain and return. Thread-safe.
  void stop() noexcept { stop_.store(true, std::memory_order_release); }

  /// The last record published (for the final summary). Only valid after run() returned.
  const TickRecord & last() const noexcept { return *last_; }

private:
  /// joint_states of one tick; stamps the write into rec.phases.
  void publish_joint_states(TickRecord & rec);
  /// The clock at one tick's sim time.
  void publish_clock(const TickRecord & rec);
  /// Poses and (at status rate) status of one tick.
  void publish_poses_and_status(const TickRecord & rec);
  void publish_status(const TickRecord & rec);
  void publish_drop(const DropRecord & drop);
  void log_drops(bool force);

  const DdsGraph & graph_;
  Channels & channels_;
  std::string backend_;
  std::int64_t period_ns_;
  std::array<std::string, kJointCount> names_;
  std::array<char *, kJointCount> name_ptrs_{};
  std::atomic<bool> stop_{false};
  std::unique_ptr<TickRecord> record_;
  std::unique_ptr<TickRecord> last_;
  std::uint64_t records_published_{0};
  const CameraFeed * cameras_{nullptr};
  std::vector<std::string> camera_names_;
  std::vector<char *> camera_name_ptrs_;
  std::vector<std::uint64_t> frames_rendered_;
  std::vector<std::uint64_t> frames_skipped_;
  std::vector<double> camera_rates_hz_;

  struct Throttle
  {
    std::uint64_t pending{0};
    std::uint64_t last_trace{0};
    std::uint32_t expected{0}, received{0};
    std::chrono::steady_clock::time_point last_log{};
  };
  std::array<Throttle, kDropReasonCount> throttle_{};
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__STATE_PUBLISHER_HPP_
