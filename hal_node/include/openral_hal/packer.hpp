#ifndef OPENRAL_HAL__PACKER_HPP_
#define OPENRAL_HAL__PACKER_HPP_

/// @file
/// Layout-driven packer: TickCommand -> env action slots, and the inverse the backends use to
/// read an env action back into command units. No layout is known to this code; it is data.

#include <array>
#include <cstddef>

#include "openral_hal/robot_description.hpp"
#include "openral_hal/tick_command.hpp"

namespace openral::hal
{

/// Command-unit view of an env action, as a backend needs it.
struct UnpackedAction
{
  CartesianDelta cartesian;     ///< normalized OSC delta
  BodyTwist base_twist;         ///< [m/s], [rad/s], base frame
  bool has_gripper{false};      ///< the layout has a gripper slice
  double gripper_opening{0.0};  ///< [m]
};

class Packer
{
public:
  /// Flatten `layout` into fixed tables. @throws ConfigError if it exceeds kMaxEnvSlots or a
  /// slice scale is 0 (not invertible). Not tick-safe.
  explicit Packer(const ActionLayout & layout);

  /// Fill `out.values[0..size)` from `cmd`: commanded slices get scale * value + offset,
  /// uncommanded ones (gripper never commanded, constants) their defaults. Copies joint
  /// targets. Tick-safe: no allocation, no throw.
  void pack(const TickCommand & cmd, EnvAction & out) const noexcept;

  /// Read an env action back into command units.
  /// @return false (and leaves `out` untouched) if the size is wrong or a value is not
  /// finite. Tick-safe.
  [[nodiscard]] bool unpack(const EnvAction & action, UnpackedAction & out) const noexcept;

  std::size_t size() const noexcept { return size_; }

private:
  struct Slot
  {
    SliceSource source{SliceSource::kConstant};
    std::size_t field{0};
    double scale{1.0};
    double offset{0.0};
    double fallback{0.0};
  };
  std::size_t size_{0};
  std::array<Slot, kMaxEnvSlots> slots_{};
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__PACKER_HPP_
