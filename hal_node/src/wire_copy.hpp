#ifndef OPENRAL_HAL__WIRE_COPY_HPP_
#define OPENRAL_HAL__WIRE_COPY_HPP_

/// @file
/// Wire sample (idlc C struct) -> typed chunk, before any check: the decoder copies first and then
/// runs Decoder::validate() on the copy, so the wire and the typed chunks built in Python meet one
/// set of rules. What the typed form cannot hold is copied into a form those rules refuse: a name
/// longer than kMaxNameLength is left without its NUL (BAD_HEADER), a sequence without a buffer
/// gets horizon 0, and one longer than kMaxHorizon keeps its length but not its rows (BAD_HORIZON).
/// Every function is noexcept and allocation-free (tick-safe).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "openral_hal/commands.hpp"
#include "openral_msgs/msg/ChunkHeader.h"

namespace openral::hal::wire_copy
{

/// A wire stamp is one instant only when nanosec < 1e9: two non-normalized stamps could alias
/// and slip past INCONSISTENT. The typed header holds nanoseconds, so this rule stays on the wire.
inline bool stamp_is_normalized(const openral_msgs_msg_dds__ChunkHeader_ & header) noexcept
{
  return header.stamp.nanosec < 1'000'000'000U;
}

/// Copy at most the array's size; null reads as "". Costs O(kMaxNameLength) whatever the wire
/// string's length.
inline void copy_name(const char * wire, Name & name) noexcept
{
  const char * s = wire == nullptr ? "" : wire;
  std::size_t n = 0;
  for (; n < name.text.size() && s[n] != '\0'; ++n) {
    name.text[n] = s[n];
  }
  if (n < name.text.size()) {
    name.text[n] = '\0';
  }
}

inline void copy_header(const openral_msgs_msg_dds__ChunkHeader_ & wire,
                        ChunkHeader & header) noexcept
{
  header.trace_id = wire.trace_id;
  header.chunk_count = wire.chunk_count;
  header.stamp_ns = static_cast<std::int64_t>(wire.stamp.sec) * 1'000'000'000LL +
                    static_cast<std::int64_t>(wire.stamp.nanosec);
  copy_name(wire.frame_id, header.frame_id);
  copy_name(wire.ee_name, header.ee_name);
}

/// A typed row's contiguous values (const for a const row).
template <typename Row>
auto * row_data(Row & row) noexcept
{
  using Plain = std::remove_const_t<Row>;
  if constexpr (std::is_same_v<Plain, GripperPosition>) {
    return &row.opening;
  } else if constexpr (std::is_same_v<Plain, CartesianDelta>) {
    return row.delta.data();
  } else if constexpr (std::is_same_v<Plain, BodyTwist>) {
    return row.twist.data();
  } else {
    return row.q.data();
  }
}

/// `horizon` rows, row k's Chunk<Row>::kWidth values at `row_at(k)`. Past kMaxHorizon only the
/// length is kept: validate() refuses it before it reads a row.
template <typename Row, typename RowAt>
void copy_rows(std::size_t horizon, RowAt row_at, Chunk<Row> & chunk) noexcept
{
  chunk.horizon = horizon;
  if (horizon > kMaxHorizon) {
    return;
  }
  for (std::size_t k = 0; k < horizon; ++k) {
    std::memcpy(row_data(chunk.rows[k]), row_at(k), Chunk<Row>::kWidth * sizeof(double));
  }
}

}  // namespace openral::hal::wire_copy

#endif  // OPENRAL_HAL__WIRE_COPY_HPP_
