// Robot description: the shipped config/panda_mobile/robot.yaml, and malformed files refused
// with a message that names the offending field.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "openral_hal/config_error.hpp"
#include "openral_hal/robot_description.hpp"

namespace openral::hal
{
namespace
{

const std::string kShippedPath =
    std::string(OPENRAL_SOURCE_DIR) + "/config/panda_mobile/robot.yaml";

/// A small valid description; each malformed case below edits one line of it.
const char * const kValid = R"(
name: test_robot
model: models/robot.xml
joints:
  - {name: base_x,        lower: -10.0,   upper: 10.0,   velocity: 1.0, effort: 1500}
  - {name: base_y,        lower: -10.0,   upper: 10.0,   velocity: 1.0, effort: 1500}
  - {name: base_yaw,      lower: -31.4,   upper: 31.4,   velocity: 1.5, effort: 500}
  - {name: panda_joint1,  lower: -2.8973, upper: 2.8973, velocity: 2.175, effort: 87}
  - {name: panda_joint2,  lower: -1.7628, upper: 1.7628, velocity: 2.175, effort: 87}
  - {name: panda_joint3,  lower: -2.8973, upper: 2.8973, velocity: 2.175, effort: 87}
  - {name: panda_joint4,  lower: -3.0718, upper: -0.0698, velocity: 2.175, effort: 87}
  - {name: panda_joint5,  lower: -2.8973, upper: 2.8973, velocity: 2.61,  effort: 12}
  - {name: panda_joint6,  lower: -0.0175, upper: 3.7525, velocity: 2.61,  effort: 12}
  - {name: panda_joint7,  lower: -2.8973, upper: 2.8973, velocity: 2.61,  effort: 12}
  - {name: panda_gripper, lower: 0.0,     upper: 0.08,   velocity: 0.2,   effort: 70}
frames: [base_link, world]
end_effectors: [panda_hand]
command_limits:
  max_linear_speed: 0.5
default_layout: main
layouts:
  main:
    size: 10
    slices:
      - {name: base,    source: body_twist,      start: 0, fields: [vx, vy, wz]}
      - {name: arm,     source: cartesian_delta, start: 3, fields: [dx, dy, dz, ax, ay, az]}
      - {name: gripper, source: gripper,         start: 9, fields: [opening], default: [0.08]}
)";

/// kValid with the first occurrence of `from` replaced by `to` (which must exist).
std::string edit(const std::string & from, const std::string & to)
{
  std::string text = kValid;
  const auto pos = text.find(from);
  if (pos == std::string::npos) {
    ADD_FAILURE() << "test bug: '" << from << "' not in the valid description";
    return text;
  }
  return text.replace(pos, from.size(), to);
}

/// Parse `yaml`, expect a ConfigError whose message contains every one of `needles`.
void expect_refused(const std::string & yaml, std::initializer_list<const char *> needles)
{
  try {
    (void)RobotDescription::parse(yaml, "/base", "test.yaml");
    ADD_FAILURE() << "expected ConfigError for:\n" << yaml;
  } catch (const ConfigError & e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("test.yaml", 0), 0u) << "message should start with the source: " << msg;
    for (const char * n : needles) {
      EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' missing from: " << msg;
    }
  }
}

// ---------------------------------------------------------------- the shipped file

TEST(ShippedDescription, loads_eleven_joints_in_wire_order)
{
  const RobotDescription d = RobotDescription::load(kShippedPath);
  EXPECT_EQ(d.name, "panda_mobile");
  const char * const order[] = {"base_x",       "base_y",       "base_yaw",     "panda_joint1",
                                "panda_joint2", "panda_joint3", "panda_joint4", "panda_joint5",
                                "panda_joint6", "panda_joint7", "panda_gripper"};
  ASSERT_EQ(d.joints.size(), kJointCount);
  for (std::size_t i = 0; i < kJointCount; ++i) {
    EXPECT_EQ(d.joints[i].name, order[i]) << "joint " << i;
    EXPECT_EQ(d.joint_index(order[i]), i);
  }
}

