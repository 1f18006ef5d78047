// No heap allocation inside Backend::step() (both backends): global operator new / delete and
// the C allocator are replaced by counting hooks, plus MuJoCo's own mju_user_malloc hook, and
// a few hundred steps after warm-up must count zero. Built as its own binary because the
// hooks replace the allocator for the whole process.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

// This file *is* the allocator: operator new is malloc and operator delete is free, which GCC's
// inliner (notably under -fsanitize) flags as a new/free mismatch once it sees both sides.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

#include <atomic>
#include <cstdlib>
#include <new>

#include "address_sanitizer.hpp"
#include "openral_sim/digital_twin.hpp"
#include "openral_sim/mujoco_backend.hpp"
#include "sim_test_util.hpp"

namespace
{
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void note() noexcept
{
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace

// ---- C allocator (not under AddressSanitizer, which owns malloc itself) ----
#if !OPENRAL_UNDER_ASAN
extern "C" {
void * __libc_malloc(std::size_t);
void * __libc_calloc(std::size_t, std::size_t);
void * __libc_realloc(void *, std::size_t);
void * __libc_memalign(std::size_t, std::size_t);
void __libc_free(void *);

void * malloc(std::size_t n)
{
  note();
  return __libc_malloc(n);
}
void * calloc(std::size_t n, std::size_t size)
{
  note();
  return __libc_calloc(n, size);
}
void * realloc(void * p, std::size_t n)
{
  note();
  return __libc_realloc(p, n);
}
void * aligned_alloc(std::size_t alignment, std::size_t n)
{
  note();
  return __libc_memalign(alignment, n);
}
void * memalign(std::size_t alignment, std::size_t n)
{
  note();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void ** out, std::size_t alignment, std::size_t n)
{
  note();
  *out = __libc_memalign(alignment, n);
  return *out != nullptr ? 0 : ENOMEM;
}
void free(void * p) { __libc_free(p); }
}
#endif

// ---- C++ allocator ----
void * operator new(std::size_t n)
{
  note();
  if (void * p = std::malloc(n == 0 ? 1 : n)) {
    return p;
  }
  throw std::bad_alloc();
}
void * operator new[](std::size_t n) { return operator new(n); }
void * operator new(std::size_t n, const std::nothrow_t &) noexcept
{
  note();
  return std::malloc(n == 0 ? 1 : n);
}
void * operator new[](std::size_t n, const std::nothrow_t & t) noexcept
{
  return operator new(n, t);
}
void * operator new(std::size_t n, std::align_val_t a)
{
  note();
  void * p = nullptr;
  const std::size_t align =
      static_cast<std::size_t>(a) < sizeof(void *) ? sizeof(void *) : static_cast<std::size_t>(a);
  if (posix_memalign(&p, align, n == 0 ? 1 : n) != 0) {
    throw std::bad_alloc();
  }
  return p;
}
void * operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void * p) noexcept { std::free(p); }
void operator delete[](void * p) noexcept { std::free(p); }
void operator delete(void * p, std::size_t) noexcept { std::free(p); }
void operator delete[](void * p, std::size_t) noexcept { std::free(p); }
void operator delete(void * p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void * p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void * p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void * p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace openral::sim
{
namespace
{

using testing::ActionMaker;

/// MuJoCo lays its buffers out assuming its default 64-byte aligned blocks.
void * counting_mju_malloc(std::size_t n)
{
  note();
  void * p = nullptr;
  return posix_memalign(&p, 64, n == 0 ? 64 : n) == 0 ? p : nullptr;
}

/// A varied command sequence touching every controller path.
std::vector<hal::EnvAction> actions(const ActionMaker & make)
{
  std::vector<hal::EnvAction> v;
  v.push_back(make.delta({0.5, -0.3, 0.2, 0.1, -0.1, 0.3}));
  v.push_back(make.twist(0.3, -0.1, 0.4));
  v.push_back(make.gripper(0.0));
  v.push_back(make.gripper(0.08));
  hal::TickCommand j;
  j.joints.arm = true;
  j.joints.base = true;
  j.joints.q = {0.1, 0.1, 0.1, 0.2, -0.6, 0.1, -2.2, 0.1, 1.6, 0.9, 0.04};
  v.push_back(make(j));
  hal::EnvAction bad = make.idle();
  bad.size = 2;  // rejected path
  v.push_back(bad);
  v.push_back(make.idle());
  return v;
}

long count_allocations_in_steps(Backend & backend, const std::vector<hal::EnvAction> & v, int steps)
{
  Snapshot s;
  for (int i = 0; i < 20; ++i) {  // warm-up
    (void)backend.step(v[static_cast<std::size_t>(i) % v.size()]);
  }
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < steps; ++i) {
    (void)backend.step(v[static_cast<std::size_t>(i / 5) % v.size()]);
    backend.snapshot(s);
  }
  g_counting = false;
  return g_allocations.load();
}

TEST(StepAllocations, the_hooks_see_allocations)
{
  g_allocations = 0;
  g_counting = true;
  auto * p = new std::vector<int>(100);
  void * q = mju_malloc(64);
  g_counting = false;
  delete p;
  mju_free(q);
  EXPECT_GE(g_allocations.load(), 2);
}

TEST(StepAllocations, mujoco_backend_step_never_allocates)
{
  mju_user_malloc = counting_mju_malloc;
  mju_user_free = std::free;
  const auto d = testing::description();
  const ActionMaker make(d);
  for (const std::int64_t period : {testing::k20Hz, testing::k500Hz}) {
    MujocoBackend b(d, "", period);
    EXPECT_EQ(count_allocations_in_steps(b, actions(make), 300), 0) << "period " << period;
  }
  mju_user_malloc = nullptr;
  mju_user_free = nullptr;
}

TEST(StepAllocations, digital_twin_step_never_allocates)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  DigitalTwin t(d, "", testing::k20Hz);
  EXPECT_EQ(count_allocations_in_steps(t, actions(make), 500), 0);
}

}  // namespace
}  // namespace openral::sim
