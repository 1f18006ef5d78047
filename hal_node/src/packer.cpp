#include "openral_hal/packer.hpp"

#include <cmath>
#include <string>

#include "openral_hal/config_error.hpp"

namespace openral::hal
{

Packer::Packer(const ActionLayout & layout) : size_(layout.size)
{
  if (layout.size > kMaxEnvSlots) {
    throw ConfigError("layout '" + layout.name + "': size " + std::to_string(layout.size) +
                      " exceeds " + std::to_string(kMaxEnvSlots) + " slots");
  }
  // A layout built in code (not by RobotDescription::parse) is checked here too: every table
  // access below must stay inside `layout` and `slots_`.
  const auto fail = [&layout](const std::string & what) {
    throw ConfigError("layout '" + layout.name + "': " + what);
  };
  if (layout.defaults.size() != layout.size) {
    fail("defaults has " + std::to_string(layout.defaults.size()) + " values, size is " +
         std::to_string(layout.size));
  }
  for (std::size_t i = 0; i < size_; ++i) {
    slots_[i].fallback = layout.defaults[i];
  }
  for (const auto & slice : layout.slices) {
    const std::size_t w = slice.width();
    const std::size_t source_width = slice.source == SliceSource::kGripper    ? 1
                                     : slice.source == SliceSource::kConstant ? 0
                                                                              : 6;
    if (slice.start > size_ || w > size_ - slice.start) {
      fail("slice '" + slice.name + "' runs past slot " + std::to_string(size_ - 1));
    }
    if (slice.scale.size() != w || slice.offset.size() != w ||
        (source_width != 0 && slice.fields.size() != w)) {
      fail("slice '" + slice.name + "' needs one field, scale and offset per default");
    }
    for (std::size_t k = 0; source_width != 0 && k < w; ++k) {
      if (slice.fields[k] >= source_width) {
        fail("slice '" + slice.name + "' field index " + std::to_string(slice.fields[k]) +
             " is outside its source row");
      }
    }
    for (std::size_t k = 0; k < w; ++k) {
      Slot & s = slots_[slice.start + k];
      s.source = slice.source;
      s.field = slice.source == SliceSource::kConstant ? 0 : slice.fields[k];
      s.scale = slice.scale[k];
      s.offset = slice.offset[k];
      if (s.source != SliceSource::kConstant && s.scale == 0.0) {
        throw ConfigError("layout '" + layout.name + "': slice '" + slice.name +
                          "' scale must be nonzero");
      }
    }
  }
}

void Packer::pack(const TickCommand & cmd, EnvAction & out) const noexcept
{
  out.size = size_;
  for (std::size_t i = 0; i < size_; ++i) {
    const Slot & s = slots_[i];
    double v = s.fallback;
    switch (s.source) {
      case SliceSource::kBodyTwist:
        v = s.scale * cmd.base_twist.twist[s.field] + s.offset;
        break;
      case SliceSource::kCartesianDelta:
        v = s.scale * cmd.cartesian.delta[s.field] + s.offset;
        break;
      case SliceSource::kGripper:
        if (cmd.gripper_commanded) {
          v = s.scale * cmd.gripper_opening + s.offset;
        }
        break;
      case SliceSource::kConstant:
        break;
    }
    out.values[i] = v;
  }
  out.joints = cmd.joints;
}

bool Packer::unpack(const EnvAction & action, UnpackedAction & out) const noexcept
{
  if (action.size != size_) {
    return false;
  }
  for (std::size_t i = 0; i < size_; ++i) {
    if (!std::isfinite(action.values[i])) {
      return false;
    }
  }
  for (double q : action.joints.q) {
    if (!std::isfinite(q)) {
      return false;
    }
  }
  UnpackedAction u;
  for (std::size_t i = 0; i < size_; ++i) {
    const Slot & s = slots_[i];
    const double v =
        s.source == SliceSource::kConstant ? 0.0 : (action.values[i] - s.offset) / s.scale;
    switch (s.source) {
      case SliceSource::kBodyTwist:
        u.base_twist.twist[s.field] = v;
        break;
      case SliceSource::kCartesianDelta:
        u.cartesian.delta[s.field] = v;
        break;
      case SliceSource::kGripper:
        u.has_gripper = true;
        u.gripper_opening = v;
        break;
      case SliceSource::kConstant:
        break;
    }
  }
  out = u;
  return true;
}

}  // namespace openral::hal
