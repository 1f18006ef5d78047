#ifndef OPENRAL_HAL__NODE__CAMERA_FEED_HPP_
#define OPENRAL_HAL__NODE__CAMERA_FEED_HPP_

/// @file
/// The tick → render hand-off of the cameras: on a tick where a camera is due, the tick copies
/// the backend's visual state (MuJoCo's qpos) into a preallocated slot of a triple buffer and
/// rings the render thread. Rendering never holds the tick back: a state the renderer has not
/// taken by the next due tick is replaced, and its frames are counted skipped. A lockstep tick
/// loop instead waits until a tick's frames are published before it takes the next trace.

#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include "openral_hal/camera_plan.hpp"
#include "openral_hal/latest_slot.hpp"
#include "openral_hal/node/channels.hpp"
#include "openral_sim/backend.hpp"

namespace openral::hal
{

/// One tick's state, as the renderer draws it.
struct FrameState
{
  std::uint64_t tick{0};
  std::int64_t stamp_ns{0};     ///< the tick's sim time: its joint_states stamp
  std::uint32_t cameras{0};     ///< bit i: camera i is due on this tick
  std::vector<double> state{};  ///< Backend::copy_visual_state, sized at setup
};

class CameraFeed
{
public:
  /// `every_ticks[i]`: camera i is due on ticks that are multiples of it (PlannedCamera).
  /// Not tick-safe (setup).
  CameraFeed(const sim::Backend & backend, const std::vector<std::uint32_t> & every_ticks);

  std::size_t cameras() const noexcept { return every_.size(); }
  /// Values in a frame's state (the backend's visual_state_size()). Tick-safe.
  std::size_t state_size() const noexcept { return backend_.visual_state_size(); }

  /// Tick side, after the tick's snapshot; `all`: every camera is due (an episode's first tick).
  /// @return true if a camera was due and the state was handed over. Tick-safe: a copy into a
  /// preallocated slot, an atomic exchange, sem_post.
  bool capture(std::uint64_t tick, std::int64_t stamp_ns, bool all = false) noexcept;

  /// Render side: the newest state not yet taken, waiting up to `timeout_ns` for one; nullptr if
  /// none came. Valid until the next call. Not tick-safe (blocks).
  const FrameState * wait_next(std::int64_t timeout_ns) noexcept;
  /// Render side: `state`'s frames are out; `rendered` has a bit per camera rendered (a camera
  /// due but not rendered counts skipped). Wakes a lockstep tick. Not tick-safe.
  void published(const FrameState & state, std::uint32_t rendered) noexcept;
  /// Wakes wait_next() (shutdown). Thread-safe.
  void wake() noexcept { ready_.ring(); }

  /// Lockstep tick: waits until the frames of `tick` are published or `stop` is set. Not
  /// real-time (blocks in 100 ms slices).
  void wait_published(std::uint64_t tick, const std::atomic<bool> & stop) noexcept;
  /// Wakes wait_published() to look at its stop flag (shutdown). Thread-safe.
  void wake_lockstep() noexcept { published_.ring(); }

  /// Frames of camera `i` published / skipped so far. Thread-safe.
  std::uint64_t rendered(std::size_t i) const noexcept
  {
    return rendered_[i].load(std::memory_order_relaxed);
  }
  std::uint64_t skipped(std::size_t i) const noexcept
  {
    return skipped_[i].load(std::memory_order_relaxed);
  }

private:
  void count_skipped(std::uint32_t cameras) noexcept;

  const sim::Backend & backend_;
  std::vector<std::uint32_t> every_;
  LatestSlot<FrameState> slot_;
  Doorbell ready_;      ///< tick → render: a state is waiting
  Doorbell published_;  ///< render → lockstep tick: a state's frames are out
  std::atomic<std::uint64_t> published_through_{0};  ///< last published tick + 1, 0 = none
  std::array<std::atomic<std::uint64_t>, kMaxCameras> rendered_{};
  std::array<std::atomic<std::uint64_t>, kMaxCameras> skipped_{};
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__CAMERA_FEED_HPP_
