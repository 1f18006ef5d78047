#ifndef OPENRAL_HAL__EPISODE_HPP_
#define OPENRAL_HAL__EPISODE_HPP_

/// @file
/// Episode reset rules (docs/episodes.md), with no DDS in them: the state an episode starts
/// from, the seeded draw of one from the robot description's `reset:` ranges, and the checks a
/// requested state must pass before the tick may set a backend to it.
///
/// The draw is the same on every platform: SplitMix64 (Steele, Lea, Flood 2014) gives the
/// 64-bit words, the top 53 bits of each become a double in [0, 1), and lo + (hi - lo) u puts it
/// in its range, compiled without floating-point contraction (an FMA would round differently).
/// The values are drawn in a fixed order: base x, y, yaw, panda_joint1..7, object x, y, yaw.

#include <array>
#include <cstdint>
#include <optional>

#include "openral_hal/robot_description.hpp"
#include "openral_msgs/reset_request_constants.hpp"

namespace openral::hal
{

namespace reset_result = openral_msgs::msg::ResetRequest_Constants;

/// What became of a reset request; the values are ResetRequest.msg's result codes.
enum class ResetResult : std::uint8_t
{
  kNone = reset_result::RESULT_NONE,
  kDone = reset_result::RESULT_DONE,
  kRefusedNotHeld = reset_result::REFUSED_NOT_HELD,
  kRefusedInvalid = reset_result::REFUSED_INVALID,
  kRefusedUnsupported = reset_result::REFUSED_UNSUPPORTED,
};

/// The state a backend is reset to. Everything not named here (gripper, velocities, controller
/// state) starts as at load: hand open, at rest.
struct InitialState
{
  std::array<double, 3> base_pose{};  ///< x [m], y [m], yaw [rad]
  std::array<double, 7> arm{};        ///< panda_joint1..7 [rad]
  /// The graspable object: x, y, z [m], qx, qy, qz, qw (ROS order). A backend without an
  /// object ignores it.
  std::array<double, 7> object_pose{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0};
};

/// A reset request as it arrived, before any check. Plain data.
struct ResetAsk
{
  std::uint64_t request_id{0};
  std::uint64_t seed{0};
  bool has_initial_state{false};
  InitialState state;  ///< used only when has_initial_state
};

/// Platform-independent pseudo-random words and unit doubles. Tick-safe (plain arithmetic).
class SplitMix64
{
public:
  explicit constexpr SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}
  /// The next 64-bit word. Tick-safe.
  std::uint64_t next() noexcept;
  /// Uniform in [0, 1): the top 53 bits of next() times 2^-53 (exact). Tick-safe.
  double unit() noexcept;
  /// Uniform in [lo, hi) (lo when lo == hi). Tick-safe.
  double uniform(double lo, double hi) noexcept;

private:
  std::uint64_t state_;
};

/// Turns requests into initial states: draws a seeded one, or checks a given one against the
/// description's joint limits. A plain class; everything after construction is tick-safe.
class EpisodeRules
{
public:
  /// Copies the joint limits and the reset ranges (absent: only explicit states are accepted).
  /// Not tick-safe (setup).
  explicit EpisodeRules(const RobotDescription & description);

  /// The initial state for `ask` into `out`. @return the refusal, or nullopt when `out` is a
  /// state to reset to: request_id 0, a non-finite value, a base or arm value outside its joint
  /// limits, or an object orientation that is not a unit quaternion (|q| outside 1 ± 1e-3; within
  /// it, q is normalized) → kRefusedInvalid; a seeded request without declared ranges →
  /// kRefusedUnsupported. Tick-safe.
  [[nodiscard]] std::optional<ResetResult> prepare(const ResetAsk & ask,
                                                   InitialState & out) const noexcept;

  /// The seeded draw (requires has_ranges()). Tick-safe.
  [[nodiscard]] InitialState draw(std::uint64_t seed) const noexcept;

  /// Whether the description declares reset ranges (seeded requests can be drawn). Tick-safe.
  bool has_ranges() const noexcept { return ranges_.has_value(); }

private:
  [[nodiscard]] bool within_limits(InitialState & state) const noexcept;

  std::array<double, kJointCount> lower_{};
  std::array<double, kJointCount> upper_{};
  std::optional<ResetRanges> ranges_;
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__EPISODE_HPP_
