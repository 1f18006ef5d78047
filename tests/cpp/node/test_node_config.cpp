#include "openral_hal/node/node_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <utility>

#include "openral_hal/config_error.hpp"

namespace openral::hal
{
namespace
{

std::filesystem::path write_config(const std::string & name, const std::string & text)
{
  const auto path =
      std::filesystem::temp_directory_path() / ("openral_node_config_" + name + ".yaml");
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string & text)
{
  std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::replace(name.begin(), name.end(), '/', '_');  // parameterized tests: "case/3"
  try {
    (void)NodeConfig::load(write_config(name, text));
  } catch (const ConfigError & e) {
    return e.what();
  }
  return "";
}

TEST(NodeConfig, shipped_config_loads_with_one_tick_max_wait)
{
  const NodeConfig c = NodeConfig::load(OPENRAL_SOURCE_DIR "/config/panda_mobile/node.yaml");
  EXPECT_EQ(c.backend, "mujoco");
  EXPECT_EQ(c.period_ns(), 50000000);
  EXPECT_TRUE(std::filesystem::exists(c.robot_description));
  const AccumulatorConfig a = c.accumulator();
  EXPECT_EQ(a.max_wait_ticks, 1u);
  EXPECT_EQ(a.cmd_vel_timeout_ticks, 10u);
  EXPECT_EQ(a.command_timeout_ticks, 20u);
}

TEST(NodeConfig, ros_identity_defaults_and_overrides)
{
  const NodeConfig c = NodeConfig::load(OPENRAL_SOURCE_DIR "/config/panda_mobile/node.yaml");
  EXPECT_EQ(c.node_name, "panda_mobile_hal");
  EXPECT_EQ(c.node_namespace, "/");
  EXPECT_FALSE(c.allow_hashless_writers);
  const NodeConfig d =
      NodeConfig::load(write_config("ros_identity",
                                    "robot_description: r.yaml\nnode_name: hal2\nnamespace: "
                                    "/robots/r_2\nallow_hashless_writers: true\n"));
  EXPECT_EQ(d.node_name, "hal2");
  EXPECT_EQ(d.node_namespace, "/robots/r_2");
  EXPECT_TRUE(d.allow_hashless_writers);
}

TEST(NodeConfig, bad_ros_names_are_refused_by_field)
{
  for (const char * bad : {"2hal", "hal-node", "a__b", "''"}) {
    EXPECT_NE(error_of(std::string("robot_description: r.yaml\nnode_name: ") + bad + "\n")
                  .find("'node_name'"),
              std::string::npos)
        << bad;
  }
  for (const char * bad : {"/robots/", "//a", "/a b", "/1a"}) {
    EXPECT_NE(error_of(std::string("robot_description: r.yaml\nnamespace: \"") + bad + "\"\n")
                  .find("'namespace'"),
              std::string::npos)
        << bad;
  }
  EXPECT_NE(error_of("robot_description: r.yaml\nallow_hashless_writers: maybe\n")
                .find("'allow_hashless_writers'"),
            std::string::npos);
}

TEST(NodeConfig, unknown_setting_is_refused_by_name)
{
  EXPECT_NE(error_of("robot_description: r.yaml\nrate_hzz: 20\n").find("'rate_hzz'"),
            std::string::npos);
}

TEST(NodeConfig, namespace_is_normalized_and_an_invalid_one_names_the_field)
{
  const auto path = write_config("namespace_ok", "robot_description: r.yaml\nnamespace: robot1\n");
  EXPECT_EQ(NodeConfig::load(path).node_namespace, "/robot1");
  EXPECT_NE(error_of("robot_description: r.yaml\nnamespace: /robot-1\n").find("'namespace'"),
            std::string::npos);
  EXPECT_NE(error_of("robot_description: r.yaml\nnamespace: /r1/\n").find("'namespace'"),
            std::string::npos);
}

TEST(NodeConfig, wrong_type_names_the_field)
{
  EXPECT_NE(error_of("robot_description: r.yaml\nrate_hz: fast\n").find("'rate_hz'"),
            std::string::npos);
}

TEST(NodeConfig, unknown_backend_names_the_field)
{
  EXPECT_NE(error_of("robot_description: r.yaml\nbackend: gazebo\n").find("'backend'"),
            std::string::npos);
}

TEST(NodeConfig, any_rate_runs_at_the_nearest_whole_nanosecond_period)
{
  NodeConfig c = NodeConfig::load(OPENRAL_SOURCE_DIR "/config/panda_mobile/node.yaml");
  for (const auto & [rate, period] :
       {std::pair{30.0, 33333333}, std::pair{3.0, 333333333}, std::pair{60.0, 16666667},
        std::pair{7.0, 142857143}, std::pair{1000.0, 1000000}, std::pair{125.0, 8000000}}) {
    c.rate_hz = rate;
    EXPECT_NO_THROW(c.validate()) << rate;
    EXPECT_EQ(c.period_ns(), period) << rate;
  }
  EXPECT_EQ(error_of("robot_description: r.yaml\nrate_hz: 3\n"), "");
  EXPECT_NE(error_of("robot_description: r.yaml\nrate_hz: 0\n").find("'rate_hz'"),
            std::string::npos);
}

TEST(NodeConfig, camera_scene_is_robosuite_by_default_or_primitive)
{
  const NodeConfig c = NodeConfig::load(OPENRAL_SOURCE_DIR "/config/panda_mobile/node.yaml");
  EXPECT_EQ(c.camera_render.scene, "robosuite");
  const NodeConfig p = NodeConfig::load(write_config(
      "scene_primitive", "robot_description: r.yaml\ncamera_render: {scene: primitive}\n"));
  EXPECT_EQ(p.camera_render.scene, "primitive");
  EXPECT_NE(error_of("robot_description: r.yaml\ncamera_render: {scene: fancy}\n")
                .find("'camera_render.scene'"),
            std::string::npos);
}

TEST(NodeConfig, missing_robot_description_is_refused)
{
  EXPECT_NE(error_of("rate_hz: 20\n").find("'robot_description'"), std::string::npos);
}

TEST(NodeConfig, broken_yaml_and_missing_file_are_refused_with_the_path)
{
  EXPECT_NE(error_of("rate_hz: [20\n").find("not valid YAML"), std::string::npos);
  try {
    (void)NodeConfig::load("/nonexistent/node.yaml");
    FAIL();
  } catch (const ConfigError & e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/node.yaml"), std::string::npos);
  }
}

// Numbers are range-checked as numbers, before any integer conversion can wrap them.
struct BadNumber
{
  const char * line;
  const char * field;
};

class NodeConfigRange : public ::testing::TestWithParam<BadNumber>
{
};

TEST_P(NodeConfigRange, out_of_range_value_is_refused_naming_the_field)
{
  const BadNumber b = GetParam();
  const std::string msg = error_of(std::string("robot_description: r.yaml\n") + b.line + "\n");
  EXPECT_NE(msg.find(std::string("'") + b.field + "'"), std::string::npos)
      << b.line << " -> " << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Fields, NodeConfigRange,
    ::testing::Values(
        BadNumber{"command_timeout: 214748364.85",
                  "command_timeout"},                           // wrapped to ~0 ticks before
        BadNumber{"cmd_vel_timeout: 1e12", "cmd_vel_timeout"},  // cmd_vel never active before
        BadNumber{"max_wait: 1e20", "max_wait"},                // flushed every partial before
        BadNumber{"command_timeout: .inf", "command_timeout"},
        BadNumber{"rate_hz: .nan", "rate_hz"}, BadNumber{"pending_traces: 2.5", "pending_traces"},
        BadNumber{"pending_traces: 99", "pending_traces"},
        BadNumber{"command_qos_depth: -1", "command_qos_depth"},
        BadNumber{"command_qos_depth: 4294967300", "command_qos_depth"},
        BadNumber{"domain: -3", "domain"}, BadNumber{"status_every_ticks: 0", "status_every_ticks"},
        BadNumber{"max_command_age: -1", "max_command_age"},
        BadNumber{"max_clock_skew: 1e9", "max_clock_skew"}));

TEST(NodeConfig, stamp_limits_are_in_nanoseconds_and_zero_is_off)
{
  const NodeConfig c = NodeConfig::load(OPENRAL_SOURCE_DIR "/config/panda_mobile/node.yaml");
  EXPECT_EQ(c.stamp_limits().max_age_ns, 500'000'000);
  EXPECT_EQ(c.stamp_limits().max_skew_ns, 50'000'000);
  EXPECT_EQ(NodeConfig{}.stamp_limits().max_age_ns, 0);
}

TEST(NodeConfig, warns_when_a_full_horizon_outlasts_the_command_timeout)
{
  NodeConfig c;
  c.rate_hz = 20;  // 64 rows = 3.2 s
  c.command_timeout_s = 1.0;
  ASSERT_TRUE(c.horizon_warning());
  EXPECT_NE(c.horizon_warning()->find("command_timeout"), std::string::npos);
  c.command_timeout_s = 3.2;
  EXPECT_FALSE(c.horizon_warning());
}

TEST(NodeConfig, seconds_round_up_to_whole_ticks)
{
  NodeConfig c;
  c.rate_hz = 100;
  c.max_wait_s = 0.015;
  c.cmd_vel_timeout_s = 0.001;
  const AccumulatorConfig a = c.accumulator();
  EXPECT_EQ(a.max_wait_ticks, 2u);
  EXPECT_EQ(a.cmd_vel_timeout_ticks, 1u);
}

TEST(NodeConfig, a_tick_spin_must_be_shorter_than_the_period)
{
  NodeConfig c;
  c.rate_hz = 500.0;  // 2000 us
  c.realtime.spin_us = 150;
  EXPECT_NO_THROW(c.validate());
  for (const int bad : {2000, -1}) {
    c.realtime.spin_us = bad;
    try {
      c.validate();
      ADD_FAILURE() << "spin-us " << bad << " accepted";
    } catch (const ConfigError & e) {
      EXPECT_NE(std::string(e.what()).find("'spin-us'"), std::string::npos) << e.what();
    }
  }
}

TEST(NodeConfig, a_cpu_wakeup_latency_is_off_or_not_negative)
{
  NodeConfig c;
  for (const int ok : {-1, 0, 100}) {
    c.realtime.cpu_dma_latency_us = ok;
    EXPECT_NO_THROW(c.validate()) << ok;
  }
  c.realtime.cpu_dma_latency_us = -2;
  try {
    c.validate();
    ADD_FAILURE() << "cpu-dma-latency-us -2 accepted";
  } catch (const ConfigError & e) {
    EXPECT_NE(std::string(e.what()).find("'cpu-dma-latency-us'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace openral::hal
