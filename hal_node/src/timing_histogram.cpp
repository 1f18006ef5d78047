#include "openral_hal/timing_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace openral::hal
{

std::size_t TimingHistogram::bin_of(std::int64_t ns) noexcept
{
  if (ns < 0) ns = 0;
  const std::int64_t fine_end = kFineNs * static_cast<std::int64_t>(kFineBins);
  if (ns < fine_end) {
    return static_cast<std::size_t>(ns / kFineNs);
  }
  const std::size_t coarse = static_cast<std::size_t>((ns - fine_end) / kCoarseNs);
  return kFineBins + std::min(coarse, kCoarseBins);
}

std::int64_t TimingHistogram::upper_edge(std::size_t bin) noexcept
{
  if (bin < kFineBins) {
    return static_cast<std::int64_t>(bin + 1) * kFineNs;
  }
  return kFineNs * static_cast<std::int64_t>(kFineBins) +
         static_cast<std::int64_t>(bin - kFineBins + 1) * kCoarseNs;
}

void TimingHistogram::add(std::int64_t ns) noexcept
{
  bins_[bin_of(ns)]++;
  count_++;
  max_ = std::max(max_, ns);
}

std::int64_t TimingHistogram::quantile(double q) const noexcept
{
  if (count_ == 0) return 0;
  const auto target =
      static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    seen += bins_[b];
    if (seen >= std::max<std::uint64_t>(target, 1)) {
      // The overflow bin has no upper edge: report the max seen instead.
      return b == kBins - 1 ? max_ : std::min(upper_edge(b), max_);
    }
  }
  return max_;
}

void TimingHistogram::reset() noexcept
{
  bins_.fill(0);
  count_ = 0;
  max_ = 0;
}

}  // namespace openral::hal
