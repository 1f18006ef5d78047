#include "openral_hal/commands.hpp"
#include "openral_hal/drop_reason.hpp"

namespace openral::hal
{

const char * mode_name(Mode mode) noexcept
{
  return action_chunk::name_of(static_cast<std::uint8_t>(mode));
}

Mode chunk_mode(const AnyChunk & chunk) noexcept
{
  return std::visit([](const auto & c) { return std::decay_t<decltype(c)>::kMode; }, chunk);
}

const ChunkHeader & chunk_header(const AnyChunk & chunk) noexcept
{
  return std::visit([](const auto & c) -> const ChunkHeader & { return c.header; }, chunk);
}

std::size_t chunk_width(const AnyChunk & chunk) noexcept
{
  return std::visit([](const auto & c) { return std::decay_t<decltype(c)>::kWidth; }, chunk);
}

Refusal refusal_of(const AnyChunk & chunk, DropReason reason) noexcept
{
  Refusal r;
  r.reason = reason;
  r.trace_id = chunk_header(chunk).trace_id;
  r.mode = static_cast<std::uint8_t>(chunk_mode(chunk));
  r.expected_width = static_cast<std::uint32_t>(chunk_width(chunk));
  r.received_width = r.expected_width;
  return r;
}

const char * drop_reason_name(DropReason reason) noexcept
{
  return drop_event::name_of(static_cast<std::uint8_t>(reason));
}

}  // namespace openral::hal