TEST(ShippedDescription, carries_the_franka_datasheet_limits)
{
  const RobotDescription d = RobotDescription::load(kShippedPath);
  const auto & j4 = d.joints[d.joint_index("panda_joint4")];
  EXPECT_DOUBLE_EQ(j4.lower, -3.0718);
  EXPECT_DOUBLE_EQ(j4.upper, -0.0698);
  EXPECT_DOUBLE_EQ(j4.velocity, 2.175);
  EXPECT_DOUBLE_EQ(j4.effort, 87.0);
  const auto & j6 = d.joints[d.joint_index("panda_joint6")];
  EXPECT_DOUBLE_EQ(j6.lower, -0.0175);
  EXPECT_DOUBLE_EQ(j6.upper, 3.7525);
  EXPECT_DOUBLE_EQ(d.joints[d.joint_index("panda_joint7")].velocity, 2.61);
  const auto & gripper = d.joints[d.joint_index("panda_gripper")];
  EXPECT_DOUBLE_EQ(gripper.lower, 0.0);
  EXPECT_DOUBLE_EQ(gripper.upper, 0.08);
  for (const auto & j : d.joints) {
    EXPECT_LT(j.lower, j.upper) << j.name;
    EXPECT_GT(j.velocity, 0.0) << j.name;
  }
}

TEST(ShippedDescription, declares_frames_end_effector_limits_and_gains)
{
  const RobotDescription d = RobotDescription::load(kShippedPath);
  EXPECT_EQ(d.frames, (std::vector<std::string>{"base_link", "panda_link0", "world"}));
  EXPECT_EQ(d.end_effectors, (std::vector<std::string>{"panda_hand"}));
  EXPECT_DOUBLE_EQ(d.max_linear_speed, 1.0);
  EXPECT_DOUBLE_EQ(d.max_angular_speed, 1.5);
  EXPECT_DOUBLE_EQ(d.max_cartesian_delta, 1.0);
  EXPECT_DOUBLE_EQ(d.gains.kp, 150.0);
  EXPECT_DOUBLE_EQ(d.gains.kp_null, 10.0);
  EXPECT_DOUBLE_EQ(d.gains.output_max[0], 0.05);
  EXPECT_DOUBLE_EQ(d.gains.output_max[5], 0.5);
}

TEST(ShippedDescription, resolves_the_model_path_relative_to_the_file)
{
  const RobotDescription d = RobotDescription::load(kShippedPath);
  const std::filesystem::path expected =
      (std::filesystem::path(OPENRAL_SOURCE_DIR) / "sim_backend/models/panda_mobile.xml")
          .lexically_normal();
  EXPECT_EQ(d.model_path, expected);
}

TEST(ShippedDescription, ships_the_adr_and_panda_omron_layouts)
{
  const RobotDescription d = RobotDescription::load(kShippedPath);
  ASSERT_EQ(d.layouts.size(), 2u);
  const ActionLayout & adr = d.layout();
  EXPECT_EQ(adr.name, "adr_panda_mobile");
  EXPECT_EQ(adr.size, 10u);
  ASSERT_NE(adr.find("base"), nullptr);
  EXPECT_EQ(adr.find("base")->start, 0u);
  EXPECT_EQ(adr.find("base")->fields, (std::vector<std::size_t>{0, 1, 5}));
  EXPECT_EQ(adr.find("arm")->start, 3u);
  EXPECT_EQ(adr.find("arm")->width(), 6u);
  EXPECT_EQ(adr.find("gripper")->start, 9u);
  EXPECT_EQ(adr.find("torso"), nullptr);

  const ActionLayout & omron = d.layout("robosuite_panda_omron");
  EXPECT_EQ(omron.size, 12u);
  EXPECT_EQ(omron.find("arm")->start, 0u);
  EXPECT_EQ(omron.find("torso")->start, 6u);
  EXPECT_EQ(omron.find("torso")->source, SliceSource::kConstant);
  EXPECT_EQ(omron.find("base")->start, 7u);
  EXPECT_EQ(omron.find("gripper")->start, 10u);
  EXPECT_EQ(omron.find("mode")->start, 11u);
  EXPECT_EQ(omron.defaults[11], -1.0);
  EXPECT_EQ(omron.defaults[10], -1.0);
  EXPECT_DOUBLE_EQ(omron.find("base")->scale[2] * 1.5, 1.0);
}

