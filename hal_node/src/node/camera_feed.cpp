#include "openral_hal/node/camera_feed.hpp"

#include "openral_hal/node/stop_slice.hpp"

namespace openral::hal
{
namespace
{

FrameState prototype(const sim::Backend & backend)
{
  FrameState f;
  f.state.resize(backend.visual_state_size());
  return f;
}

}  // namespace

CameraFeed::CameraFeed(const sim::Backend & backend, const std::vector<std::uint32_t> & every_ticks)
    : backend_(backend), every_(every_ticks), slot_(prototype(backend))
{
  for (std::uint32_t & e : every_) {
    if (e == 0) e = 1;
  }
}

bool CameraFeed::capture(std::uint64_t tick, std::int64_t stamp_ns, bool all) noexcept
{
  std::uint32_t due = 0;
  for (std::size_t i = 0; i < every_.size(); ++i) {
    if (all || tick % every_[i] == 0) due |= 1U << i;
  }
  if (due == 0) return false;
  FrameState & f = slot_.back();
  f.tick = tick;
  f.stamp_ns = stamp_ns;
  f.cameras = due;
  backend_.copy_visual_state(f.state.data());
  if (const FrameState * replaced = slot_.publish()) count_skipped(replaced->cameras);
  ready_.ring();
  return true;
}

const FrameState * CameraFeed::wait_next(std::int64_t timeout_ns) noexcept
{
  if (const FrameState * f = slot_.take()) return f;
  (void)ready_.wait_for(timeout_ns);
  return slot_.take();
}

void CameraFeed::published(const FrameState & state, std::uint32_t rendered) noexcept
{
  for (std::size_t i = 0; i < every_.size(); ++i) {
    if ((state.cameras & (1U << i)) == 0) continue;
    ((rendered & (1U << i)) != 0 ? rendered_[i] : skipped_[i])
        .fetch_add(1, std::memory_order_relaxed);
  }
  published_through_.store(state.tick + 1, std::memory_order_release);
  published_.ring();
}

void CameraFeed::wait_published(std::uint64_t tick, const std::atomic<bool> & stop) noexcept
{
  while (published_through_.load(std::memory_order_acquire) < tick + 1 &&
         !stop.load(std::memory_order_acquire)) {
    (void)published_.wait_for(kStopSliceNs);
  }
}

void CameraFeed::count_skipped(std::uint32_t cameras) noexcept
{
  for (std::size_t i = 0; i < every_.size(); ++i) {
    if ((cameras & (1U << i)) != 0) skipped_[i].fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace openral::hal
