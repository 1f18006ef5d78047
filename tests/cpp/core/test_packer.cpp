// Packer: one tick's TickCommand -> env action slots, driven only by the layout data.

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <limits>
#include <string>

#include "openral_hal/config_error.hpp"
#include "openral_hal/packer.hpp"
#include "openral_hal/robot_description.hpp"

namespace openral::hal
{
namespace
{

const RobotDescription & shipped_description()
{
  static const RobotDescription d =
      RobotDescription::load(std::string(OPENRAL_SOURCE_DIR) + "/config/panda_mobile/robot.yaml");
  return d;
}

/// Every commanded surface set to distinct, recognizable values.
TickCommand full_command()
{
  TickCommand cmd;
  cmd.trace_id = 17;
  cmd.base_twist.twist = {0.3, -0.2, 0.0, 0.0, 0.0, 0.75};
  cmd.cartesian.delta = {0.1, -0.2, 0.3, -0.4, 0.5, -0.6};
  cmd.gripper_commanded = true;
  cmd.gripper_opening = 0.05;
  return cmd;
}

class AdrLayoutTest : public ::testing::Test
{
protected:
  AdrLayoutTest() : packer_(shipped_description().layout("adr_panda_mobile")) {}
  Packer packer_;
  EnvAction out_;
};

class OmronLayoutTest : public ::testing::Test
{
protected:
  OmronLayoutTest() : packer_(shipped_description().layout("robosuite_panda_omron")) {}
  Packer packer_;
  EnvAction out_;
};

// ---------------------------------------------------------------- ADR-0028c 10-slot layout

TEST_F(AdrLayoutTest, default_layout_is_the_adr_one_with_ten_slots)
{
  EXPECT_EQ(shipped_description().default_layout, "adr_panda_mobile");
  EXPECT_EQ(packer_.size(), 10u);
}

TEST_F(AdrLayoutTest, base_twist_lands_in_slots_0_to_2_as_vx_vy_wz)
{
  packer_.pack(full_command(), out_);
  ASSERT_EQ(out_.size, 10u);
  EXPECT_EQ(out_.values[0], 0.3);
  EXPECT_EQ(out_.values[1], -0.2);
  EXPECT_EQ(out_.values[2], 0.75);
}

TEST_F(AdrLayoutTest, cartesian_delta_lands_in_slots_3_to_8_in_order)
{
  const TickCommand cmd = full_command();
  packer_.pack(cmd, out_);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(out_.values[3 + i], cmd.cartesian.delta[i]) << "slot " << 3 + i;
  }
}

TEST_F(AdrLayoutTest, commanded_gripper_opening_lands_in_slot_9_in_metres)
{
  packer_.pack(full_command(), out_);
  EXPECT_EQ(out_.values[9], 0.05);
}

TEST_F(AdrLayoutTest, uncommanded_gripper_holds_the_layout_default)
{
  TickCommand cmd = full_command();
  cmd.gripper_commanded = false;
  cmd.gripper_opening = 0.01;  // ignored while not commanded
  packer_.pack(cmd, out_);
  EXPECT_EQ(out_.values[9], 0.08);
}

TEST_F(AdrLayoutTest, empty_command_packs_zero_motion_and_the_gripper_default)
{
  packer_.pack(TickCommand{}, out_);
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(out_.values[i], 0.0) << "slot " << i;
  }
  EXPECT_EQ(out_.values[9], 0.08);
}

TEST_F(AdrLayoutTest, twist_components_the_layout_does_not_declare_are_not_packed)
{
  TickCommand cmd;
  cmd.base_twist.twist = {0.0, 0.0, 0.9, 0.8, 0.7, 0.0};  // vz, wx, wy: no slots for them
  packer_.pack(cmd, out_);
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(out_.values[i], 0.0) << "slot " << i;
  }
}

TEST_F(AdrLayoutTest, slots_beyond_the_layout_size_are_not_written)
{
  out_.values.fill(123.0);
  packer_.pack(full_command(), out_);
  for (std::size_t i = 10; i < kMaxEnvSlots; ++i) {
    EXPECT_EQ(out_.values[i], 123.0) << "slot " << i;
  }
}

TEST_F(AdrLayoutTest, joint_targets_travel_beside_the_slots_unchanged)
{
  TickCommand cmd = full_command();
  cmd.joints.arm = true;
  cmd.joints.base = false;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    cmd.joints.q[i] = 0.1 * static_cast<double>(i);
  }
  packer_.pack(cmd, out_);
  EXPECT_TRUE(out_.joints.arm);
  EXPECT_FALSE(out_.joints.base);
  EXPECT_EQ(out_.joints.q, cmd.joints.q);
}

// ---------------------------------------------------------------- robosuite PandaOmron 12-slot

