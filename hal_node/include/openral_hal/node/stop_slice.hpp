#ifndef OPENRAL_HAL__NODE__STOP_SLICE_HPP_
#define OPENRAL_HAL__NODE__STOP_SLICE_HPP_

/// @file
/// How long a node thread blocks at a time before it looks at its stop flag again: the bound on
/// how long a stop request waits, one for every thread of the node.

#include <cstdint>

namespace openral::hal
{

inline constexpr std::int64_t kStopSliceNs = 100'000'000;  ///< [ns]

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__STOP_SLICE_HPP_