TEST(ShippedDescription, unknown_layout_and_joint_names_throw)
{
  const RobotDescription d = RobotDescription::load(kShippedPath);
  EXPECT_THROW((void)d.layout("nope"), ConfigError);
  EXPECT_THROW((void)d.joint_index("panda_joint8"), ConfigError);
}

TEST(RobotDescriptionParse, the_valid_test_description_parses_with_defaults_filled_in)
{
  const RobotDescription d = RobotDescription::parse(kValid, "/base", "test.yaml");
  EXPECT_EQ(d.model_path, std::filesystem::path("/base/models/robot.xml"));
  EXPECT_DOUBLE_EQ(d.max_linear_speed, 0.5);
  EXPECT_DOUBLE_EQ(d.max_angular_speed, 1.5);  // not given: default
  EXPECT_DOUBLE_EQ(d.joints[0].effort, 1500.0);
  const ActionLayout & l = d.layout();
  EXPECT_EQ(l.defaults.size(), 10u);
  EXPECT_EQ(l.defaults[9], 0.08);
  EXPECT_EQ(l.find("base")->scale, (std::vector<double>{1.0, 1.0, 1.0}));
}

// ---------------------------------------------------------------- malformed files

// Config that would weaken the safety envelope is refused, one case each.
TEST(RobotDescriptionParse, misspelt_key_is_refused_not_ignored)
{
  expect_refused(edit("  max_linear_speed: 0.5", "  max_linear_sped: 0.2"),
                 {"command_limits.max_linear_sped", "unknown key"});
}

TEST(RobotDescriptionParse, misspelt_section_is_refused_not_dropped)
{
  expect_refused(edit("command_limits:", "command_limit:"), {"'command_limit'", "unknown key"});
}

TEST(RobotDescriptionParse, misspelt_joint_key_is_refused)
{
  expect_refused(edit("velocity: 2.175, effort: 87}", "velocity: 2.175, efort: 87}"),
                 {"joints[3].efort"});
}

TEST(RobotDescriptionParse, misspelt_slice_key_is_refused)
{
  expect_refused(edit("default: [0.08]}", "defaults: [0.08]}"),
                 {"slices[2].defaults", "unknown key"});
}

TEST(RobotDescriptionParse, empty_command_frame_list_is_refused)
{
  expect_refused(edit("end_effectors:", "command_frames: {body_twist: []}\nend_effectors:"),
                 {"command_frames.body_twist", "at least one frame"});
}

TEST(RobotDescriptionParse, non_positive_velocity_and_effort_are_refused)
{
  expect_refused(edit("velocity: 2.175, effort: 87}", "velocity: -2.175, effort: 87}"),
                 {"joints[3].velocity", "positive"});
  expect_refused(edit("velocity: 2.61,  effort: 12}", "velocity: 2.61,  effort: -12}"),
                 {"joints[7].effort", "positive"});
  expect_refused(edit("velocity: 1.0, effort: 1500}", "velocity: 1.0, effort: 0}"),
                 {"joints[0].effort", "positive"});
  expect_refused(edit("velocity: 1.0, effort: 1500}", "velocity: 0, effort: 1500}"),
                 {"joints[0].velocity", "positive"});
}

TEST(RobotDescriptionParse, empty_frame_list_means_the_default_frame_only)
{
  const RobotDescription d =
      RobotDescription::parse(edit("frames: [base_link, world]", "frames: []"), "/base", "t.yaml");
  EXPECT_TRUE(d.frames.empty());  // the decoder then accepts frame_id "" alone
}

