#include "openral_hal/camera_plan.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "openral_hal/config_error.hpp"

namespace openral::hal
{

std::uint32_t frame_interval_ticks(double tick_rate_hz, double camera_rate_hz)
{
  if (!(tick_rate_hz > 0.0) || !(camera_rate_hz > 0.0) || !std::isfinite(camera_rate_hz)) {
    std::ostringstream why;
    why << "cameras: expected positive tick and camera rates [Hz], got tick " << tick_rate_hz
        << " Hz, camera " << camera_rate_hz << " Hz";
    throw ConfigError(why.str());
  }
  // Rounded, not refused: robosuite likewise runs any control_freq against its own rates. A
  // camera faster than the tick renders every tick.
  const double ticks = std::round(tick_rate_hz / camera_rate_hz);
  return ticks < 1.0 ? 1u : static_cast<std::uint32_t>(std::min(ticks, 4294967295.0));
}

std::vector<PlannedCamera> plan_cameras(const RobotDescription & description,
                                        const std::vector<std::string> & selection,
                                        double tick_rate_hz)
{
  if (selection.size() > kMaxCameras) {
    throw ConfigError("cameras: at most " + std::to_string(kMaxCameras) + " cameras, got " +
                      std::to_string(selection.size()));
  }
  std::vector<PlannedCamera> plan;
  for (const std::string & name : selection) {
    const auto spec = std::find_if(description.cameras.begin(), description.cameras.end(),
                                   [&](const CameraSpec & c) { return c.name == name; });
    if (spec == description.cameras.end()) {
      std::string known;
      for (const CameraSpec & c : description.cameras)
        known += (known.empty() ? "" : ", ") + c.name;
      throw ConfigError("cameras: '" + name + "' is not a camera of robot '" + description.name +
                        "' (it has: " + (known.empty() ? "none" : known) + ")");
    }
    if (std::any_of(plan.begin(), plan.end(),
                    [&](const PlannedCamera & p) { return p.spec.name == name; })) {
      throw ConfigError("cameras: '" + name + "' is selected twice");
    }
    plan.push_back({*spec, frame_interval_ticks(tick_rate_hz, spec->rate_hz)});
  }
  return plan;
}

std::vector<std::string> parse_camera_list(const std::string & text)
{
  std::vector<std::string> names;
  if (text.empty() || text == "none") return names;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) throw ConfigError("--cameras: an empty name in '" + text + "'");
    names.push_back(item);
  }
  if (text.back() == ',') throw ConfigError("--cameras: an empty name in '" + text + "'");
  return names;
}

}  // namespace openral::hal
