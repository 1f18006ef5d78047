#ifndef OPENRAL_SIM__SCRIPTED_PICK_HPP_
#define OPENRAL_SIM__SCRIPTED_PICK_HPP_

/// @file
/// A scripted, closed-loop pick of the handled object, driven only by what a remote client sees
/// in the snapshot (EE pose, object pose, gripper opening, base pose) and emitting one tick's
/// typed commands (base twist, OSC delta, gripper opening). The Python demo client replays the
/// same phases and gains over DDS; sim_backend/README.md documents them.
///
/// Phases (all positions world frame; "handle" = object position + R_object * handle_offset):
///   kDrive    gripper open; base vx = clamp(k_base (d - reach), 0, v_base) where d is the
///             handle's distance ahead of the base along its heading; done when |d - reach| < tol.
///   kAlign    EE to handle + (0, 0, hover).
///   kDescend  EE to handle + (0, 0, grasp_dz).
///   kClose    gripper 0, EE held at the grasp point for close_ticks.
///   kLift     EE to grasp point + (0, 0, lift).
///   kHold     EE held there for hold_ticks, then kDone.
/// EE servo: delta_pos = clip(k_pos * R_base^T (target - ee) / 0.05, +-max_delta); orientation
/// held at the EE orientation of the first tick: delta_rot = clip(k_rot * R_base^T rotvec(R_des
/// R_ee^T) / 0.5, +-max_delta). Every phase times out after `phase_timeout` ticks -> kFailed.

#include <array>
#include <cstddef>
#include <cstdint>

#include "openral_hal/tick_command.hpp"
#include "openral_sim/backend.hpp"

namespace openral::sim
{

enum class PickPhase : std::uint8_t
{
  kDrive,
  kAlign,
  kDescend,
  kClose,
  kLift,
  kHold,
  kDone,
  kFailed,
};

/// The phases' names, indexed by PickPhase: the one list of them (the bindings' enum too).
inline constexpr std::array<const char *, 8> kPickPhaseNames = {
    "DRIVE", "ALIGN", "DESCEND", "CLOSE", "LIFT", "HOLD", "DONE", "FAILED"};
static_assert(kPickPhaseNames.size() == static_cast<std::size_t>(PickPhase::kFailed) + 1);

/// @return "DRIVE", "ALIGN", ..., "UNKNOWN" for a value out of range. Tick-safe.
constexpr const char * pick_phase_name(PickPhase phase) noexcept
{
  const auto i = static_cast<std::size_t>(phase);
  return i < kPickPhaseNames.size() ? kPickPhaseNames[i] : "UNKNOWN";
}

struct PickScriptParams
{
  std::array<double, 3> handle_offset{0.0, 0.0, 0.12};  ///< handle centre in the object frame [m]
  double reach{0.55};         ///< handle distance ahead of the base origin to stop at [m]
  double k_base{1.5};         ///< drive gain [1/s]
  double v_base{0.3};         ///< drive speed cap [m/s]
  double base_tol{0.01};      ///< [m]
  double hover{0.10};         ///< pre-grasp height above the handle [m]
  double grasp_dz{0.0};       ///< grasp point relative to the handle centre [m]
  double lift{0.15};          ///< lift height [m]
  double k_pos{1.0};          ///< EE position gain (1 = whole error as this tick's goal)
  double k_rot{1.0};          ///< EE orientation gain
  double max_delta{0.5};      ///< normalized delta cap per axis
  double align_tol{0.01};     ///< [m]
  double descend_tol{0.005};  ///< [m]
  double lift_tol{0.01};      ///< [m]
  int close_ticks{12};        ///< ticks with the gripper commanded closed before lifting
  int hold_ticks{40};         ///< ticks holding the lifted object
  int phase_timeout{200};     ///< ticks before a phase gives up
  double open_width{0.08};    ///< [m]
  double closed_width{0.0};   ///< [m]
};

class ScriptedPick
{
public:
  /// Starts in kDrive. Tick-safe (no allocation).
  explicit ScriptedPick(const PickScriptParams & params = PickScriptParams{}) noexcept;

  /// One tick of the script: read `s`, advance the phase, return the typed commands for the
  /// next step. Tick-safe (plain arithmetic).
  hal::TickCommand next(const Snapshot & s) noexcept;

  /// Current phase. Tick-safe.
  PickPhase phase() const noexcept { return phase_; }
  /// Handle position captured at the start of kDescend [m]. Tick-safe.
  const std::array<double, 3> & grasp_point() const noexcept { return grasp_; }

private:
  /// Switch phase, restart the phase tick counter. Tick-safe.
  void enter(PickPhase phase) noexcept;

  PickScriptParams p_;
  PickPhase phase_{PickPhase::kDrive};
  int phase_ticks_{0};
  bool have_orientation_{false};
  std::array<double, 4> hold_orientation_{0, 0, 0, 1};  ///< x, y, z, w
  std::array<double, 3> grasp_{};
  std::array<double, 3> lift_target_{};
};

}  // namespace openral::sim

#endif  // OPENRAL_SIM__SCRIPTED_PICK_HPP_
