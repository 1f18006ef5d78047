#ifndef OPENRAL_HAL__NODE__MALLOC_POLICY_HPP_
#define OPENRAL_HAL__NODE__MALLOC_POLICY_HPP_

/// @file
/// glibc malloc settings for a process that runs for weeks, applied by the node's main() before
/// any thread exists.
///
/// Why: glibc raises its mmap threshold (and, with it, the trim threshold, to twice as much)
/// each time a mapped block larger than the threshold is freed. Start-up frees a few (model
/// loading, the GL driver), so from then on every block up to several MiB comes from an arena.
/// Cyclone's receive threads fill receive buffers (Sizing/ReceiveBufferSize) and replace each one
/// when it is full; from an arena, each new buffer lands partly on pages no buffer touched before,
/// and freed arena pages are never given back: RSS crept up with the bytes received while the live
/// heap stayed flat (docs/benchmarks.md, "Memory over hours"). A threshold set explicitly is never
/// moved by glibc: a block at or above it is its own mapping, returned to the kernel when freed.
/// Blocks the node makes and frees at a steady rate above the threshold: Cyclone's receive
/// buffers and the GL driver's frame buffers, a few per second, whose mapping costs far less than
/// their use.

#include <cstddef>
#include <string>

namespace openral::hal
{

/// The mmap threshold the node holds: glibc's own initial value, so small and mid-sized blocks
/// stay in the arenas exactly as before and only the automatic raise is gone.
inline constexpr std::size_t kMmapThresholdBytes = 128 * 1024;

struct MallocPolicyResult
{
  bool ok{false};
  std::string message;
};

/// Fix the mmap threshold at kMmapThresholdBytes (which also fixes the trim threshold at its
/// default). Call once, first thing in main(). Not tick-safe.
MallocPolicyResult apply_malloc_policy();

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__MALLOC_POLICY_HPP_
