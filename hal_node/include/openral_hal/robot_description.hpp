#ifndef OPENRAL_HAL__ROBOT_DESCRIPTION_HPP_
#define OPENRAL_HAL__ROBOT_DESCRIPTION_HPP_

/// @file
/// The robot description file (config/<robot>/robot.yaml): joints in wire order with limits,
/// known frames and end effectors, command limits, controller gains and the action layouts.
/// Everything here is configuration: loading throws ConfigError, nothing is tick-safe except
/// reading the already-loaded fields.

#include <array>
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "openral_msgs/joints.hpp"

namespace openral::hal
{

struct JointSpec
{
  std::string name;
  double lower{0.0};     ///< [rad] or [m]
  double upper{0.0};     ///< [rad] or [m]
  double velocity{0.0};  ///< [rad/s] or [m/s]
  double effort{0.0};    ///< [N·m] or [N], > 0 (the arm torques are clipped to it)
};

/// Where a layout slice takes its values from.
/// A slice's fields are named by idl/row_fields.json, in this order (openral_msgs/row_fields.hpp).
enum class SliceSource
{
  kBodyTwist,       ///< a BODY_TWIST row's components
  kCartesianDelta,  ///< a CARTESIAN_DELTA row's components
  kGripper,         ///< a GRIPPER_POSITION row's opening
  kConstant,        ///< no command: the slice always holds its defaults
};

/// A named run of consecutive slots. Slot `start + i` receives
/// `scale[i] * component(fields[i]) + offset[i]`, or `defaults[i]` while nothing commands it.
struct LayoutSlice
{
  std::string name;
  SliceSource source{SliceSource::kConstant};
  std::size_t start{0};
  std::vector<std::size_t> fields;  ///< component indices into the source's row
  std::vector<double> scale;
  std::vector<double> offset;
  std::vector<double> defaults;
  std::size_t width() const noexcept { return defaults.size(); }
};

/// The env action vector as data: total size, the slices, and per-slot defaults.
struct ActionLayout
{
  std::string name;
  std::size_t size{0};
  std::vector<LayoutSlice> slices;
  std::vector<double> defaults;  ///< one per slot: the slice default, or 0 where no slice
  /// @return the slice called `name`, or nullptr. Not tick-safe (string compare); resolve once.
  const LayoutSlice * find(const std::string & slice_name) const;
};

/// A camera the MuJoCo backend can render (robot.yaml `cameras`; node.yaml selects which are).
struct CameraSpec
{
  std::string name;  ///< topics camera/<name>/...; robosuite's names, e.g. robot0_eye_in_hand
  std::string mjcf_camera;  ///< the MJCF camera it renders from
  int width{128};           ///< [px]
  int height{128};          ///< [px]
  double rate_hz{20.0};     ///< frames per second asked for; rounded to a whole tick interval
  bool depth{false};        ///< also publish depth/image_raw (32FC1, metres)
};

/// Operational-space and servo gains; defaults are robosuite 1.5's OSC_POSE values.
struct ControllerGains
{
  double kp{150.0};           ///< task stiffness [1/s²]
  double damping_ratio{1.0};  ///< kd = 2 ζ √kp
  double kp_null{10.0};       ///< nullspace posture stiffness [1/s²]
  std::array<double, 6> output_max{0.05, 0.05, 0.05, 0.5, 0.5, 0.5};  ///< [m], [rad] per tick
  double joint_kp{100.0};  ///< JOINT_POSITION PD stiffness [1/s²]
  double joint_damping_ratio{1.0};
  double base_kp{2.0};  ///< base position servo for 10/11-wide joint targets [1/s]
};

/// [lo, hi] of one value an episode reset draws.
struct DrawRange
{
  double lo{0.0};
  double hi{0.0};
};

/// The `reset:` section: the ranges a seeded episode reset draws its initial state from, each
/// value uniformly and independently (docs/episodes.md).
struct ResetRanges
{
  std::array<DrawRange, 3> base{};    ///< base_x [m], base_y [m], base_yaw [rad]
  std::array<DrawRange, 7> arm{};     ///< panda_joint1..7 [rad]
  std::array<DrawRange, 3> object{};  ///< x [m], y [m], yaw [rad] of the upright object
  double object_z{0.0};               ///< [m], not drawn: the height it rests at
};

struct RobotDescription
{
  std::string name;
  std::filesystem::path model_path;  ///< MJCF, resolved relative to the description file
  std::vector<JointSpec> joints;     ///< wire order: base_x, base_y, base_yaw, joint1..7, gripper
  std::vector<std::string> frames;   ///< accepted frame_id values ("" is always accepted)
  std::vector<std::string> end_effectors;  ///< accepted ee_name values ("" always accepted)
  /// frame_id values a surface is actually executed in (a subset of `frames`; empty = any of
  /// them). A twist stamped "world" must not be run as if it were in the base frame.
  std::vector<std::string> body_twist_frames;
  std::vector<std::string> cartesian_delta_frames;
  double max_linear_speed{1.0};     ///< |vx|, |vy| limit [m/s]
  double max_angular_speed{1.5};    ///< |wz| limit [rad/s]
  double max_cartesian_delta{1.0};  ///< normalized OSC delta bound
  ControllerGains gains;
  std::map<std::string, ActionLayout> layouts;
  std::string default_layout;
  std::vector<CameraSpec> cameras;  ///< may be empty
  /// Absent: a reset request must carry its initial state (a seeded one is refused).
  std::optional<ResetRanges> reset;

  /// Load and validate a description file. @throws ConfigError naming the path and field.
  static RobotDescription load(const std::filesystem::path & path);
  /// Parse YAML text; relative paths resolve against `base_dir`. @throws ConfigError.
  static RobotDescription parse(const std::string & yaml_text,
                                const std::filesystem::path & base_dir,
                                const std::string & source_name = "<string>");

  /// @return the named layout ("" = default). @throws ConfigError if unknown.
  const ActionLayout & layout(const std::string & layout_name = "") const;
  /// @return index of a joint in wire order. @throws ConfigError if unknown.
  std::size_t joint_index(const std::string & joint_name) const;
};

inline constexpr std::size_t kJointCount = joints::kCount;  ///< wire joints (idl/joints.json)

}  // namespace openral::hal

#endif  // OPENRAL_HAL__ROBOT_DESCRIPTION_HPP_
