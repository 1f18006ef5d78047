// The legacy flat ActionChunk_ (control_mode + n_dof + row-major data), for supervisors not yet
// on the per-mode topics: reshaped into the typed chunk of its mode by ADR-0028c's width rules,
// then validated like every other chunk (decoder.cpp).
#include <variant>

#include "openral_hal/decoder.hpp"
#include "wire_copy.hpp"

namespace openral::hal
{
namespace
{

/// The flat data as rows of `Row`'s width. Whole rows only: a trailing partial row is copied as
/// horizon 0 (refused BAD_HORIZON), never truncated or padded.
template <typename Row>
AnyChunk reshape(const openral_msgs_msg_dds__ActionChunk_ & in) noexcept
{
  AnyChunk copy{std::in_place_type<Chunk<Row>>};
  auto & c = std::get<Chunk<Row>>(copy);
  wire_copy::copy_header(in.header, c.header);
  constexpr std::size_t width = Chunk<Row>::kWidth;
  const std::size_t length = in.data._length;
  const bool whole_rows = in.data._buffer != nullptr && length % width == 0;
  const double * data = in.data._buffer;
  wire_copy::copy_rows(
      whole_rows ? length / width : 0, [data](std::size_t k) { return data + k * width; }, c);
  return copy;
}

}  // namespace

bool Decoder::decode(const openral_msgs_msg_dds__ActionChunk_ & in, AnyChunk & out,
                     Refusal & why) const noexcept
{
  const std::size_t n = in.n_dof;
  const auto wrong_width = [&](std::size_t expected) {
    return refuse_shape(in.header, in.control_mode, expected, n, DropReason::kWrongWidth, why);
  };
  switch (in.control_mode) {
    case static_cast<std::uint8_t>(Mode::kJointPosition):
      switch (n) {
        case JointPositionChunk7::kWidth:
          return accept(in.header, reshape<JointPositions7>(in), out, why);
        case JointPositionChunk10::kWidth:
          return accept(in.header, reshape<JointPositions10>(in), out, why);
        case JointPositionChunk11::kWidth:
          return accept(in.header, reshape<JointPositions11>(in), out, why);
        default:  // expected: the full row
          return wrong_width(JointPositionChunk11::kWidth);
      }
    case static_cast<std::uint8_t>(Mode::kCartesianDelta):
      return n == CartesianDeltaChunk::kWidth
                 ? accept(in.header, reshape<CartesianDelta>(in), out, why)
                 : wrong_width(CartesianDeltaChunk::kWidth);
    case static_cast<std::uint8_t>(Mode::kGripperPosition):
      return n == GripperPositionChunk::kWidth
                 ? accept(in.header, reshape<GripperPosition>(in), out, why)
                 : wrong_width(GripperPositionChunk::kWidth);
    case static_cast<std::uint8_t>(Mode::kBodyTwist):
      return n == BodyTwistChunk::kWidth ? accept(in.header, reshape<BodyTwist>(in), out, why)
                                         : wrong_width(BodyTwistChunk::kWidth);
    default:
      return refuse_shape(in.header, in.control_mode, 0, n, DropReason::kUnknownMode, why);
  }
}

}  // namespace openral::hal