TEST(RobotDescriptionParse, missing_top_level_field_is_named)
{
  expect_refused(edit("name: test_robot\n", ""), {"'name'", "present"});
  expect_refused(edit("frames: [base_link, world]\n", ""), {"'frames'"});
  expect_refused(edit("default_layout: main\n", ""), {"'default_layout'"});
}

TEST(RobotDescriptionParse, missing_joint_field_is_named_with_its_index)
{
  expect_refused(edit("upper: 1.7628, velocity: 2.175, ", "upper: 1.7628, "),
                 {"joints[4].velocity"});
  expect_refused(edit("{name: base_y,        lower: -10.0,", "{name: base_y,"),
                 {"joints[1].lower"});
}

TEST(RobotDescriptionParse, command_frames_must_be_declared_frames_of_a_known_surface)
{
  expect_refused(edit("frames: [base_link, world]",
                      "frames: [base_link, world]\ncommand_frames: {body_twist: [odom]}"),
                 {"command_frames.body_twist[0]", "'odom'"});
  expect_refused(edit("frames: [base_link, world]",
                      "frames: [base_link, world]\ncommand_frames: {gripper: [world]}"),
                 {"command_frames.gripper"});
}

TEST(RobotDescriptionLoad, shipped_file_names_the_frames_each_surface_runs_in)
{
  const RobotDescription d = RobotDescription::load(kShippedPath);
  EXPECT_EQ(d.body_twist_frames, (std::vector<std::string>{"base_link"}));
  EXPECT_EQ(d.cartesian_delta_frames, (std::vector<std::string>{"panda_link0", "base_link"}));
}

TEST(RobotDescriptionParse, wrong_type_is_named)
{
  expect_refused(edit("lower: -31.4", "lower: minus_pi"), {"joints[2].lower", "number"});
  expect_refused(edit("size: 10", "size: ten"), {"layouts.main.size"});
  expect_refused(edit("frames: [base_link, world]", "frames: base_link"), {"'frames'", "list"});
  expect_refused(edit("name: test_robot", "name: [a, b]"), {"'name'", "string"});
  expect_refused(edit("max_linear_speed: 0.5", "max_linear_speed: -0.5"),
                 {"command_limits.max_linear_speed", "positive"});
  expect_refused(edit("lower: 0.0,     upper: 0.08", "lower: 0.0,     upper: .nan"),
                 {"joints[10].upper", "finite"});
}

TEST(RobotDescriptionParse, wrong_joint_order_is_named)
{
  std::string yaml = edit("{name: base_x, ", "{name: TMP, ");
  yaml.replace(yaml.find("{name: base_y, "), 15, "{name: base_x, ");
  yaml.replace(yaml.find("{name: TMP, "), 12, "{name: base_y, ");
  expect_refused(yaml, {"joints[0].name", "'base_x'", "'base_y'"});
}

TEST(RobotDescriptionParse, wrong_joint_count_is_named)
{
  expect_refused(
      edit(
          "  - {name: panda_gripper, lower: 0.0,     upper: 0.08,   velocity: 0.2,   effort: 70}\n",
          ""),
      {"'joints'", "11 joints", "got 10"});
}

TEST(RobotDescriptionParse, inverted_joint_limits_are_named)
{
  expect_refused(edit("lower: -10.0,   upper: 10.0", "lower: 10.0,   upper: -10.0"),
                 {"joints[0].upper"});
}

TEST(RobotDescriptionParse, overlapping_slices_are_named)
{
  expect_refused(edit("source: cartesian_delta, start: 3", "source: cartesian_delta, start: 2"),
                 {"layouts.main.slices[1].start", "slot 2", "'base'"});
}

TEST(RobotDescriptionParse, slice_out_of_range_is_named)
{
  expect_refused(edit("source: gripper,         start: 9", "source: gripper,         start: 10"),
                 {"layouts.main.slices[2].start", "0..9"});
}

