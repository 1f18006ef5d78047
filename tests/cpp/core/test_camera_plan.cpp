#include "openral_hal/camera_plan.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "hal_fixtures.hpp"
#include "openral_hal/config_error.hpp"

namespace openral::hal
{
namespace
{

RobotDescription with_cameras()
{
  RobotDescription d = testing::shipped_description();
  d.cameras = {{"eye", "robot0_eye_in_hand", 128, 128, 20.0, false},
               {"left", "robot0_agentview_left", 224, 224, 10.0, true},
               {"odd", "robot0_agentview_right", 64, 64, 7.0, false}};
  return d;
}

TEST(CameraPlan, selection_order_and_ticks_between_frames)
{
  const auto plan = plan_cameras(with_cameras(), {"left", "eye"}, 100.0);
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan[0].spec.name, "left");
  EXPECT_EQ(plan[0].every_ticks, 10u);
  EXPECT_TRUE(plan[0].spec.depth);
  EXPECT_EQ(plan[1].spec.name, "eye");
  EXPECT_EQ(plan[1].every_ticks, 5u);
  EXPECT_TRUE(plan_cameras(with_cameras(), {}, 20.0).empty());
}

TEST(CameraPlan, refuses_what_cannot_be_rendered_as_asked)
{
  const RobotDescription d = with_cameras();
  EXPECT_THROW((void)plan_cameras(d, {"nope"}, 20.0), ConfigError);
  EXPECT_THROW((void)plan_cameras(d, {"eye", "eye"}, 20.0), ConfigError);
  try {
    (void)plan_cameras(d, {"nope"}, 20.0);
  } catch (const ConfigError & e) {
    EXPECT_NE(std::string(e.what()).find("it has: eye, left, odd"), std::string::npos) << e.what();
  }
}

TEST(CameraPlan, a_rate_off_the_tick_grid_is_rounded_to_whole_ticks_never_refused)
{
  const RobotDescription d = with_cameras();
  EXPECT_EQ(plan_cameras(d, {"odd"}, 20.0)[0].every_ticks, 3u);  // 20 / 7 = 2.86
  EXPECT_EQ(plan_cameras(d, {"eye"}, 10.0)[0].every_ticks, 1u);  // faster than the tick
  EXPECT_EQ(plan_cameras(d, {"eye"}, 25.0)[0].every_ticks, 1u);  // 1.25
  EXPECT_EQ(plan_cameras(d, {"eye"}, 50.0)[0].every_ticks, 3u);  // 2.5, half away from zero
  EXPECT_EQ(plan_cameras(d, {"eye"}, 1000.0)[0].every_ticks, 50u);
  EXPECT_EQ(plan_cameras(d, {"eye"}, 30.0)[0].every_ticks, 2u);  // 1.5
  const PlannedCamera p = plan_cameras(d, {"eye"}, 25.0)[0];
  EXPECT_DOUBLE_EQ(p.published_rate_hz(25.0), 25.0);
  EXPECT_DOUBLE_EQ(plan_cameras(d, {"eye"}, 1000.0)[0].published_rate_hz(1000.0), 20.0);
  EXPECT_THROW((void)frame_interval_ticks(20.0, 0.0), ConfigError);
  EXPECT_THROW((void)frame_interval_ticks(20.0, -1.0), ConfigError);
  EXPECT_THROW((void)frame_interval_ticks(0.0, 20.0), ConfigError);
}

TEST(CameraPlan, command_line_list)
{
  EXPECT_TRUE(parse_camera_list("none").empty());
  EXPECT_TRUE(parse_camera_list("").empty());
  EXPECT_EQ(parse_camera_list("a,b"), (std::vector<std::string>{"a", "b"}));
  EXPECT_THROW((void)parse_camera_list("a,,b"), ConfigError);
  EXPECT_THROW((void)parse_camera_list("a,"), ConfigError);
}

/// The shipped robot.yaml without its cameras section.
std::string shipped_text_without_cameras()
{
  std::ifstream in(OPENRAL_SOURCE_DIR "/config/panda_mobile/robot.yaml");
  std::string text, line;
  bool skipping = false;
  while (std::getline(in, line)) {
    if (line.rfind("cameras:", 0) == 0)
      skipping = true;
    else if (skipping && line.rfind("  -", 0) != 0)
      skipping = false;
    if (!skipping) text += line + "\n";
  }
  return text;
}

TEST(CameraSpecs, robot_yaml_cameras_are_parsed_and_checked)
{
  const std::string base = shipped_text_without_cameras();
  const auto parse = [&](const std::string & cameras) {
    return RobotDescription::parse(base + "\ncameras:\n" + cameras,
                                   OPENRAL_SOURCE_DIR "/config/panda_mobile", "robot.yaml");
  };
  const RobotDescription d = parse(
      "  - {name: eye, camera: robot0_eye_in_hand, width: 64, height: 48, rate_hz: 10, depth: "
      "true}\n"
      "  - {name: robot0_agentview_left}\n");
  ASSERT_EQ(d.cameras.size(), 2u);
  EXPECT_EQ(d.cameras[0].mjcf_camera, "robot0_eye_in_hand");
  EXPECT_EQ(d.cameras[0].width, 64);
  EXPECT_EQ(d.cameras[0].height, 48);
  EXPECT_DOUBLE_EQ(d.cameras[0].rate_hz, 10.0);
  EXPECT_TRUE(d.cameras[0].depth);
  EXPECT_EQ(d.cameras[1].mjcf_camera, "robot0_agentview_left");  // defaults to the name
  EXPECT_EQ(d.cameras[1].width, 128);
  EXPECT_THROW((void)parse("  - {name: a, width: 8}\n"), ConfigError);
  EXPECT_THROW((void)parse("  - {name: a, rate_hz: 0}\n"), ConfigError);
  EXPECT_THROW((void)parse("  - {name: a/b}\n"), ConfigError);
  EXPECT_THROW((void)parse("  - {name: a}\n  - {name: a}\n"), ConfigError);
  EXPECT_THROW((void)parse("  - {name: a, fps: 3}\n"), ConfigError);
}

}  // namespace
}  // namespace openral::hal
