#include "openral_hal/node/camera_feed.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace openral::hal
{
namespace
{

/// A backend whose visual state is its tick count, so a frame state shows which tick it copied.
class CountingBackend final : public sim::Backend
{
public:
  sim::StepResult step(const EnvAction &) noexcept override
  {
    ++ticks;
    return sim::StepResult::kOk;
  }
  void snapshot(sim::Snapshot & out) const noexcept override { out.ticks = ticks; }
  std::int64_t period_ns() const noexcept override { return 50000000; }
  const char * name() const noexcept override { return "counting"; }
  std::size_t visual_state_size() const noexcept override { return 3; }
  void copy_visual_state(double * out) const noexcept override
  {
    out[0] = out[1] = out[2] = static_cast<double>(ticks);
  }
  std::uint64_t ticks{0};
};

TEST(CameraFeed, a_state_goes_over_on_ticks_where_a_camera_is_due)
{
  CountingBackend backend;
  CameraFeed feed(backend, {2, 3});
  std::uint32_t masks[7]{};
  for (std::uint64_t t = 0; t < 7; ++t) {
    backend.ticks = t;
    const bool due = feed.capture(t, static_cast<std::int64_t>(t) * 50000000);
    const FrameState * f = feed.wait_next(0);
    EXPECT_EQ(due, f != nullptr) << t;
    if (f == nullptr) continue;
    EXPECT_EQ(f->tick, t);
    EXPECT_EQ(f->stamp_ns, static_cast<std::int64_t>(t) * 50000000);
    EXPECT_EQ(f->state[2], static_cast<double>(t));
    masks[t] = f->cameras;
    feed.published(*f, f->cameras);
  }
  EXPECT_EQ(masks[0], 0b11u);
  EXPECT_EQ(masks[1], 0u);
  EXPECT_EQ(masks[2], 0b01u);
  EXPECT_EQ(masks[3], 0b10u);
  EXPECT_EQ(masks[6], 0b11u);
  EXPECT_EQ(feed.rendered(0), 4u);  // ticks 0, 2, 4, 6
  EXPECT_EQ(feed.rendered(1), 3u);  // ticks 0, 3, 6
  EXPECT_EQ(feed.skipped(0), 0u);
}

TEST(CameraFeed, a_state_not_taken_in_time_is_replaced_and_counted_skipped)
{
  CountingBackend backend;
  CameraFeed feed(backend, {1});
  for (std::uint64_t t = 1; t <= 5; ++t) {
    backend.ticks = t;
    EXPECT_TRUE(feed.capture(t, 0));
  }
  const FrameState * f = feed.wait_next(0);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->tick, 5u);  // the newest
  feed.published(*f, 0);   // due but not rendered (a write failed): skipped too
  EXPECT_EQ(feed.skipped(0), 5u);
  EXPECT_EQ(feed.rendered(0), 0u);
}

TEST(CameraFeed, lockstep_waits_until_the_ticks_frames_are_published)
{
  CountingBackend backend;
  CameraFeed feed(backend, {1});
  std::atomic<bool> stop{false};
  std::atomic<bool> published{false};
  ASSERT_TRUE(feed.capture(7, 0));
  std::thread render([&] {
    const FrameState * f = feed.wait_next(1000000000);
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    published.store(true);
    if (f != nullptr) feed.published(*f, f->cameras);
  });
  feed.wait_published(7, stop);
  EXPECT_TRUE(published.load());
  render.join();
  std::atomic<bool> stopped{true};
  feed.wait_published(8, stopped);  // a stop request ends the wait
}

}  // namespace
}  // namespace openral::hal
