#include "openral_hal/node/node_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "openral_hal/config_error.hpp"
#include "openral_hal/ros_names.hpp"

namespace openral::hal
{
namespace
{

const std::set<std::string> kKnownKeys = {
  "robot_description", "backend", "layout", "rate_hz", "max_wait", "cmd_vel_timeout",
  "command_timeout", "pending_traces", "command_qos_depth", "status_every_ticks", "domain",
  "node_name", "namespace", "allow_hashless_writers"};

template <typename T>
void read(const YAML::Node & root, const char * key, T & out, const std::string & file, const char * expected)
{
  if (!root[key]) {
    return;
  }
  try {
    out = root[key].as<T>();
  } catch (const YAML::Exception &) {
    throw ConfigError(file + ": field '" + key + "': expected " + expected);
  }
}

std::uint32_t seconds_to_ticks(double s, std::int64_t period_ns)
{
  const double ticks = std::ceil(s * 1e9 / static_cast<double>(period_ns) - 1e-9);
  return static_cast<std::uint32_t>(std::max(1.0, ticks));
}

}  // namespace

NodeConfig NodeConfig::load(const std::filesystem::path & path)
{
  const std::string file = path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile &) {
    throw ConfigError(file + ": cannot open node config file");
  } catch (const YAML::Exception & e) {
    throw ConfigError(file + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) {
    throw ConfigError(file + ": expected a mapping of settings");
  }
  for (const auto & kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (kKnownKeys.count(key) == 0) {
      throw ConfigError(file + ": field '" + key + "': unknown setting");
    }
  }
  NodeConfig c;
  std::string description;
  read(root, "robot_description", description, file, "a path");
  if (description.empty()) {
    throw ConfigError(file + ": field 'robot_description': expected a path to robot.yaml");
  }
  const std::filesystem::path d(description);
  c.robot_description = d.is_absolute() ? d : (path.parent_path() / d).lexically_normal();
  read(root, "backend", c.backend, file, "mujoco or twin");
  read(root, "layout", c.layout, file, "a layout name");
  read(root, "rate_hz", c.rate_hz, file, "a number [Hz]");
  read(root, "max_wait", c.max_wait_s, file, "a number [s]");
  read(root, "cmd_vel_timeout", c.cmd_vel_timeout_s, file, "a number [s]");
  read(root, "command_timeout", c.command_timeout_s, file, "a number [s]");
  read(root, "pending_traces", c.pending_traces, file, "an integer");
  read(root, "command_qos_depth", c.command_qos_depth, file, "an integer");
  read(root, "status_every_ticks", c.status_every_ticks, file, "an integer");
  read(root, "domain", c.domain, file, "an integer 0..230");
  read(root, "node_name", c.node_name, file, "a ROS 2 node name");
  read(root, "namespace", c.node_namespace, file, "a ROS 2 namespace such as / or /robot1");
  read(root, "allow_hashless_writers", c.allow_hashless_writers, file, "true or false");
  c.validate();
  return c;
}

void NodeConfig::validate()
{
  const auto fail = [](const std::string & field, const std::string & expected) {
    throw ConfigError("node config: field '" + field + "': expected " + expected);
  };
  if (backend != "mujoco" && backend != "twin") fail("backend", "mujoco or twin, got '" + backend + "'");
  if (!(rate_hz > 0.0 && rate_hz <= 10000.0)) fail("rate_hz", "0 < rate_hz <= 10000");
  (void)period_ns();
  if (!(cmd_vel_timeout_s > 0.0)) fail("cmd_vel_timeout", "a positive number of seconds");
  if (!(command_timeout_s > 0.0)) fail("command_timeout", "a positive number of seconds");
  if (!std::isfinite(max_wait_s)) fail("max_wait", "a number of seconds");
  if (pending_traces < 1 || pending_traces > kMaxPendingTraces) fail("pending_traces", "1..16");
  if (command_qos_depth < 4 || command_qos_depth > 1024) fail("command_qos_depth", "4..1024");
  if (status_every_ticks < 1) fail("status_every_ticks", "at least 1");
  if (domain > 230) fail("domain", "0..230");
  if (duration_s < 0.0) fail("duration", "a non-negative number of seconds");
  if (realtime.priority < 0 || realtime.priority > 99) fail("rt-priority", "0..99");
  validate_node_name(node_name);
  node_namespace = normalize_namespace(node_namespace);
}

std::int64_t NodeConfig::period_ns() const
{
  const double ns = 1e9 / rate_hz;
  const double rounded = std::round(ns);
  if (std::abs(ns - rounded) > 1e-6) {
    throw ConfigError(
      "node config: field 'rate_hz': expected a rate whose period is a whole number of "
      "nanoseconds, got " + std::to_string(rate_hz));
  }
  return static_cast<std::int64_t>(rounded);
}

AccumulatorConfig NodeConfig::accumulator() const
{
  const std::int64_t t = period_ns();
  AccumulatorConfig a;
  if (max_wait_s < 0.0) {
    a.max_wait_ticks = 1;
  } else if (max_wait_s == 0.0) {
    a.max_wait_ticks = 0;  // flush partial traces on the tick they arrive
  } else {
    a.max_wait_ticks = seconds_to_ticks(max_wait_s, t);
  }
  a.cmd_vel_timeout_ticks = seconds_to_ticks(cmd_vel_timeout_s, t);
  a.command_timeout_ticks = seconds_to_ticks(command_timeout_s, t);
  a.pending_capacity = pending_traces;
  a.validate();
  return a;
}

}  // namespace openral::hal
