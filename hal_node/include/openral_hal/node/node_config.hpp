#ifndef OPENRAL_HAL__NODE__NODE_CONFIG_HPP_
#define OPENRAL_HAL__NODE__NODE_CONFIG_HPP_

/// @file
/// The node configuration file (config/<robot>/node.yaml) plus command-line overrides.
/// Configuration code: everything here may throw ConfigError, nothing is tick-safe.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "openral_hal/accumulator.hpp"
#include "openral_hal/lockstep_gate.hpp"
#include "openral_hal/stamp_check.hpp"

namespace openral::hal
{

struct RealtimeOptions
{
  int priority{0};  ///< SCHED_FIFO priority 1..99, 0 = leave the scheduler alone
  bool lock_memory{false};
  int cpu{-1};          ///< pin the tick thread to this CPU, -1 = no pinning
  bool require{false};  ///< failing to get any of the above is an error, not a warning
  int spin_us{0};       ///< busy-wait the last spin_us [us] before each deadline, 0 = sleep only
  int cpu_dma_latency_us{
      -1};  ///< hold idle CPUs to wake within this [us] (0 = poll), -1 = leave them
};

/// Command-line settings over node.yaml's: an unset field keeps the file's value.
struct NodeOverrides
{
  std::optional<std::string> backend;
  std::optional<std::string> layout;
  std::optional<double> rate_hz;
  std::optional<std::uint32_t> domain;
  std::optional<std::string> node_namespace;
  double duration_s{0.0};  ///< 0 = run until SIGINT/SIGTERM
  RealtimeOptions realtime;
  std::string enclave;  ///< SROS2 enclave; "" = the default (ROS_SECURITY_ENCLAVE_OVERRIDE wins)
  bool lockstep{false};
  double lockstep_wait_s{-1.0};                     ///< < 0: max_wait
  double lockstep_watchdog_s{0.0};                  ///< 0: no watchdog tick in lockstep
  std::optional<std::vector<std::string>> cameras;  ///< --cameras a,b | none
};

/// How the camera path renders: its own visual quality (docs/cameras.md has each setting's cost)
/// and GL back end.
struct CameraRender
{
  int shadow_size{0};   ///< shadow map side [px]; 0 = no shadows
  int multisamples{0};  ///< offscreen multisampling; 0 = none
  std::string gl;       ///< egl | osmesa | auto; "" = MUJOCO_GL, else auto (EGL, then OSMesa)
  /// robosuite: NodeConfig::robosuite_scene's meshes and materials, where installed (else the
  /// model's own geometry, said at start); primitive: the physics model's own geometry.
  std::string scene{"robosuite"};
};

struct NodeConfig
{
  std::filesystem::path robot_description;
  std::string backend{"mujoco"};  ///< mujoco | twin
  std::string layout;             ///< "" = description default
  double rate_hz{20.0};
  double max_wait_s{-1.0};  ///< < 0: one tick
  double cmd_vel_timeout_s{0.5};
  double command_timeout_s{1.0};
  double max_command_age_s{0.0};  ///< chunk stamp older than this → TOO_OLD; 0 = off
  double max_clock_skew_s{0.0};   ///< chunk stamp further ahead than this → FROM_FUTURE; 0 = off
  std::size_t pending_traces{8};
  std::uint32_t command_qos_depth{256};
  std::uint32_t status_every_ticks{1};
  std::uint32_t domain{0};
  double duration_s{0.0};                     ///< 0 = run until SIGINT/SIGTERM
  std::string node_name{"panda_mobile_hal"};  ///< the node's name in the ROS 2 graph
  std::string node_namespace{
      "/"};  ///< ROS 2 namespace of the node and every topic; normalized by validate()
  bool allow_hashless_writers{false};  ///< admit command writers that announce no RIHS01 hash
  std::vector<std::string> cameras;    ///< the description's cameras to render; [] = none
  CameraRender camera_render;
  RealtimeOptions realtime;
  std::string enclave;   ///< SROS2 enclave, "" = default (command line only)
  bool lockstep{false};  ///< tick when a trace is ready, not on the wall clock (command line only)
  double lockstep_wait_s{
      -1.0};  ///< lockstep: wall wait for a partial trace's chunks [s], < 0 = max_wait
  /// lockstep: wall silence after a trace before a watchdog tick [s]; 0 = none, the sim waits
  /// for its policy however long it thinks (command line only)
  double lockstep_watchdog_s{0.0};
  /// The Cyclone config the node gives the domain it creates when CYCLONEDDS_URI is unset (the
  /// executable's loopback-only default); never Cyclone's own default, which multicasts on
  /// every interface. The process environment is left as it is.
  std::filesystem::path fallback_cyclone_config;
  /// The render scene with robosuite's look (the executable's default): the same bodies and
  /// joints as the physics model, robosuite's visual meshes. Missing: cameras render the
  /// physics model's own geometry and the node says so.
  std::filesystem::path robosuite_scene;

  /// Load a node.yaml: unknown keys refused, every number range-checked before it is converted.
  /// @throws ConfigError naming the file and field.
  static NodeConfig load(const std::filesystem::path & path);
  /// load(path), then `overrides` on top, validated together. @throws ConfigError.
  static NodeConfig load(const std::filesystem::path & path, const NodeOverrides & overrides);
  /// Check ranges after CLI overrides and normalize the namespace. @throws ConfigError
  /// naming the field.
  void validate();
  /// Tick period [ns]: 1e9 / rate_hz rounded to the nearest whole nanosecond (rate_hz checked).
  std::int64_t period_ns() const;
  /// Seconds → ticks (rounded up, at least one) into the accumulator's config.
  AccumulatorConfig accumulator() const;
  /// The command reader's stamp limits [ns]; none in lockstep, which runs on sim time and whose
  /// replays re-send recorded stamps.
  StampLimits stamp_limits() const;
  /// Ticks to run: duration_s in ticks (at least one), 0 = unbounded.
  std::uint64_t max_ticks() const;
  /// Lockstep's wall-time waits: a partial trace's missing chunks lockstep_wait_s (default
  /// max_wait, itself one period by default), a watchdog tick lockstep_watchdog_s (0 = never).
  /// The accumulator still
  /// counts max_wait in ticks, so a replay ticks exactly as the recorded run whatever the wall
  /// waits.
  LockstepConfig lockstep_waits() const;
  /// The start-up warning when a full-horizon chunk (kMaxHorizon rows) outlasts
  /// command_timeout, or nothing.
  std::optional<std::string> horizon_warning() const;
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__NODE_CONFIG_HPP_
