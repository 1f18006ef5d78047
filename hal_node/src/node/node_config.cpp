#include "openral_hal/node/node_config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "../yaml_fields.hpp"
#include "openral_hal/config_error.hpp"
#include "openral_hal/node/backend_factory.hpp"
#include "openral_hal/ros_names.hpp"

namespace openral::hal
{
namespace
{

/// A numeric setting's accepted range. Checked on the double the file or flag gave, before any
/// conversion: a huge value must be refused, never wrapped through an integer cast.
struct Field
{
  const char * key;
  double lo;
  double hi;
  bool lo_open;  ///< lo itself is refused
  bool integer;
  const char * unit;
};

// Upper bounds keep every seconds -> ticks conversion far inside uint32 at the highest rate.
constexpr Field kRate{"rate_hz", 0.0, 10000.0, true, false, "Hz"};
constexpr Field kMaxWait{"max_wait", -1.0, 10.0, false, false, "s (-1 = one tick)"};
constexpr Field kCmdVelTimeout{"cmd_vel_timeout", 0.0, 60.0, true, false, "s"};
constexpr Field kCommandTimeout{"command_timeout", 0.0, 60.0, true, false, "s"};
constexpr Field kMaxCommandAge{"max_command_age", 0.0, 3600.0, false, false, "s (0 = off)"};
constexpr Field kMaxClockSkew{"max_clock_skew", 0.0, 3600.0, false, false, "s (0 = off)"};
constexpr Field kPendingTraces{
    "pending_traces", 1.0, static_cast<double>(kMaxPendingTraces), false, true, "traces"};
constexpr Field kQosDepth{"command_qos_depth", 4.0, 1024.0, false, true, "samples"};
constexpr Field kStatusEvery{"status_every_ticks", 1.0, 1e6, false, true, "ticks"};
constexpr Field kDomain{"domain", 0.0, 230.0, false, true, "(DDS domain id)"};
constexpr Field kDuration{"duration", 0.0, 1e7, false, false, "s (0 = until signalled)"};

std::string format(double v)
{
  std::ostringstream out;
  out << v;
  return out.str();
}

/// @throws ConfigError naming `where` and the field unless `v` is inside `f`'s range.
void check(const Field & f, double v, const std::string & where)
{
  const bool ok = std::isfinite(v) && (f.lo_open ? v > f.lo : v >= f.lo) && v <= f.hi &&
                  (!f.integer || v == std::floor(v));
  if (!ok) {
    YamlSource{where}.fail(f.key, std::string(f.integer ? "an integer " : "a number ") +
                                      (f.lo_open ? "> " : "") + format(f.lo) +
                                      (f.lo_open ? " and <= " : "..") + format(f.hi) + " " +
                                      f.unit + ", got " + format(v));
  }
}

/// Read `f.key` if present: as a double, range-checked, then converted to T.
template <typename T>
void read_number(const YAML::Node & root, const Field & f, T & out, const std::string & file)
{
  if (!root[f.key]) {
    return;
  }
  double v = 0.0;
  try {
    v = root[f.key].as<double>();
  } catch (const YAML::Exception &) {
    YamlSource{file}.fail(f.key, std::string("a number [") + f.unit + "]");
  }
  check(f, v, file);
  out = static_cast<T>(v);
}

std::uint32_t seconds_to_ticks(double s, std::int64_t period_ns)
{
  // The ranges above bound s * rate by 6e5; the check only guards a future range change.
  const double ticks = std::max(1.0, std::ceil(s * 1e9 / static_cast<double>(period_ns) - 1e-9));
  if (!(ticks <= static_cast<double>(std::numeric_limits<std::uint32_t>::max()))) {
    throw ConfigError("node config: a timeout of " + format(s) +
                      " s is more ticks than uint32 holds");
  }
  return static_cast<std::uint32_t>(ticks);
}

std::int64_t seconds_to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

}  // namespace

NodeConfig NodeConfig::load(const std::filesystem::path & path)
{
  const std::string file = path.string();
  const YamlSource src{file};
  const YAML::Node root = load_yaml_file(file, "node config file", src);
  if (!root.IsMap()) {
    throw ConfigError(file + ": expected a mapping of settings");
  }
  only_keys(root,
            {"robot_description", "backend", "layout", "rate_hz", "max_wait", "cmd_vel_timeout",
             "command_timeout", "pending_traces", "command_qos_depth", "status_every_ticks",
             "domain", "node_name", "namespace", "allow_hashless_writers", "max_command_age",
             "max_clock_skew", "cameras", "camera_render"},
            "", src);
  NodeConfig c;
  const auto text = [&](const char * key, std::string & out) {
    if (root[key]) out = as_string(root[key], key, src);
  };
  std::string description;
  text("robot_description", description);
  if (description.empty()) {
    src.fail("robot_description", "a path to robot.yaml");
  }
  const std::filesystem::path d(description);
  c.robot_description = d.is_absolute() ? d : (path.parent_path() / d).lexically_normal();
  text("backend", c.backend);
  text("layout", c.layout);
  read_number(root, kRate, c.rate_hz, file);
  read_number(root, kMaxWait, c.max_wait_s, file);
  read_number(root, kCmdVelTimeout, c.cmd_vel_timeout_s, file);
  read_number(root, kCommandTimeout, c.command_timeout_s, file);
  read_number(root, kMaxCommandAge, c.max_command_age_s, file);
  read_number(root, kMaxClockSkew, c.max_clock_skew_s, file);
  read_number(root, kPendingTraces, c.pending_traces, file);
  read_number(root, kQosDepth, c.command_qos_depth, file);
  read_number(root, kStatusEvery, c.status_every_ticks, file);
  read_number(root, kDomain, c.domain, file);
  text("node_name", c.node_name);
  text("namespace", c.node_namespace);
  if (root["allow_hashless_writers"])
    c.allow_hashless_writers =
        as_bool(root["allow_hashless_writers"], "allow_hashless_writers", src);
  if (root["cameras"]) c.cameras = as_strings(root["cameras"], "cameras", src);
  if (const YAML::Node r = root["camera_render"]) {
    if (!r.IsMap()) src.fail("camera_render", "a mapping {shadow_size, multisamples, gl, scene}");
    only_keys(r, {"shadow_size", "multisamples", "gl", "scene"}, "camera_render", src);
    if (r["scene"]) {
      c.camera_render.scene = as_string(r["scene"], "camera_render.scene", src);
      if (c.camera_render.scene != "robosuite" && c.camera_render.scene != "primitive") {
        src.fail("camera_render.scene", "robosuite or primitive");
      }
    }
    const auto count = [&](const char * key, int & out, std::size_t max) {
      if (!r[key]) return;
      const std::size_t v = as_size(r[key], std::string("camera_render.") + key, src);
      if (v > max) src.fail(std::string("camera_render.") + key, "at most " + std::to_string(max));
      out = static_cast<int>(v);
    };
    count("shadow_size", c.camera_render.shadow_size, 16384);
    count("multisamples", c.camera_render.multisamples, 16);
    if (r["gl"]) {
      c.camera_render.gl = as_string(r["gl"], "camera_render.gl", src);
      const std::string & gl = c.camera_render.gl;
      if (gl != "auto" && gl != "egl" && gl != "osmesa") {
        src.fail("camera_render.gl", "auto, egl or osmesa");
      }
    }
  }
  c.validate();
  return c;
}

NodeConfig NodeConfig::load(const std::filesystem::path & path, const NodeOverrides & overrides)
{
  NodeConfig c = load(path);
  if (overrides.backend) c.backend = *overrides.backend;
  if (overrides.layout) c.layout = *overrides.layout;
  if (overrides.rate_hz) c.rate_hz = *overrides.rate_hz;
  if (overrides.domain) c.domain = *overrides.domain;
  if (overrides.node_namespace) c.node_namespace = *overrides.node_namespace;
  c.duration_s = overrides.duration_s;
  c.realtime = overrides.realtime;
  c.enclave = overrides.enclave;
  c.lockstep = overrides.lockstep;
  c.lockstep_wait_s = overrides.lockstep_wait_s;
  c.lockstep_watchdog_s = overrides.lockstep_watchdog_s;
  if (overrides.cameras) c.cameras = *overrides.cameras;
  c.validate();
  return c;
}

void NodeConfig::validate()
{
  const std::string where = "node config";
  const auto fail = [&where](const std::string & field, const std::string & expected) {
    YamlSource{where}.fail(field, expected);
  };
  if (!is_backend_name(backend)) fail("backend", backend_names_text() + ", got '" + backend + "'");
  check(kRate, rate_hz, where);
  check(kMaxWait, max_wait_s, where);
  check(kCmdVelTimeout, cmd_vel_timeout_s, where);
  check(kCommandTimeout, command_timeout_s, where);
  check(kMaxCommandAge, max_command_age_s, where);
  check(kMaxClockSkew, max_clock_skew_s, where);
  check(kPendingTraces, static_cast<double>(pending_traces), where);
  check(kQosDepth, command_qos_depth, where);
  check(kStatusEvery, status_every_ticks, where);
  check(kDomain, domain, where);
  check(kDuration, duration_s, where);
  if (realtime.priority < 0 || realtime.priority > 99) fail("rt-priority", "0..99");
  if (realtime.cpu_dma_latency_us < -1)
    fail("cpu-dma-latency-us", "-1 (off) or a wake-up latency >= 0 us");
  if (realtime.spin_us < 0 || std::int64_t{realtime.spin_us} * 1000 >= period_ns()) {
    fail("spin-us",
         "0 <= spin-us < the tick period (" + std::to_string(period_ns() / 1000) + " us)");
  }
  validate_node_name(node_name);
  node_namespace = normalize_namespace(node_namespace);
}

std::int64_t NodeConfig::period_ns() const
{
  // The nearest whole nanosecond: sim time is ticks x period exactly, so a rate like 30 Hz runs
  // at 33 333 333 ns rather than being refused.
  return std::max<std::int64_t>(1, std::llround(1e9 / rate_hz));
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

StampLimits NodeConfig::stamp_limits() const
{
  if (lockstep) return {};
  return {seconds_to_ns(max_command_age_s), seconds_to_ns(max_clock_skew_s)};
}

std::uint64_t NodeConfig::max_ticks() const
{
  if (duration_s <= 0.0) return 0;
  const double ticks = std::llround(duration_s * 1e9 / static_cast<double>(period_ns()));
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(ticks));
}

LockstepConfig NodeConfig::lockstep_waits() const
{
  const double max_wait = max_wait_s < 0.0 ? 1.0 / rate_hz : max_wait_s;
  return {seconds_to_ns(lockstep_wait_s < 0.0 ? max_wait : lockstep_wait_s),
          seconds_to_ns(lockstep_watchdog_s)};
}

std::optional<std::string> NodeConfig::horizon_warning() const
{
  const double longest_s = static_cast<double>(kMaxHorizon) / rate_hz;
  if (longest_s <= command_timeout_s) {
    return std::nullopt;
  }
  std::ostringstream out;
  out << "a " << kMaxHorizon << "-row chunk lasts " << longest_s << " s at " << rate_hz
      << " Hz, longer than command_timeout " << command_timeout_s
      << " s: the watchdog retires a trace after command_timeout, so a long-horizon policy must "
         "send a new trace at least every "
      << command_timeout_s << " s";
  return out.str();
}

}  // namespace openral::hal
