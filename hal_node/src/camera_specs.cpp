#include "camera_specs.hpp"

#include <algorithm>
#include <cctype>
#include <string>

namespace openral::hal
{
namespace
{

// A ROS name token: it becomes part of camera/<name>/image_raw.
bool ros_token(const std::string & s)
{
  return !s.empty() && std::isdigit(static_cast<unsigned char>(s.front())) == 0 &&
         std::all_of(s.begin(), s.end(), [](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
         });
}

}  // namespace

std::vector<CameraSpec> parse_camera_specs(const YAML::Node & node, const YamlSource & src)
{
  if (!node.IsSequence()) src.fail("cameras", "a list of cameras");
  std::vector<CameraSpec> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node c = node[i];
    const std::string at = "cameras[" + std::to_string(i) + "]";
    if (!c.IsMap()) src.fail(at, "a mapping {name, camera, width, height, rate_hz, depth}");
    only_keys(c, {"name", "camera", "width", "height", "rate_hz", "depth"}, at, src);
    CameraSpec s;
    s.name = as_string(require(c, "name", at, src), at + ".name", src);
    if (!ros_token(s.name)) src.fail(at + ".name", "letters, digits and _ (a ROS name token)");
    for (const CameraSpec & other : out) {
      if (other.name == s.name) src.fail(at + ".name", "a name no other camera has");
    }
    s.mjcf_camera = c["camera"] ? as_string(c["camera"], at + ".camera", src) : s.name;
    const auto pixels = [&](const char * key, int & value) {
      if (!c[key]) return;
      const std::size_t v = as_size(c[key], at + "." + key, src);
      if (v < 16 || v > 4096) src.fail(at + "." + key, "a size in [16, 4096] pixels");
      value = static_cast<int>(v);
    };
    pixels("width", s.width);
    pixels("height", s.height);
    if (c["rate_hz"]) {
      s.rate_hz = as_double(c["rate_hz"], at + ".rate_hz", src);
      if (!(s.rate_hz > 0)) src.fail(at + ".rate_hz", "a positive rate [Hz]");
    }
    if (c["depth"]) s.depth = as_bool(c["depth"], at + ".depth", src);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace openral::hal
