#ifndef OPENRAL_SIM__BACKEND_HPP_
#define OPENRAL_SIM__BACKEND_HPP_

/// @file
/// The world the HAL drives: one step per tick, a snapshot after it. Implementations: the
/// MuJoCo backend (physics, mujoco_backend.hpp) and the digital twin (kinematic bookkeeping,
/// ADR-0028c, digital_twin.hpp).

#include <array>
#include <cstddef>
#include <cstdint>

#include "openral_hal/episode.hpp"
#include "openral_hal/robot_description.hpp"
#include "openral_hal/tick_command.hpp"

namespace openral::sim
{

using hal::EnvAction;
using hal::InitialState;
using hal::kJointCount;

/// State after a step, in docs/design.md §4 joint order. Plain data, fixed size.
struct Snapshot
{
  std::int64_t sim_time_ns{0};     ///< exactly ticks * period_ns (integer counter)
  std::uint64_t ticks{0};          ///< step() calls that advanced time
  std::uint64_t physics_steps{0};  ///< one per tick (MuJoCo substeps are not counted here)
  std::array<double, kJointCount> position{};        ///< [m] / [rad]; gripper = opening [m]
  std::array<double, kJointCount> velocity{};        ///< [m/s] / [rad/s]; gripper = opening rate
  std::array<double, kJointCount> effort{};          ///< [N] / [N·m] applied by the actuators
  std::array<double, 3> ee_position{};               ///< grasp point, world frame [m]
  std::array<double, 4> ee_orientation{0, 0, 0, 1};  ///< quaternion x, y, z, w (ROS order)
  std::array<double, 3> base_pose{};                 ///< x [m], y [m], yaw [rad] in the world
  double gripper_opening{0.0};                       ///< [m]
  bool has_object{false};
  std::array<double, 3> object_position{};  ///< the graspable object's world position [m]
  std::array<double, 4> object_orientation{0, 0, 0, 1};  ///< quaternion x, y, z, w
  std::array<double, 6> last_cartesian_delta{};          ///< last commanded OSC delta (normalized)
};

/// Result of one step. The step never throws; a refused action leaves the commands of the
/// previous tick in force and still advances time by one period.
enum class StepResult : std::uint8_t
{
  kOk,
  kRejectedAction,  ///< wrong size or non-finite value: ignored, previous commands held, time
                    ///< advanced
  kDiverged,        ///< physics produced NaN/Inf: state reset to the last good one, time advanced
};

/// The results' names, indexed by StepResult: the one list of them (the bindings' enum too).
inline constexpr std::array<const char *, 3> kStepResultNames = {"OK", "REJECTED_ACTION",
                                                                 "DIVERGED"};
static_assert(kStepResultNames.size() == static_cast<std::size_t>(StepResult::kDiverged) + 1);

/// @return "OK", "REJECTED_ACTION" or "DIVERGED", "UNKNOWN" for a value out of range. Tick-safe.
constexpr const char * step_result_name(StepResult result) noexcept
{
  const auto i = static_cast<std::size_t>(result);
  return i < kStepResultNames.size() ? kStepResultNames[i] : "UNKNOWN";
}

/// A world driven one tick at a time. Construction (in the implementations) is setup code and
/// throws hal::ConfigError; everything on this interface is tick-safe.
class Backend
{
public:
  virtual ~Backend() = default;

  /// Advance the world by exactly one tick period under `action`.
  /// @note Tick-safe: no allocation, no blocking, no exceptions, no logging.
  [[nodiscard]] virtual StepResult step(const EnvAction & action) noexcept = 0;

  /// Whether reset() starts episodes (the sim backends do). @note Tick-safe.
  virtual bool can_reset() const noexcept { return false; }

  /// Start a new episode from `state` (checked by hal::EpisodeRules): the world is put back as
  /// at load (controllers, servos and ramps included) and then set to `state`, so the same state
  /// and actions give the same episode whatever ran before. Sim time and the tick counters carry
  /// on: the next step() advances them by one period as always.
  /// @return false if this backend has no reset (nothing changed).
  /// @note Tick-safe: no allocation, no blocking, no exceptions, no logging.
  [[nodiscard]] virtual bool reset(const InitialState & state) noexcept
  {
    (void)state;
    return false;
  }

  /// Copy the current state into `out`. @note Tick-safe.
  virtual void snapshot(Snapshot & out) const noexcept = 0;

  /// @return the tick period this backend was configured with [ns]. @note Tick-safe.
  virtual std::int64_t period_ns() const noexcept = 0;

  /// @return "mujoco" or "twin". @note Tick-safe.
  virtual const char * name() const noexcept = 0;

  /// The size of the state a renderer draws the world from (MuJoCo's qpos); 0 for a backend
  /// nothing can render (the twin). @note Tick-safe.
  virtual std::size_t visual_state_size() const noexcept { return 0; }
  /// Copy that state into `out` (visual_state_size() values). @note Tick-safe.
  virtual void copy_visual_state(double * out) const noexcept { (void)out; }
};

}  // namespace openral::sim

#endif  // OPENRAL_SIM__BACKEND_HPP_
