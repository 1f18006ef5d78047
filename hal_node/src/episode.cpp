// Compiled with -ffp-contract=off (hal_node/CMakeLists.txt): the draw must round the same way on
// every platform, and a fused multiply-add in uniform() would not.
#include "openral_hal/episode.hpp"

#include <cmath>

namespace openral::hal
{
namespace
{

constexpr std::size_t kArmFirst = joints::kArmFirst;
constexpr double kQuaternionTolerance = 1e-3;

bool all_finite(const double * v, std::size_t n) noexcept
{
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

std::uint64_t SplitMix64::next() noexcept
{
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double SplitMix64::unit() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double SplitMix64::uniform(double lo, double hi) noexcept
{
  const double u = unit();
  return lo + (hi - lo) * u;
}

EpisodeRules::EpisodeRules(const RobotDescription & description) : ranges_(description.reset)
{
  for (std::size_t i = 0; i < kJointCount && i < description.joints.size(); ++i) {
    lower_[i] = description.joints[i].lower;
    upper_[i] = description.joints[i].upper;
  }
}

InitialState EpisodeRules::draw(std::uint64_t seed) const noexcept
{
  InitialState s;
  if (!ranges_) return s;
  const ResetRanges & r = *ranges_;
  SplitMix64 rng(seed);
  for (std::size_t i = 0; i < s.base_pose.size(); ++i) {
    s.base_pose[i] = rng.uniform(r.base[i].lo, r.base[i].hi);
  }
  for (std::size_t i = 0; i < s.arm.size(); ++i) {
    s.arm[i] = rng.uniform(r.arm[i].lo, r.arm[i].hi);
  }
  const double x = rng.uniform(r.object[0].lo, r.object[0].hi);
  const double y = rng.uniform(r.object[1].lo, r.object[1].hi);
  const double yaw = rng.uniform(r.object[2].lo, r.object[2].hi);
  s.object_pose = {x, y, r.object_z, 0.0, 0.0, std::sin(0.5 * yaw), std::cos(0.5 * yaw)};
  return s;
}

bool EpisodeRules::within_limits(InitialState & s) const noexcept
{
  if (!all_finite(s.base_pose.data(), s.base_pose.size()) ||
      !all_finite(s.arm.data(), s.arm.size()) ||
      !all_finite(s.object_pose.data(), s.object_pose.size())) {
    return false;
  }
  for (std::size_t i = 0; i < s.base_pose.size(); ++i) {
    if (s.base_pose[i] < lower_[i] || s.base_pose[i] > upper_[i]) return false;
  }
  for (std::size_t k = 0; k < s.arm.size(); ++k) {
    const std::size_t w = kArmFirst + k;
    if (s.arm[k] < lower_[w] || s.arm[k] > upper_[w]) return false;
  }
  double n2 = 0.0;
  for (std::size_t i = 3; i < 7; ++i) n2 += s.object_pose[i] * s.object_pose[i];
  const double n = std::sqrt(n2);
  if (!(std::abs(n - 1.0) <= kQuaternionTolerance)) return false;
  for (std::size_t i = 3; i < 7; ++i) s.object_pose[i] /= n;
  return true;
}

std::optional<ResetResult> EpisodeRules::prepare(const ResetAsk & ask,
                                                 InitialState & out) const noexcept
{
  if (ask.request_id == 0) return ResetResult::kRefusedInvalid;
  if (ask.has_initial_state) {
    out = ask.state;
  } else if (ranges_) {
    out = draw(ask.seed);
  } else {
    return ResetResult::kRefusedUnsupported;
  }
  // A drawn state is checked too: the ranges were checked against the limits at load, but this
  // keeps one definition of "a state the backend may be set to".
  if (!within_limits(out)) return ResetResult::kRefusedInvalid;
  return std::nullopt;
}

}  // namespace openral::hal
