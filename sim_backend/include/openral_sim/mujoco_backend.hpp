#ifndef OPENRAL_SIM__MUJOCO_BACKEND_HPP_
#define OPENRAL_SIM__MUJOCO_BACKEND_HPP_

/// @file
/// MuJoCo 2.2 physics backend for panda_mobile: per tick, T / timestep substeps (see substeps()) of
/// mj_step1 -> controller -> mj_step2, with OSC_POSE (robosuite 1.5) for the cartesian delta,
/// joint-space PD for joint targets, finger position servos and a base velocity servo.
/// MuJoCo and Eigen stay behind a pimpl so this header pulls in neither.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "openral_sim/backend.hpp"

namespace openral::sim
{

/// Names the backend looks up in the MJCF besides the description's joints.
struct MujocoOptions
{
  std::string ee_site{"grip_site"};           ///< grasp point site (the OSC controls this)
  std::string arm_mount_body{"panda_link0"};  ///< OSC delta frame; moves with the base
  std::string object_body{"kettle"};          ///< graspable object (optional: "" or absent = none)
  std::string home_key{"home"};               ///< keyframe for the initial state and OSC posture
};

/// The physics world. Joints are resolved by the robot description's names (wire order):
/// the first 10 must be MJCF joints, each driven by exactly one actuator; the 11th (the
/// gripper) must be a fixed tendon over the two finger joints, each position-actuated.
class MujocoBackend final : public Backend
{
public:
  /// Load `description.model_path`, resolve joints / actuators / sites, allocate every buffer
  /// the step needs, reset to the home keyframe.
  /// @param layout_name  env action layout ("" = the description's default)
  /// @param period_ns    tick period; must be a positive integer multiple of the timestep
  /// @throws hal::ConfigError naming the path and MuJoCo's error for a missing/broken model,
  ///         the field for a non-integer period / timestep ratio, or a missing joint/actuator.
  /// @note Not tick-safe (setup).
  MujocoBackend(const hal::RobotDescription & description, const std::string & layout_name,
                std::int64_t period_ns, const MujocoOptions & options = MujocoOptions{});
  /// Frees the model and data. Not tick-safe.
  ~MujocoBackend() override;
  MujocoBackend(const MujocoBackend &) = delete;
  MujocoBackend & operator=(const MujocoBackend &) = delete;

  /// Unpack `action` through the layout (wrong size / non-finite -> kRejectedAction, previous
  /// commands held), then run the substeps. A non-finite physics state is rolled back to the
  /// tick's start (kDiverged). Time always advances by exactly one period.
  /// @note Tick-safe: no allocation, no exceptions, no locks, no logging.
  [[nodiscard]] StepResult step(const EnvAction & action) noexcept override;

  /// @note Tick-safe.
  void snapshot(Snapshot & out) const noexcept override;
  /// @note Tick-safe.
  std::int64_t period_ns() const noexcept override;
  /// @return "mujoco". @note Tick-safe.
  const char * name() const noexcept override { return "mujoco"; }
  /// nq: the renderer's state is the full qpos (base, arm, fingers, free object). Tick-safe.
  std::size_t visual_state_size() const noexcept override;
  /// @note Tick-safe (a copy of nq doubles).
  void copy_visual_state(double * out) const noexcept override;
  /// The MJCF this backend loaded (a renderer loads its own copy). Not tick-safe.
  std::filesystem::path model_path() const;

  /// Physics substeps per tick: period / timestep, or ceil(period / timestep) substeps of
  /// period / substeps when the period is not a whole number of the model's timestep.
  /// @note Tick-safe.
  int substeps() const noexcept;
  /// Length of each substep [s]: the model's timestep, or less (see substeps()). Tick-safe.
  double substep_s() const noexcept;
  /// The MJCF's own option timestep [s]. Tick-safe.
  double model_timestep_s() const noexcept;
  /// MuJoCo's own clock (mjData::time) [s]: advances only through mj_step2, so it tells
  /// whether T / timestep substeps really ran (the snapshot's sim_time_ns is the tick count
  /// times T by construction). @note Tick-safe.
  double mujoco_time() const noexcept;
  /// Ticks rolled back because the physics diverged (since construction / reset). Tick-safe.
  std::uint64_t divergences() const noexcept;
  /// Substeps that hit the contact / constraint budget (nconmax / njmax; MuJoCo drops the
  /// excess contacts). Tick-safe.
  std::uint64_t budget_overflows() const noexcept;
  /// Back to the home keyframe, time 0, commands cleared. @note Tick-safe (no allocation).
  void reset() noexcept;
  /// @return true. @note Tick-safe.
  bool can_reset() const noexcept override { return true; }
  /// The home keyframe (mj_resetDataKeyframe), then the base, arm and object qpos from `state`
  /// (object velocity zero), commands and controller state cleared, mj_forward. Sim time, the tick
  /// count, mujoco_time() and the divergence / overflow counters carry on. @return true.
  /// @note Tick-safe: mjData is reset in place, mj_forward uses its arena; no allocation.
  [[nodiscard]] bool reset(const InitialState & state) noexcept override;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Load the description's MJCF and check the description against it (joints, actuators, and
/// robot.yaml's [lower, upper] inside the MJCF joint ranges) without building a backend: the
/// digital twin holds the same limits as the physics, so it is held to the same model.
/// @throws hal::ConfigError naming the field. Not tick-safe (setup).
void check_description_against_model(const hal::RobotDescription & description,
                                     const MujocoOptions & options = {});

}  // namespace openral::sim

#endif  // OPENRAL_SIM__MUJOCO_BACKEND_HPP_
