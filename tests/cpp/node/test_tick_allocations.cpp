// The real tick function (drain → accumulator → packer → Backend::step → snapshot hand-off)
// must not touch the heap. This binary interposes malloc & co. (which also catches operator
// new and MuJoCo's C allocations) and counts calls while a flag is up.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>

#include "hal_fixtures.hpp"
#include "openral_hal/node/tick_loop.hpp"
#include "openral_sim/digital_twin.hpp"
#include "openral_sim/mujoco_backend.hpp"

#include "address_sanitizer.hpp"

#if OPENRAL_UNDER_ASAN
#define OPENRAL_COUNT_ALLOCATIONS 0  // ASan owns malloc; the test is skipped there
#else
#define OPENRAL_COUNT_ALLOCATIONS 1
#endif

namespace
{
std::atomic<bool> g_counting{false};          // NOLINT: the interposed malloc can only see a global
std::atomic<std::uint64_t> g_allocations{0};  // NOLINT
}  // namespace

#if OPENRAL_COUNT_ALLOCATIONS
extern "C" {
void * __libc_malloc(std::size_t);
void * __libc_calloc(std::size_t, std::size_t);
void * __libc_realloc(void *, std::size_t);
void * __libc_memalign(std::size_t, std::size_t);

void * malloc(std::size_t n) noexcept
{
  if (g_counting.load(std::memory_order_relaxed)) g_allocations++;
  return __libc_malloc(n);
}
void * calloc(std::size_t n, std::size_t s) noexcept
{
  if (g_counting.load(std::memory_order_relaxed)) g_allocations++;
  return __libc_calloc(n, s);
}
void * realloc(void * p, std::size_t n) noexcept
{
  if (g_counting.load(std::memory_order_relaxed)) g_allocations++;
  return __libc_realloc(p, n);
}
void * memalign(std::size_t a, std::size_t n) noexcept
{
  if (g_counting.load(std::memory_order_relaxed)) g_allocations++;
  return __libc_memalign(a, n);
}
int posix_memalign(void ** out, std::size_t a, std::size_t n) noexcept
{
  if (g_counting.load(std::memory_order_relaxed)) g_allocations++;
  *out = __libc_memalign(a, n);
  return *out ? 0 : ENOMEM;
}
void * aligned_alloc(std::size_t a, std::size_t n) noexcept
{
  if (g_counting.load(std::memory_order_relaxed)) g_allocations++;
  return __libc_memalign(a, n);
}
}
#endif

