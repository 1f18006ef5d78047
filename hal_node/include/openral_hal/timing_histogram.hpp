#ifndef OPENRAL_HAL__TIMING_HISTOGRAM_HPP_
#define OPENRAL_HAL__TIMING_HISTOGRAM_HPP_

/// @file
/// Fixed-bin histogram of per-tick durations (work time, wake-up lateness): 1 µs bins up to
/// 2 ms, 100 µs bins up to 100 ms, one overflow bin. No allocation; percentiles by scan.

#include <array>
#include <cstddef>
#include <cstdint>

namespace openral::hal
{

class TimingHistogram
{
public:
  /// Count one sample [ns] (negative counts as 0). Tick-safe.
  void add(std::int64_t ns) noexcept;
  /// @return the upper edge of the bin holding the q-quantile (0..1) [ns]; 0 when empty.
  /// Scans ~3000 bins: tick-safe but call it at status rate, not per sample.
  std::int64_t quantile(double q) const noexcept;
  std::int64_t max() const noexcept { return max_; }
  std::uint64_t count() const noexcept { return count_; }
  void reset() noexcept;

private:
  static constexpr std::int64_t kFineNs = 1000;      // 1 µs
  static constexpr std::size_t kFineBins = 2000;     // up to 2 ms
  static constexpr std::int64_t kCoarseNs = 100000;  // 100 µs
  static constexpr std::size_t kCoarseBins = 980;    // 2 ms .. 100 ms
  static constexpr std::size_t kBins = kFineBins + kCoarseBins + 1;
  static std::size_t bin_of(std::int64_t ns) noexcept;
  static std::int64_t upper_edge(std::size_t bin) noexcept;

  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_{0};
  std::int64_t max_{0};
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__TIMING_HISTOGRAM_HPP_