TEST_F(OmronLayoutTest, layout_has_twelve_slots)
{
  EXPECT_EQ(packer_.size(), 12u);
  packer_.pack(full_command(), out_);
  EXPECT_EQ(out_.size, 12u);
}

TEST_F(OmronLayoutTest, arm_delta_lands_in_slots_0_to_5_unscaled)
{
  const TickCommand cmd = full_command();
  packer_.pack(cmd, out_);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(out_.values[i], cmd.cartesian.delta[i]) << "slot " << i;
  }
}

TEST_F(OmronLayoutTest, torso_holds_zero_and_mode_flag_holds_minus_one_whatever_is_commanded)
{
  packer_.pack(full_command(), out_);
  EXPECT_EQ(out_.values[6], 0.0);
  EXPECT_EQ(out_.values[11], -1.0);
  packer_.pack(TickCommand{}, out_);
  EXPECT_EQ(out_.values[6], 0.0);
  EXPECT_EQ(out_.values[11], -1.0);
}

TEST_F(OmronLayoutTest, full_speed_body_twist_maps_to_one_in_slots_7_to_9)
{
  TickCommand cmd;
  cmd.base_twist.twist = {1.0, 1.0, 0.0, 0.0, 0.0, 1.5};  // 1 m/s, 1 m/s, 1.5 rad/s
  packer_.pack(cmd, out_);
  EXPECT_DOUBLE_EQ(out_.values[7], 1.0);
  EXPECT_DOUBLE_EQ(out_.values[8], 1.0);
  EXPECT_DOUBLE_EQ(out_.values[9], 1.0);
  cmd.base_twist.twist = {-0.5, 0.25, 0.0, 0.0, 0.0, -0.75};
  packer_.pack(cmd, out_);
  EXPECT_DOUBLE_EQ(out_.values[7], -0.5);
  EXPECT_DOUBLE_EQ(out_.values[8], 0.25);
  EXPECT_DOUBLE_EQ(out_.values[9], -0.5);
}

TEST_F(OmronLayoutTest, closed_gripper_maps_to_plus_one_and_open_to_minus_one)
{
  TickCommand cmd;
  cmd.gripper_commanded = true;
  cmd.gripper_opening = 0.0;
  packer_.pack(cmd, out_);
  EXPECT_DOUBLE_EQ(out_.values[10], 1.0);
  cmd.gripper_opening = 0.08;
  packer_.pack(cmd, out_);
  EXPECT_DOUBLE_EQ(out_.values[10], -1.0);
  cmd.gripper_opening = 0.04;
  packer_.pack(cmd, out_);
  EXPECT_NEAR(out_.values[10], 0.0, 1e-12);
}

TEST_F(OmronLayoutTest, uncommanded_gripper_holds_the_open_default)
{
  packer_.pack(TickCommand{}, out_);
  EXPECT_EQ(out_.values[10], -1.0);
}

TEST_F(OmronLayoutTest, empty_command_packs_only_the_declared_defaults)
{
  packer_.pack(TickCommand{}, out_);
  const std::array<double, 12> expected = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -1.0, -1.0};
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(out_.values[i], expected[i]) << "slot " << i;
  }
}

// ---------------------------------------------------------------- unpack

void expect_unpack_inverts_pack(const Packer & packer, const TickCommand & cmd)
{
  EnvAction action;
  packer.pack(cmd, action);
  UnpackedAction u;
  ASSERT_TRUE(packer.unpack(action, u));
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(u.cartesian.delta[i], cmd.cartesian.delta[i], 1e-12) << "delta " << i;
  }
  // Only the planar components have slots; vz, wx, wy come back as 0.
  EXPECT_NEAR(u.base_twist.twist[0], cmd.base_twist.twist[0], 1e-12);
  EXPECT_NEAR(u.base_twist.twist[1], cmd.base_twist.twist[1], 1e-12);
  EXPECT_NEAR(u.base_twist.twist[5], cmd.base_twist.twist[5], 1e-12);
  EXPECT_EQ(u.base_twist.twist[2], 0.0);
  EXPECT_TRUE(u.has_gripper);
  EXPECT_NEAR(u.gripper_opening, cmd.gripper_opening, 1e-12);
}

TEST(PackerUnpack, unpack_inverts_pack_on_both_shipped_layouts)
{
  for (const char * name : {"adr_panda_mobile", "robosuite_panda_omron"}) {
    SCOPED_TRACE(name);
    const Packer packer(shipped_description().layout(name));
    expect_unpack_inverts_pack(packer, full_command());
    TickCommand edge;
    edge.base_twist.twist = {-1.0, 1.0, 0.0, 0.0, 0.0, 1.5};
    edge.cartesian.delta = {1, -1, 1, -1, 1, -1};
    edge.gripper_commanded = true;
    edge.gripper_opening = 0.0;
    expect_unpack_inverts_pack(packer, edge);
  }
}