TEST(RobotDescriptionParse, unknown_source_is_named)
{
  expect_refused(edit("source: body_twist", "source: joint_velocity"),
                 {"layouts.main.slices[0].source", "'joint_velocity'"});
}

TEST(RobotDescriptionParse, unknown_field_is_named)
{
  expect_refused(edit("fields: [vx, vy, wz]", "fields: [vx, vy, yaw]"),
                 {"layouts.main.slices[0].fields[2]", "'yaw'"});
  expect_refused(edit("fields: [opening]", "fields: [vx]"),
                 {"layouts.main.slices[2].fields[0]", "opening"});
}

TEST(RobotDescriptionParse, per_slot_tables_of_the_wrong_width_are_named)
{
  expect_refused(edit("fields: [vx, vy, wz]}", "fields: [vx, vy, wz], scale: [1.0, 2.0]}"),
                 {"layouts.main.slices[0].scale", "3 values"});
  expect_refused(edit("default: [0.08]", "default: [0.08, 0.0]"),
                 {"layouts.main.slices[2].default"});
}

TEST(RobotDescriptionParse, duplicate_slice_name_is_named)
{
  expect_refused(edit("{name: arm,", "{name: base,"), {"layouts.main.slices[1].name", "'base'"});
}

TEST(RobotDescriptionParse, bad_default_layout_is_named)
{
  expect_refused(edit("default_layout: main", "default_layout: other"),
                 {"'default_layout'", "'other'"});
}

TEST(RobotDescriptionParse, overlong_frame_name_is_named)
{
  expect_refused(
      edit("frames: [base_link, world]", "frames: [base_link, " + std::string(33, 'w') + "]"),
      {"frames[1]"});
}

TEST(RobotDescriptionParse, text_that_is_not_yaml_is_refused)
{
  expect_refused("joints: [unterminated\n  - {", {"not valid YAML"});
  expect_refused("just a sentence, not a mapping", {"<root>", "mapping"});
  expect_refused("", {"<root>"});
}

TEST(RobotDescriptionParse, optional_sections_that_are_not_mappings_are_named)
{
  expect_refused(edit("command_limits:\n  max_linear_speed: 0.5", "command_limits: 5"),
                 {"'command_limits'", "mapping"});
  expect_refused(edit("command_limits:\n  max_linear_speed: 0.5", "controller: fast"),
                 {"'controller'", "mapping"});
  expect_refused(edit("command_limits:\n  max_linear_speed: 0.5", "command_limits: [1, 2]"),
                 {"'command_limits'", "mapping"});
}

TEST(RobotDescriptionParse, entries_that_are_not_mappings_are_named)
{
  expect_refused(
      edit("  - {name: base_y,        lower: -10.0,   upper: 10.0,   velocity: 1.0, effort: 1500}",
           "  - base_y"),
      {"joints[1]", "mapping"});
  expect_refused(
      edit("      - {name: base,    source: body_twist,      start: 0, fields: [vx, vy, wz]}",
           "      - base"),
      {"layouts.main.slices[0]", "mapping"});
  expect_refused(edit("  main:\n    size: 10", "  main: 10\n  other:\n    size: 10"),
                 {"layouts.main", "mapping"});
}

TEST(RobotDescriptionParse, layout_name_that_is_not_a_string_is_named)
{
  expect_refused(edit("  main:\n", "  [a, b]:\n"), {"layouts"});
}

TEST(RobotDescriptionParse, negative_or_fractional_slot_numbers_are_named)
{
  expect_refused(edit("start: 0,", "start: -1,"), {"layouts.main.slices[0].start", "non-negative"});
  expect_refused(edit("size: 10", "size: 10.5"), {"layouts.main.size"});
}

TEST(RobotDescriptionLoad, missing_file_is_refused_with_its_path)
{
  try {
    (void)RobotDescription::load("/nonexistent/robot.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError & e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("/nonexistent/robot.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace openral::hal
