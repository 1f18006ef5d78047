#include "openral_hal/robot_description.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

#include "camera_specs.hpp"
#include "openral_hal/commands.hpp"
#include "openral_hal/config_error.hpp"
#include "openral_msgs/row_fields.hpp"
#include "yaml_fields.hpp"

namespace openral::hal
{
namespace
{

using Ctx = YamlSource;

std::vector<JointSpec> parse_joints(const YAML::Node & node, const Ctx & ctx)
{
  if (!node.IsSequence()) {
    ctx.fail("joints", "a list of joints");
  }
  if (node.size() != kJointCount) {
    ctx.fail("joints", std::to_string(kJointCount) + " joints, got " + std::to_string(node.size()));
  }
  std::vector<JointSpec> joints;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string f = "joints[" + std::to_string(i) + "]";
    only_keys(node[i], {"name", "lower", "upper", "velocity", "effort"}, f, ctx);
    JointSpec j;
    j.name = as_string(require(node[i], "name", f, ctx), f + ".name", ctx);
    // Checked against the wire's table (idl/joints.json): a file loaded at run time may be
    // another robot's, and the node lays its rows and JointState out by the table.
    if (j.name != joints::kNames[i]) {
      ctx.fail(f + ".name",
               std::string("'") + joints::kNames[i] + "' (wire order), got '" + j.name + "'");
    }
    j.lower = as_double(require(node[i], "lower", f, ctx), f + ".lower", ctx);
    j.upper = as_double(require(node[i], "upper", f, ctx), f + ".upper", ctx);
    if (!(j.lower < j.upper)) {
      ctx.fail(f + ".upper", "a value greater than lower");
    }
    j.velocity = as_double(require(node[i], "velocity", f, ctx), f + ".velocity", ctx);
    if (!(j.velocity > 0.0)) {
      ctx.fail(f + ".velocity", "a positive velocity limit");
    }
    j.effort = as_double(require(node[i], "effort", f, ctx), f + ".effort", ctx);
    if (!(j.effort > 0.0)) {
      ctx.fail(f + ".effort", "a positive effort limit");
    }
    joints.push_back(j);
  }
  return joints;
}

SliceSource parse_source(const std::string & s, const std::string & field, const Ctx & ctx)
{
  if (s == "body_twist") return SliceSource::kBodyTwist;
  if (s == "cartesian_delta") return SliceSource::kCartesianDelta;
  if (s == "gripper") return SliceSource::kGripper;
  if (s == "constant") return SliceSource::kConstant;
  ctx.fail(field, "one of body_twist, cartesian_delta, gripper, constant; got '" + s + "'");
}

constexpr bool source_is(SliceSource s, std::string_view name)
{
  return row_fields::kSources[static_cast<std::size_t>(s)].name == name;
}
static_assert(source_is(SliceSource::kBodyTwist, "body_twist") &&
                  source_is(SliceSource::kCartesianDelta, "cartesian_delta") &&
                  source_is(SliceSource::kGripper, "gripper") &&
                  source_is(SliceSource::kConstant, "constant"),
              "SliceSource's order is idl/row_fields.json's");

std::vector<std::string> field_names(SliceSource source)
{
  const row_fields::Source & s = row_fields::kSources[static_cast<std::size_t>(source)];
  return {s.fields.begin(), s.fields.begin() + static_cast<std::ptrdiff_t>(s.count)};
}

LayoutSlice parse_slice(const YAML::Node & node, const std::string & f, const Ctx & ctx)
{
  only_keys(node, {"name", "source", "start", "fields", "scale", "offset", "default"}, f, ctx);
  LayoutSlice s;
  s.name = as_string(require(node, "name", f, ctx), f + ".name", ctx);
  s.source = parse_source(as_string(require(node, "source", f, ctx), f + ".source", ctx),
                          f + ".source", ctx);
  s.start = as_size(require(node, "start", f, ctx), f + ".start", ctx);
  std::size_t width = 0;
  if (s.source == SliceSource::kConstant) {
    s.defaults = as_doubles(require(node, "default", f, ctx), f + ".default", ctx);
    width = s.defaults.size();
    if (width == 0) {
      ctx.fail(f + ".default", "at least one value");
    }
    if (node["fields"]) {
      ctx.fail(f + ".fields", "no fields on a constant slice");
    }
  } else {
    const auto names = field_names(s.source);
    const auto fields = as_strings(require(node, "fields", f, ctx), f + ".fields", ctx);
    if (fields.empty()) {
      ctx.fail(f + ".fields", "at least one field");
    }
    for (std::size_t i = 0; i < fields.size(); ++i) {
      std::size_t k = 0;
      while (k < names.size() && names[k] != fields[i]) ++k;
      if (k == names.size()) {
        std::string all;
        for (const auto & n : names) all += (all.empty() ? "" : ", ") + n;
        ctx.fail(f + ".fields[" + std::to_string(i) + "]",
                 "one of " + all + "; got '" + fields[i] + "'");
      }
      s.fields.push_back(k);
    }
    width = fields.size();
    s.defaults = node["default"] ? as_doubles(node["default"], f + ".default", ctx)
                                 : std::vector<double>(width, 0.0);
  }
  s.scale = node["scale"] ? as_doubles(node["scale"], f + ".scale", ctx)
                          : std::vector<double>(width, 1.0);
  s.offset = node["offset"] ? as_doubles(node["offset"], f + ".offset", ctx)
                            : std::vector<double>(width, 0.0);
  const auto check_width = [&](const std::vector<double> & v, const char * key) {
    if (v.size() != width) {
      ctx.fail(f + "." + key,
               std::to_string(width) + " values (one per field), got " + std::to_string(v.size()));
    }
  };
  check_width(s.defaults, "default");
  check_width(s.scale, "scale");
  check_width(s.offset, "offset");
  return s;
}

ActionLayout parse_layout(const std::string & name, const YAML::Node & node, const Ctx & ctx)
{
  const std::string f = "layouts." + name;
  only_keys(node, {"size", "slices"}, f, ctx);
  ActionLayout layout;
  layout.name = name;
  layout.size = as_size(require(node, "size", f, ctx), f + ".size", ctx);
  if (layout.size == 0 || layout.size > 64) {
    ctx.fail(f + ".size", "1..64 slots");
  }
  const YAML::Node slices = require(node, "slices", f, ctx);
  if (!slices.IsSequence() || slices.size() == 0) {
    ctx.fail(f + ".slices", "a non-empty list of slices");
  }
  layout.defaults.assign(layout.size, 0.0);
  std::vector<std::string> owner(layout.size);
  std::set<std::string> names;
  for (std::size_t i = 0; i < slices.size(); ++i) {
    const std::string sf = f + ".slices[" + std::to_string(i) + "]";
    LayoutSlice s = parse_slice(slices[i], sf, ctx);
    if (!names.insert(s.name).second) {
      ctx.fail(sf + ".name", "a unique slice name, '" + s.name + "' repeats");
    }
    if (s.start + s.width() > layout.size) {
      ctx.fail(sf + ".start", "slots inside 0.." + std::to_string(layout.size - 1));
    }
    for (std::size_t k = 0; k < s.width(); ++k) {
      const std::size_t slot = s.start + k;
      if (!owner[slot].empty()) {
        ctx.fail(sf + ".start",
                 "slot " + std::to_string(slot) + " free, but slice '" + owner[slot] + "' has it");
      }
      owner[slot] = s.name;
      layout.defaults[slot] = s.defaults[k];
    }
    layout.slices.push_back(std::move(s));
  }
  return layout;
}

/// One [lo, hi] pair at `f`, inside joint `limit` when given. Setup.
DrawRange parse_range(const YAML::Node & node, const std::string & f, const Ctx & ctx,
                      const JointSpec * limit)
{
  const std::vector<double> v = as_doubles(node, f, ctx);
  if (v.size() != 2 || !(v[0] <= v[1])) {
    ctx.fail(f, "[lo, hi] with lo <= hi");
  }
  if (limit != nullptr && (v[0] < limit->lower || v[1] > limit->upper)) {
    ctx.fail(f, "a range inside the joint's limits [" + std::to_string(limit->lower) + ", " +
                    std::to_string(limit->upper) + "]");
  }
  return {v[0], v[1]};
}

/// The `reset:` section (docs/episodes.md): base and arm ranges keyed by joint name, object
/// x / y / yaw ranges and its resting height z. Every key is required. Setup.
ResetRanges parse_reset(const YAML::Node & node, const std::vector<JointSpec> & joints,
                        const Ctx & ctx)
{
  if (!node.IsMap()) {
    ctx.fail("reset", "a mapping with base, arm and object");
  }
  only_keys(node, {"base", "arm", "object"}, "reset", ctx);
  ResetRanges r;
  const auto joint_ranges = [&](const char * group, std::size_t first, std::size_t count,
                                DrawRange * out) {
    const std::string f = std::string("reset.") + group;
    const YAML::Node g = require(node, group, "reset", ctx);
    if (!g.IsMap()) {
      ctx.fail(f, "a mapping of joint name to [lo, hi]");
    }
    for (const auto & kv : g) {
      const std::string name = kv.first.as<std::string>();
      bool known = false;
      for (std::size_t i = first; i < first + count; ++i) known = known || joints[i].name == name;
      if (!known) {
        ctx.fail(f + "." + name, std::string("a joint of the ") + group + " (" +
                                     joints[first].name + " .. " + joints[first + count - 1].name +
                                     ")");
      }
    }
    for (std::size_t i = first; i < first + count; ++i) {
      out[i - first] = parse_range(require(g, joints[i].name, f, ctx), f + "." + joints[i].name,
                                   ctx, &joints[i]);
    }
  };
  joint_ranges("base", 0, r.base.size(), r.base.data());
  joint_ranges("arm", 3, r.arm.size(), r.arm.data());
  const YAML::Node o = require(node, "object", "reset", ctx);
  if (!o.IsMap()) {
    ctx.fail("reset.object", "a mapping with x, y, yaw ([lo, hi]) and z");
  }
  only_keys(o, {"x", "y", "yaw", "z"}, "reset.object", ctx);
  const char * const keys[] = {"x", "y", "yaw"};
  for (std::size_t i = 0; i < 3; ++i) {
    r.object[i] = parse_range(require(o, keys[i], "reset.object", ctx),
                              std::string("reset.object.") + keys[i], ctx, nullptr);
  }
  r.object_z = as_double(require(o, "z", "reset.object", ctx), "reset.object.z", ctx);
  return r;
}

}  // namespace

