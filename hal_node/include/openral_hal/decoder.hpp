#ifndef OPENRAL_HAL__DECODER_HPP_
#define OPENRAL_HAL__DECODER_HPP_

/// @file
/// Wire sample (idlc-generated C struct) -> validated typed chunk, or a typed refusal.
/// The per-mode topics carry fixed-size rows, so a wrong width cannot be expressed there; the
/// legacy flat ActionChunk_ is reshaped by the ADR-0028c rules (6 cartesian / twist,
/// 1 gripper, 7 | 10 | 11 joints) and refused on mismatch, never silently reshaped.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "openral_hal/commands.hpp"
#include "openral_hal/drop_reason.hpp"
#include "openral_hal/robot_description.hpp"
#include "openral_msgs/msg/ActionChunk.h"
#include "openral_msgs/msg/BodyTwistChunk.h"
#include "openral_msgs/msg/CartesianDeltaChunk.h"
#include "openral_msgs/msg/GripperPositionChunk.h"
#include "openral_msgs/msg/JointPositionChunk.h"

namespace openral::hal
{

/// One validation path: every decode copies its wire sample into a typed chunk
/// (hal_node/src/wire_copy.hpp) and runs validate() on the copy, the same check a chunk built in
/// Python gets. Only what the typed form cannot express is checked on the wire: the stamp's form,
/// and a joint chunk's or a legacy chunk's shape (which row type it is at all).
///
/// Checks run in a fixed order and the first failure is the reason:
///   1. header: stamp nanosec < 1e9, trace_id != 0, chunk_count 1..4, frame_id / ee_name at most
///      kMaxNameLength (BAD_HEADER); frame_id "" or declared (UNKNOWN_FRAME); ee_name "" or
///      declared (UNKNOWN_EE);
///   2. legacy only: control_mode 1..4 (UNKNOWN_MODE), n_dof the mode's width (WRONG_WIDTH);
///      per-mode joint chunk: exactly one of rows7 / rows10 / rows11 non-empty (WRONG_WIDTH);
///   3. horizon 1..kMaxHorizon rows; legacy data a nonzero whole number of n_dof rows
///      (BAD_HORIZON);
///   4. every value finite (NON_FINITE), then body twist vz = wx = wy = 0 (NON_PLANAR_TWIST),
///      then every value inside the description's inclusive ranges (OUT_OF_RANGE).
///
/// A Refusal always carries the header's trace_id (even if the header is what was refused), the
/// raw mode value and two widths:
///   - typed chunks: expected = received = the row width (6, 1, 6, or 7 / 10 / 11);
///   - joint chunk with no or several row sequences: expected = 11, received = the sum of the
///     widths present (0 = none; 17, 18, 21, 28 are unambiguous combinations);
///   - legacy: received = n_dof; expected = the mode's width (6 / 1 / 6), for JOINT_POSITION
///     n_dof itself when accepted and 11 (the full row) when not; 0 for an unknown mode.
/// On refusal `out` is left untouched. stamp_ns = sec * 1e9 + nanosec.
class Decoder
{
public:
  /// Copy the limits and accepted names out of `description`. Not tick-safe (setup).
  explicit Decoder(const RobotDescription & description);

  /// Decode one per-mode sample. @return true and fill `out`, or false and fill `why`.
  /// Every decode, check_twist and validate() is noexcept and allocation-free (safe on any
  /// thread).
  [[nodiscard]] bool decode(const openral_msgs_msg_dds__JointPositionChunk_ & in, AnyChunk & out,
                            Refusal & why) const noexcept;
  [[nodiscard]] bool decode(const openral_msgs_msg_dds__CartesianDeltaChunk_ & in, AnyChunk & out,
                            Refusal & why) const noexcept;
  [[nodiscard]] bool decode(const openral_msgs_msg_dds__GripperPositionChunk_ & in, AnyChunk & out,
                            Refusal & why) const noexcept;
  [[nodiscard]] bool decode(const openral_msgs_msg_dds__BodyTwistChunk_ & in, AnyChunk & out,
                            Refusal & why) const noexcept;
  /// Legacy flat chunk: control_mode + n_dof + data (horizon * n_dof values, row-major),
  /// reshaped by ADR-0028c's width rules (hal_node/src/legacy_decoder.cpp).
  [[nodiscard]] bool decode(const openral_msgs_msg_dds__ActionChunk_ & in, AnyChunk & out,
                            Refusal & why) const noexcept;

  /// Check one body twist (teleop rt/cmd_vel) by the BODY_TWIST row rules: finite, planar,
  /// inside the speed limits. Fills only `why.reason` on refusal. Tick-safe.
  [[nodiscard]] bool check_twist(const BodyTwist & twist, Refusal & why) const noexcept;

  /// Check a typed chunk (header, horizon, finiteness, ranges, names, planarity): the one check
  /// every decode runs, and the one chunks built in Python get. Tick-safe.
  [[nodiscard]] bool validate(const AnyChunk & chunk, Refusal & why) const noexcept;

private:
  /// `copy`, a wire sample copied into its typed chunk, becomes `out` only if the stamp's wire
  /// form and then validate() accept it.
  bool accept(const openral_msgs_msg_dds__ChunkHeader_ & wire, const AnyChunk & copy,
              AnyChunk & out, Refusal & why) const noexcept;
  /// A wire sample with no typed form (no single joint width; a legacy mode or width off) is
  /// refused for `shape`, but only after the header rules, which come first in every path.
  bool refuse_shape(const openral_msgs_msg_dds__ChunkHeader_ & wire, std::uint8_t mode,
                    std::size_t expected_width, std::size_t received_width, DropReason shape,
                    Refusal & why) const noexcept;
  /// Header rules; `why.mode` selects the surface's frame list.
  bool check_header(const ChunkHeader & header, Refusal & why) const noexcept;
  /// Value rules for `horizon` rows of `width` values of `mode`: all finite, then planar
  /// (body twist), then inside the description's ranges. `row_at(k)` returns a pointer to the
  /// `width` contiguous values of row k. Defined (and only instantiated) in decoder.cpp.
  template <typename RowAt>
  bool check_rows(Mode mode, std::size_t width, std::size_t horizon, RowAt row_at,
                  Refusal & why) const noexcept;

  std::array<double, kJointCount> lower_{};
  std::array<double, kJointCount> upper_{};
  double max_linear_speed_{1.0};
  double max_angular_speed_{1.5};
  double max_cartesian_delta_{1.0};
  std::vector<std::string> frames_;  // read-only after construction
  std::vector<std::string> end_effectors_;
  std::vector<std::string> twist_frames_;
  std::vector<std::string> delta_frames_;
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__DECODER_HPP_
