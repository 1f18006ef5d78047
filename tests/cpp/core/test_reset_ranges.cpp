// The robot description's `reset:` section: the shipped ranges, and malformed sections refused
// with a message that names the field.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "openral_hal/config_error.hpp"
#include "openral_hal/robot_description.hpp"

namespace openral::hal
{
namespace
{

const std::string kDir = std::string(OPENRAL_SOURCE_DIR) + "/config/panda_mobile";

/// The shipped description with its reset section replaced by `section` ("" = none).
std::string with_reset(const std::string & section)
{
  std::ifstream in(kDir + "/robot.yaml");
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  const std::size_t at = text.find("\nreset:");
  EXPECT_NE(at, std::string::npos);
  return text.substr(0, at + 1) + section;
}

const char * const kSection = R"(reset:
  base: {base_x: [-0.1, 0.1], base_y: [0.0, 0.0], base_yaw: [-0.2, 0.2]}
  arm:
    panda_joint1: [-0.1, 0.1]
    panda_joint2: [-0.9, -0.7]
    panda_joint3: [-0.1, 0.1]
    panda_joint4: [-2.4, -2.3]
    panda_joint5: [-0.1, 0.1]
    panda_joint6: [1.5, 1.6]
    panda_joint7: [0.7, 0.8]
  object: {x: [0.9, 1.0], y: [-0.1, 0.1], yaw: [-0.5, 0.5], z: 0.6}
)";

/// `section` with `from` replaced by `to` (once).
std::string edited(std::string from, std::string to)
{
  std::string s = kSection;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

void expect_refused(const std::string & section, const std::string & field)
{
  try {
    (void)RobotDescription::parse(with_reset(section), kDir, "robot.yaml");
    ADD_FAILURE() << "expected ConfigError for:\n" << section;
  } catch (const ConfigError & e) {
    EXPECT_NE(std::string(e.what()).find("field '" + field + "'"), std::string::npos) << e.what();
  }
}

TEST(ResetRanges, shipped_description_declares_ranges_around_the_home_state)
{
  const RobotDescription d = RobotDescription::load(kDir + "/robot.yaml");
  ASSERT_TRUE(d.reset.has_value());
  const ResetRanges & r = *d.reset;
  EXPECT_LE(r.base[0].lo, 0.0);
  EXPECT_GE(r.base[0].hi, 0.0);
  EXPECT_LT(r.arm[3].lo, -2.35619449);  // the ready pose's joint4 lies inside its range
  EXPECT_GT(r.arm[3].hi, -2.35619449);
  EXPECT_LT(r.object[0].lo, 0.95);  // the kettle's home x
  EXPECT_GT(r.object[0].hi, 0.95);
  EXPECT_DOUBLE_EQ(r.object_z, 0.60);
}

TEST(ResetRanges, section_is_optional_and_parsed_when_present)
{
  EXPECT_FALSE(RobotDescription::parse(with_reset(""), kDir, "robot.yaml").reset.has_value());
  const RobotDescription d = RobotDescription::parse(with_reset(kSection), kDir, "robot.yaml");
  ASSERT_TRUE(d.reset.has_value());
  EXPECT_DOUBLE_EQ(d.reset->base[2].hi, 0.2);
  EXPECT_DOUBLE_EQ(d.reset->arm[1].lo, -0.9);
  EXPECT_DOUBLE_EQ(d.reset->object[2].lo, -0.5);
}

TEST(ResetRanges, inverted_or_malformed_range_is_named)
{
  expect_refused(edited("panda_joint2: [-0.9, -0.7]", "panda_joint2: [-0.7, -0.9]"),
                 "reset.arm.panda_joint2");
  expect_refused(edited("x: [0.9, 1.0]", "x: [0.9]"), "reset.object.x");
  expect_refused(edited("base_yaw: [-0.2, 0.2]", "base_yaw: [-0.2, .nan]"),
                 "reset.base.base_yaw[1]");
}

TEST(ResetRanges, range_outside_the_joint_limits_is_named)
{
  expect_refused(edited("panda_joint4: [-2.4, -2.3]", "panda_joint4: [-2.4, 0.0]"),
                 "reset.arm.panda_joint4");
  expect_refused(edited("base_x: [-0.1, 0.1]", "base_x: [-11.0, 0.1]"), "reset.base.base_x");
}

TEST(ResetRanges, missing_unknown_and_misplaced_keys_are_named)
{
  expect_refused(edited("    panda_joint7: [0.7, 0.8]\n", ""), "reset.arm.panda_joint7");
  expect_refused(edited("panda_joint1:", "panda_joint8:"), "reset.arm.panda_joint8");
  expect_refused(edited("base: {base_x", "base: {panda_joint1: [0, 0], base_x"),
                 "reset.base.panda_joint1");
  expect_refused(edited(", z: 0.6}", "}"), "reset.object.z");
  expect_refused(edited("z: 0.6}", "z: 0.6, roll: [0, 0]}"), "reset.object.roll");
  expect_refused(std::string(kSection) + "  gripper: [0, 0.08]\n", "reset.gripper");
}

}  // namespace
}  // namespace openral::hal