namespace openral::hal
{
namespace
{

constexpr std::int64_t kPeriod = 50000000;
constexpr int kCycle = 60;   ///< ticks per episode in allocations_over
constexpr int kDriven = 30;  ///< of which a policy drives the first ones

/// Feed a full three-chunk trace every tick (plus a stale repeat and a cmd_vel now and then, so
/// refusals and the teleop path run too), in stretches of kDriven ticks separated by silences in
/// which the watchdog trips and an episode reset retires a partial trace (and one request is
/// refused while a policy drives), and count heap calls over `ticks` ticks.
/// With `cameras`, every tick also hands its state to the cameras, whose render side takes every
/// other one (so replaced, skipped states happen too).
std::uint64_t allocations_over(sim::Backend & backend, const RobotDescription & d, int ticks,
                               CameraFeed * cameras = nullptr)
{
  auto channels = std::make_unique<Channels>();
  TickLoop loop(backend, d.layout(), AccumulatorConfig{}, *channels);
  loop.set_camera_feed(cameras);
  auto record = std::make_unique<TickRecord>();
  DropRecord drop;
  // Build every event before counting: the chunks themselves are the reader thread's business.
  auto events = std::make_unique<std::array<InputEvent, 4>>();
  CmdVel teleop;
  teleop.twist.twist[5] = 0.2;
  ResetOrder reset;
  reset.state.base_pose = {0.02, -0.01, 0.05};
  reset.state.arm = {0.05, -0.75, 0.02, -2.3, -0.03, 1.55, 0.8};
  reset.state.object_pose = {0.95, 0.02, 0.60, 0.0, 0.0, 0.1, 0.99498743710662};
  const auto run_ticks = [&](int n, std::uint64_t first_trace) {
    for (int i = 0; i < n; ++i) {
      const std::uint64_t trace = first_trace + static_cast<std::uint64_t>(i);
      const int phase = i % kCycle;
      (*events)[0] = testing::cartesian_chunk(trace, 3, {0.2});
      (*events)[1] = testing::twist_chunk(trace, 3, {0.1});
      (*events)[2] = testing::gripper_chunk(trace, 3, {0.03});
      (*events)[3] = testing::cartesian_chunk(trace > 1 ? trace - 1 : 1, 1, {0.0});  // stale
      if (phase < kDriven) {
        for (const InputEvent & e : *events) {
          (void)channels->input.try_push(e);
        }
      } else if (phase == kCycle - 1) {
        (void)channels->input.try_push((*events)[0]);  // partial: the reset retires it
      }
      if (phase == kDriven / 2 || phase == kCycle - 1) {  // refused NOT_HELD, then performed
        reset.request_id = trace;
        (void)channels->resets.try_push(reset);
      }
      if (i % 10 == 0) {
        (void)channels->cmd_vel.try_push(teleop);
      }
      loop.tick(0);
      if (cameras != nullptr && i % 2 == 0) {
        if (const FrameState * f = cameras->wait_next(0)) cameras->published(*f, f->cameras);
      }
      while (channels->records.try_pop(*record)) {
      }
      while (channels->drops.try_pop(drop)) {
      }
    }
  };
  run_ticks(kCycle, 1);  // warm-up: first-touch of lazily sized MuJoCo / libstdc++ internals
  g_allocations = 0;
  g_counting = true;
  run_ticks(ticks, 1000);
  g_counting = false;
  const TickRecord & last = loop.last_record();
  EXPECT_TRUE(last.counters.conserved());
  EXPECT_GT(last.counters.applied, static_cast<std::uint64_t>(ticks));
  // One performed and one refused per cycle (the warm-up's included), and a refusal in a last,
  // unfinished one.
  const auto episodes = static_cast<std::uint64_t>(1 + ticks / kCycle);
  const std::uint64_t unfinished = ticks % kCycle > kDriven / 2 ? 1 : 0;
  EXPECT_EQ(last.episode.episode_id, episodes);
  EXPECT_EQ(last.episode.resets_refused, episodes + unfinished);
  EXPECT_EQ(last.counters.dropped[static_cast<std::size_t>(DropReason::kEpisodeReset)], episodes);
  return g_allocations.load();
}

class TickAllocations : public ::testing::Test
{
protected:
  void SetUp() override
  {
    if (!OPENRAL_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under ASan";
  }
  RobotDescription description_ = testing::shipped_description();
};

TEST_F(TickAllocations, counter_sees_an_allocation_when_there_is_one)
{
  g_allocations = 0;
  g_counting = true;
  void * volatile p = std::malloc(64);
  g_counting = false;
  std::free(p);
  EXPECT_EQ(g_allocations.load(), 1u);
}

TEST_F(TickAllocations, twin_tick_never_allocates)
{
  sim::DigitalTwin twin(description_, "", kPeriod);
  EXPECT_EQ(allocations_over(twin, description_, 3000), 0u);
}

TEST_F(TickAllocations, mujoco_tick_never_allocates)
{
  sim::MujocoBackend mujoco(description_, "", kPeriod);
  EXPECT_EQ(allocations_over(mujoco, description_, 1000), 0u);
}

TEST_F(TickAllocations, mujoco_tick_handing_states_to_cameras_never_allocates)
{
  sim::MujocoBackend mujoco(description_, "", kPeriod);
  CameraFeed cameras(mujoco, {1, 2});
  EXPECT_EQ(allocations_over(mujoco, description_, 1000, &cameras), 0u);
  EXPECT_GT(cameras.rendered(0), 0u);
  EXPECT_GT(cameras.skipped(0), 0u);  // the render side took only every other state
}

}  // namespace
}  // namespace openral::hal
