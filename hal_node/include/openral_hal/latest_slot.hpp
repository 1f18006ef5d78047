#ifndef OPENRAL_HAL__LATEST_SLOT_HPP_
#define OPENRAL_HAL__LATEST_SLOT_HPP_

/// @file
/// A lock-free triple buffer: one producer hands the newest value to one consumer, never waits,
/// and never queues. A value the consumer has not taken when the next one is published is
/// replaced, and the producer is told so (it counts it). The three slots are copies of a
/// prototype made at setup, so a T with preallocated buffers stays allocation-free in use.

#include <array>
#include <atomic>
#include <cstdint>

namespace openral::hal
{

template <class T>
class LatestSlot
{
public:
  /// Not tick-safe (copies `prototype` three times).
  explicit LatestSlot(const T & prototype) : slots_{prototype, prototype, prototype} {}

  /// Producer: the slot to fill before publish(). Tick-safe.
  T & back() noexcept { return slots_[back_]; }

  /// Producer: hands back() over. @return the value it replaced untaken, or nullptr; it stays
  /// valid (and is the next back()) until the next publish. Tick-safe.
  [[nodiscard]] const T * publish() noexcept
  {
    const std::uint8_t previous = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = previous & kIndex;
    return (previous & kFresh) != 0 ? &slots_[back_] : nullptr;
  }

  /// Consumer: the newest value not yet taken, or nullptr; valid until the next take().
  /// Tick-safe (no waiting).
  [[nodiscard]] const T * take() noexcept
  {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return nullptr;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    return &slots_[front_];
  }

private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> slots_;
  std::uint8_t back_{0};                 // producer's
  std::atomic<std::uint8_t> middle_{1};  // shared: index | kFresh
  std::uint8_t front_{2};                // consumer's
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__LATEST_SLOT_HPP_
