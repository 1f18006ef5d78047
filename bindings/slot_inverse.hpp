#ifndef OPENRAL_BINDINGS__SLOT_INVERSE_HPP_
#define OPENRAL_BINDINGS__SLOT_INVERSE_HPP_

/// @file
/// The packer's exact inverse in C++: one row of a flat env action, in a layout of the robot
/// description, to the typed commands of one trace (CARTESIAN_DELTA row, BODY_TWIST row,
/// GRIPPER_POSITION opening). It is the algorithm of openral_client.dispatcher, slot for slot
/// (the same float64 neighbour search), so the policy link sends what the Python dispatcher
/// would have sent, bit for bit, from the description the node's own C++ parsed.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "openral_hal/robot_description.hpp"

namespace openral::bindings
{

/// One row's commands. `exact`: packing them gives the row back bit for bit.
struct InvertedRow
{
  std::array<double, 6> cartesian{};
  std::array<double, 6> body_twist{};
  double gripper{0.0};
  bool exact{true};
};

class SlotInverse
{
public:
  /// Flatten `layout`. `check_constants`: a constant slot off its default is an error (the
  /// dispatcher's default); false ignores it. Setup, not tick-safe. @throws ConfigError if a
  /// commanded slot has scale 0.
  SlotInverse(const hal::ActionLayout & layout, bool check_constants);

  /// Invert one row of `size()` values. @return the commands, or std::nullopt with `error`
  /// saying why (a value not finite, a constant slot off its default, two slots of one
  /// component that disagree). Allocation-free unless it fails; not meant for a tick thread
  /// (the neighbour search is bounded but long).
  [[nodiscard]] std::optional<InvertedRow> invert(const double * row, std::string & error) const;

  std::size_t size() const noexcept { return size_; }
  bool has_cartesian() const noexcept { return has_[0]; }
  bool has_body_twist() const noexcept { return has_[1]; }
  bool has_gripper() const noexcept { return has_[2]; }
  /// Typed chunks one trace of this layout carries (1..3).
  int chunk_count() const noexcept { return int(has_[0]) + int(has_[1]) + int(has_[2]); }
  const std::string & name() const noexcept { return name_; }

private:
  struct Slot
  {
    hal::SliceSource source{hal::SliceSource::kConstant};
    std::size_t field{0};
    double scale{1.0};
    double offset{0.0};
    double fallback{0.0};
    std::string slice;
    std::size_t index{0};  ///< the slot's place in the action
  };
  std::string name_;
  std::size_t size_{0};
  bool check_constants_{true};
  std::array<bool, 3> has_{};  // cartesian, body twist, gripper
  std::vector<Slot> slots_;
};

/// The component x whose `scale * x + offset` is `value` (sign of zero included): @return
/// (x, true), or (the x that packs nearest, false). Pure, tick-safe.
std::pair<double, bool> invert_slot(double scale, double offset, double value) noexcept;

}  // namespace openral::bindings

#endif  // OPENRAL_BINDINGS__SLOT_INVERSE_HPP_
