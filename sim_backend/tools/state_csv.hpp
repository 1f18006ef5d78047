#ifndef OPENRAL_SIM_TOOLS__STATE_CSV_HPP_
#define OPENRAL_SIM_TOOLS__STATE_CSV_HPP_

/// @file
/// panda_mobile_render's input: a CSV of robot states, one frame a row. A header row names the
/// columns, which are found by name (extra columns are ignored):
///   name, the wire's joints (idl/joints.json), obj_x,obj_y,obj_z,obj_qx,obj_qy,obj_qz,obj_qw
/// `name` is the output file stem, the gripper joint's column the finger opening [m], obj_* the
/// object's pose with the quaternion in ROS order (x, y, z, w).

#include <array>
#include <string>
#include <vector>

#include "openral_msgs/joints.hpp"

namespace openral::sim::tools
{

/// The wire's body joints (idl/joints.json: the base, then the arm) are columns
/// joints::kNames[0, kBodyJointCount), named as the joints of the MJCF they are rendered on; the
/// gripper's column is joints::kNames[joints::kGripperFirst].
inline constexpr std::size_t kBodyJointCount = joints::kBaseCount + joints::kArmCount;
static_assert(joints::kBaseFirst == 0 && joints::kArmFirst == joints::kBaseCount,
              "the body joints stand first on the wire, the base before the arm");

/// One row: the state one frame is rendered from.
struct StateRow
{
  std::string name;                   ///< output file stem, [A-Za-z0-9_.-]+
  std::array<double, 3> base_pose{};  ///< x [m], y [m], yaw [rad]
  std::array<double, 7> arm{};        ///< panda_joint1..7 [rad]
  double gripper = 0.0;               ///< opening [m]
  std::array<double, 7> object{};     ///< x, y, z [m], qx, qy, qz, qw (ROS order)
};

/// Read every row of the CSV at `path`. @throws std::invalid_argument naming the file, the line
/// and the column: a missing or duplicate column, a cell that is not a finite number, a name
/// that is not a plain file stem, a file without rows.
std::vector<StateRow> read_state_csv(const std::string & path);

/// Split one CSV line at commas, each cell trimmed of blanks.
std::vector<std::string> split_csv_line(const std::string & line);

}  // namespace openral::sim::tools

#endif  // OPENRAL_SIM_TOOLS__STATE_CSV_HPP_