TEST(PackerUnpack, uncommanded_gripper_unpacks_to_fully_open_on_both_layouts)
{
  for (const char * name : {"adr_panda_mobile", "robosuite_panda_omron"}) {
    const Packer packer(shipped_description().layout(name));
    EnvAction action;
    packer.pack(TickCommand{}, action);
    UnpackedAction u;
    ASSERT_TRUE(packer.unpack(action, u)) << name;
    EXPECT_NEAR(u.gripper_opening, 0.08, 1e-12) << name;
  }
}

TEST(PackerUnpack, unpack_refuses_a_wrong_size_and_leaves_output_untouched)
{
  const Packer packer(shipped_description().layout("adr_panda_mobile"));
  EnvAction action;
  packer.pack(full_command(), action);
  UnpackedAction u;
  u.gripper_opening = 7.0;
  for (const std::size_t size :
       {std::size_t{0}, std::size_t{9}, std::size_t{11}, std::size_t{12}}) {
    action.size = size;
    EXPECT_FALSE(packer.unpack(action, u)) << "size " << size;
    EXPECT_EQ(u.gripper_opening, 7.0);
  }
}

TEST(PackerUnpack, unpack_refuses_non_finite_slots_and_joint_targets)
{
  const Packer packer(shipped_description().layout("robosuite_panda_omron"));
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::signaling_NaN(),
        std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    for (std::size_t i = 0; i < packer.size(); ++i) {
      EnvAction action;
      packer.pack(full_command(), action);
      action.values[i] = bad;
      UnpackedAction u;
      EXPECT_FALSE(packer.unpack(action, u)) << "slot " << i;
    }
    EnvAction action;
    packer.pack(full_command(), action);
    action.joints.q[4] = bad;
    UnpackedAction u;
    EXPECT_FALSE(packer.unpack(action, u));
  }
}

// ---------------------------------------------------------------- layouts are data

ActionLayout two_slot_layout()
{
  // Gripper first, then yaw rate doubled: nothing about panda_mobile's layouts.
  ActionLayout layout;
  layout.name = "custom";
  layout.size = 3;
  LayoutSlice grip;
  grip.name = "grip";
  grip.source = SliceSource::kGripper;
  grip.start = 0;
  grip.fields = {0};
  grip.scale = {10.0};
  grip.offset = {0.0};
  grip.defaults = {0.5};
  LayoutSlice yaw;
  yaw.name = "yaw";
  yaw.source = SliceSource::kBodyTwist;
  yaw.start = 2;
  yaw.fields = {5};
  yaw.scale = {2.0};
  yaw.offset = {0.25};
  yaw.defaults = {0.0};
  layout.slices = {grip, yaw};
  layout.defaults = {0.5, 9.0, 0.0};  // slot 1 belongs to no slice
  return layout;
}

TEST(PackerLayout, a_layout_built_in_code_is_packed_as_declared)
{
  const Packer packer(two_slot_layout());
  EnvAction out;
  packer.pack(full_command(), out);
  ASSERT_EQ(out.size, 3u);
  EXPECT_DOUBLE_EQ(out.values[0], 0.5);  // 10 * 0.05
  EXPECT_EQ(out.values[1], 9.0);         // no slice: layout default
  EXPECT_DOUBLE_EQ(out.values[2], 2.0 * 0.75 + 0.25);
}

TEST(PackerLayout, layout_larger_than_max_env_slots_is_refused)
{
  ActionLayout layout = two_slot_layout();
  layout.size = kMaxEnvSlots + 1;
  layout.defaults.assign(layout.size, 0.0);
  EXPECT_THROW(Packer{layout}, ConfigError);
}

TEST(PackerLayout, zero_scale_is_refused_because_it_cannot_be_unpacked)
{
  ActionLayout layout = two_slot_layout();
  layout.slices[1].scale = {0.0};
  try {
    const Packer packer(layout);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError & e) {
    EXPECT_NE(std::string(e.what()).find("yaw"), std::string::npos) << e.what();
  }
}

TEST(PackerLayout, slice_running_past_the_layout_is_refused)
{
  ActionLayout layout = two_slot_layout();
  layout.slices[1].start = 3;
  EXPECT_THROW(Packer{layout}, ConfigError);
}

TEST(PackerLayout, defaults_not_matching_the_size_are_refused)
{
  ActionLayout layout = two_slot_layout();
  layout.defaults.pop_back();
  EXPECT_THROW(Packer{layout}, ConfigError);
}

TEST(PackerLayout, slice_tables_of_the_wrong_width_or_field_index_are_refused)
{
  ActionLayout layout = two_slot_layout();
  layout.slices[1].fields = {6};  // a twist row has components 0..5
  EXPECT_THROW(Packer{layout}, ConfigError);
  layout = two_slot_layout();
  layout.slices[0].offset.clear();
  EXPECT_THROW(Packer{layout}, ConfigError);
}

}  // namespace
}  // namespace openral::hal
