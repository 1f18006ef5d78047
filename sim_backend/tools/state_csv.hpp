#ifndef OPENRAL_SIM_TOOLS__STATE_CSV_HPP_
#define OPENRAL_SIM_TOOLS__STATE_CSV_HPP_

/// @file
/// panda_mobile_render's input: a CSV of robot states, one frame a row. A header row names the
/// columns, which are found by name (extra columns are ignored):
///   name,base_x,base_y,base_yaw,panda_joint1..panda_joint7,panda_gripper,
///   obj_x,obj_y,obj_z,obj_qx,obj_qy,obj_qz,obj_qw
/// `name` is the output file stem, `panda_gripper` the finger opening [m], obj_* the object's
/// pose with the quaternion in ROS order (x, y, z, w).

#include <array>
#include <string>
#include <vector>

namespace openral::sim::tools
{

/// The columns of the wire's body joints (docs/design.md §4 order: the base, then the arm),
/// named as the joints of the MJCF they are rendered on.
inline constexpr std::array<const char *, 10> kBodyJointColumns = {
    "base_x",       "base_y",       "base_yaw",     "panda_joint1", "panda_joint2",
    "panda_joint3", "panda_joint4", "panda_joint5", "panda_joint6", "panda_joint7"};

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