const LayoutSlice * ActionLayout::find(const std::string & slice_name) const
{
  for (const auto & s : slices) {
    if (s.name == slice_name) {
      return &s;
    }
  }
  return nullptr;
}

RobotDescription RobotDescription::load(const std::filesystem::path & path)
{
  std::ifstream in(path);
  if (!in) {
    throw ConfigError(path.string() + ": cannot open robot description file");
  }
  std::stringstream buf;
  buf << in.rdbuf();
  return parse(buf.str(), path.parent_path(), path.string());
}

namespace
{
RobotDescription parse_checked(const std::string & yaml_text,
                               const std::filesystem::path & base_dir,
                               const std::string & source_name)
{
  const Ctx ctx{source_name};
  const YAML::Node root = parse_yaml(yaml_text, ctx);
  if (!root.IsMap()) {
    ctx.fail("<root>", "a mapping");
  }
  only_keys(root,
            {"name", "model", "joints", "frames", "command_frames", "end_effectors",
             "command_limits", "controller", "default_layout", "layouts", "cameras", "reset"},
            "", ctx);
  RobotDescription d;
  d.name = as_string(require(root, "name", "", ctx), "name", ctx);
  const std::filesystem::path model = as_string(require(root, "model", "", ctx), "model", ctx);
  d.model_path = model.is_absolute() ? model : (base_dir / model).lexically_normal();
  d.joints = parse_joints(require(root, "joints", "", ctx), ctx);
  d.frames = as_strings(require(root, "frames", "", ctx), "frames", ctx);
  d.end_effectors = as_strings(require(root, "end_effectors", "", ctx), "end_effectors", ctx);
  if (const YAML::Node cams = root["cameras"]) d.cameras = parse_camera_specs(cams, ctx);
  const auto check_name = [&](const std::string & n, const std::string & f) {
    if (n.size() > kMaxNameLength) {
      ctx.fail(f, "a name of at most " + std::to_string(kMaxNameLength) + " characters");
    }
  };
  for (std::size_t i = 0; i < d.frames.size(); ++i)
    check_name(d.frames[i], "frames[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < d.end_effectors.size(); ++i)
    check_name(d.end_effectors[i], "end_effectors[" + std::to_string(i) + "]");

  if (const YAML::Node cf = root["command_frames"]) {
    if (!cf.IsMap()) {
      ctx.fail("command_frames",
               "a mapping of surface (body_twist, cartesian_delta) to frame names");
    }
    for (const auto & kv : cf) {
      const std::string surface = kv.first.as<std::string>();
      const std::string f = "command_frames." + surface;
      std::vector<std::string> * out = surface == "body_twist"        ? &d.body_twist_frames
                                       : surface == "cartesian_delta" ? &d.cartesian_delta_frames
                                                                      : nullptr;
      if (out == nullptr) {
        ctx.fail(f, "body_twist or cartesian_delta as the surface");
      }
      *out = as_strings(kv.second, f, ctx);
      if (out->empty()) {
        // An empty list would read as "any frame": omit the key for that, never weaken by [].
        ctx.fail(f, "at least one frame name (omit the key to accept every frame under 'frames')");
      }
      for (std::size_t i = 0; i < out->size(); ++i) {
        if (std::find(d.frames.begin(), d.frames.end(), (*out)[i]) == d.frames.end()) {
          ctx.fail(f + "[" + std::to_string(i) + "]",
                   "a name listed under 'frames', got '" + (*out)[i] + "'");
        }
      }
    }
  }
  if (const YAML::Node lim = root["command_limits"]) {
    if (!lim.IsMap()) {
      ctx.fail("command_limits", "a mapping");
    }
    only_keys(lim, {"max_linear_speed", "max_angular_speed", "max_cartesian_delta"},
              "command_limits", ctx);
    const auto positive = [&](const char * key, double & out) {
      if (lim[key]) {
        out = as_double(lim[key], std::string("command_limits.") + key, ctx);
        if (out <= 0) ctx.fail(std::string("command_limits.") + key, "a positive number");
      }
    };
    positive("max_linear_speed", d.max_linear_speed);
    positive("max_angular_speed", d.max_angular_speed);
    positive("max_cartesian_delta", d.max_cartesian_delta);
  }
  if (const YAML::Node c = root["controller"]) {
    if (!c.IsMap()) {
      ctx.fail("controller", "a mapping");
    }
    only_keys(c,
              {"kp", "damping_ratio", "kp_null", "output_max", "joint_kp", "joint_damping_ratio",
               "base_kp"},
              "controller", ctx);
    const auto read = [&](const char * key, double & out) {
      if (c[key]) {
        out = as_double(c[key], std::string("controller.") + key, ctx);
        if (out < 0) ctx.fail(std::string("controller.") + key, "a non-negative number");
      }
    };
    read("kp", d.gains.kp);
    read("damping_ratio", d.gains.damping_ratio);
    read("kp_null", d.gains.kp_null);
    read("joint_kp", d.gains.joint_kp);
    read("joint_damping_ratio", d.gains.joint_damping_ratio);
    read("base_kp", d.gains.base_kp);
    if (c["output_max"]) {
      const auto v = as_doubles(c["output_max"], "controller.output_max", ctx);
      if (v.size() != 6) ctx.fail("controller.output_max", "6 values (3 [m], 3 [rad])");
      for (std::size_t i = 0; i < 6; ++i) {
        if (v[i] <= 0) ctx.fail("controller.output_max", "positive values");
        d.gains.output_max[i] = v[i];
      }
    }
  }
  const YAML::Node layouts = require(root, "layouts", "", ctx);
  if (!layouts.IsMap() || layouts.size() == 0) {
    ctx.fail("layouts", "a non-empty mapping of layout name to layout");
  }
  for (const auto & kv : layouts) {
    if (!kv.first.IsScalar()) {
      ctx.fail("layouts", "layout names that are strings");
    }
    const std::string name = kv.first.as<std::string>();
    d.layouts.emplace(name, parse_layout(name, kv.second, ctx));
  }
  d.default_layout = as_string(require(root, "default_layout", "", ctx), "default_layout", ctx);
  if (d.layouts.count(d.default_layout) == 0) {
    ctx.fail("default_layout",
             "the name of a layout under 'layouts', got '" + d.default_layout + "'");
  }
  if (const YAML::Node r = root["reset"]) {
    d.reset = parse_reset(r, d.joints, ctx);
  }
  return d;
}

}  // namespace

RobotDescription RobotDescription::parse(const std::string & yaml_text,
                                         const std::filesystem::path & base_dir,
                                         const std::string & source_name)
{
  try {
    return parse_checked(yaml_text, base_dir, source_name);
  } catch (const YAML::Exception & e) {
    // Backstop: a yaml-cpp error the checks above did not anticipate is still a ConfigError.
    throw ConfigError(source_name + ": malformed robot description: " + e.what());
  }
}

const ActionLayout & RobotDescription::layout(const std::string & layout_name) const
{
  const std::string & n = layout_name.empty() ? default_layout : layout_name;
  const auto it = layouts.find(n);
  if (it == layouts.end()) {
    throw ConfigError("robot description '" + name + "': no layout named '" + n + "'");
  }
  return it->second;
}

std::size_t RobotDescription::joint_index(const std::string & joint_name) const
{
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint_name) return i;
  }
  throw ConfigError("robot description '" + name + "': no joint named '" + joint_name + "'");
}

}  // namespace openral::hal
