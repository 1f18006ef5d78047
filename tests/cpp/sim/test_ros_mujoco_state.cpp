// The ROS <-> MuJoCo state mapping: quaternion order, the object's free joint, the fingers, and
// the base and arm addresses.

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "openral_sim/ros_mujoco_state.hpp"

namespace openral::sim
{
namespace
{

/// A layout with every address distinct and out of order, as a real model's are.
QposLayout scattered_layout()
{
  QposLayout l;
  l.qpos = {12, 11, 10, 0, 1, 2, 3, 4, 5, 6};
  l.finger_qpos = {8, 7};
  l.object_qpos = 13;
  return l;
}

TEST(RosMujocoState, quaternion_orders_convert_both_ways)
{
  const std::array<double, 4> xyzw = {0.1, 0.2, 0.3, 0.9};
  const std::array<double, 4> wxyz = wxyz_from_xyzw(xyzw);
  EXPECT_EQ(wxyz, (std::array<double, 4>{0.9, 0.1, 0.2, 0.3}));
  EXPECT_EQ(xyzw_from_wxyz(wxyz.data()), xyzw);
}

TEST(RosMujocoState, object_pose_goes_onto_the_free_joint_with_w_first_and_back)
{
  const QposLayout l = scattered_layout();
  std::vector<double> qpos(20, -1.0);
  write_object_pose(l, {1.0, 2.0, 3.0, 0.1, 0.2, 0.3, 0.9}, qpos.data());
  EXPECT_EQ(std::vector<double>(qpos.begin() + 13, qpos.begin() + 20),
            (std::vector<double>{1.0, 2.0, 3.0, 0.9, 0.1, 0.2, 0.3}));
  std::array<double, 3> position{};
  std::array<double, 4> orientation{};
  ASSERT_TRUE(read_object_pose(l, qpos.data(), position, orientation));
  EXPECT_EQ(position, (std::array<double, 3>{1.0, 2.0, 3.0}));
  EXPECT_EQ(orientation, (std::array<double, 4>{0.1, 0.2, 0.3, 0.9}));
}

TEST(RosMujocoState, a_model_without_an_object_reads_and_writes_no_object)
{
  QposLayout l = scattered_layout();
  l.object_qpos = -1;
  std::vector<double> qpos(20, -1.0);
  write_object_pose(l, {1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0}, qpos.data());
  EXPECT_EQ(qpos, std::vector<double>(20, -1.0));
  std::array<double, 3> position{};
  std::array<double, 4> orientation{};
  EXPECT_FALSE(read_object_pose(l, qpos.data(), position, orientation));
}

TEST(RosMujocoState, gripper_opening_is_shared_equally_by_the_fingers)
{
  const QposLayout l = scattered_layout();
  std::vector<double> qpos(20, 0.0);
  write_gripper(l, 0.06, qpos.data());
  EXPECT_DOUBLE_EQ(qpos[7], 0.03);
  EXPECT_DOUBLE_EQ(qpos[8], 0.03);
  EXPECT_DOUBLE_EQ(read_gripper(l, qpos.data()), 0.06);
}

TEST(RosMujocoState, base_pose_and_arm_go_to_their_joints_addresses)
{
  const QposLayout l = scattered_layout();
  std::vector<double> qpos(20, 0.0);
  write_base_and_arm(l, {0.5, -0.25, 0.1}, {1, 2, 3, 4, 5, 6, 7}, qpos.data());
  EXPECT_EQ(qpos[12], 0.5);
  EXPECT_EQ(qpos[11], -0.25);
  EXPECT_EQ(qpos[10], 0.1);
  EXPECT_EQ(std::vector<double>(qpos.begin(), qpos.begin() + 7),
            (std::vector<double>{1, 2, 3, 4, 5, 6, 7}));
}

}  // namespace
}  // namespace openral::sim
