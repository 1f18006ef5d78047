#ifndef OPENRAL_HAL__SPSC_QUEUE_HPP_
#define OPENRAL_HAL__SPSC_QUEUE_HPP_

/// @file
/// Bounded wait-free single-producer / single-consumer ring of plain values. The only
/// hand-off between the DDS threads and the tick thread: a full queue is the producer's
/// counted drop, never a block.

#include <array>
#include <atomic>
#include <cstddef>
#include <new>
#include <type_traits>

namespace openral::hal
{

template <typename T, std::size_t Capacity>
class SpscQueue
{
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "Capacity: a power of two");
  static_assert(std::is_trivially_destructible_v<T> || std::is_nothrow_copy_assignable_v<T>);

public:
  /// Producer side. @return false if full (nothing written). Tick-safe, wait-free.
  [[nodiscard]] bool try_push(const T & value) noexcept
  {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ == Capacity) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ == Capacity) {
        return false;
      }
    }
    slots_[head & (Capacity - 1)] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer side. @return false if empty. Tick-safe, wait-free.
  [[nodiscard]] bool try_pop(T & out) noexcept
  {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) {
        return false;
      }
    }
    out = slots_[tail & (Capacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Approximate from either side; exact when the other side is idle. Tick-safe.
  std::size_t size() const noexcept
  {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  static constexpr std::size_t capacity() noexcept { return Capacity; }

private:
  static constexpr std::size_t kLine = 64;  // keep producer and consumer indices apart
  alignas(kLine) std::atomic<std::size_t> head_{0};
  std::size_t tail_cache_{0};  // producer's view of tail_
  alignas(kLine) std::atomic<std::size_t> tail_{0};
  std::size_t head_cache_{0};  // consumer's view of head_
  alignas(kLine) std::array<T, Capacity> slots_{};
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__SPSC_QUEUE_HPP_
