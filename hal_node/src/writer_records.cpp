#include "openral_hal/writer_records.hpp"

namespace openral::hal
{

SeqCheck WriterRecord::next(std::uint64_t seq) noexcept
{
  if (seq == 0) {
    return {SeqStep::kUnsequenced, 0};
  }
  const std::uint64_t last = last_seq;
  last_seq = seq;
  if (last == 0 || seq == last + 1) {
    return {SeqStep::kInOrder, 0};
  }
  if (seq == last) {
    return {SeqStep::kDuplicate, 0};
  }
  if (seq < last) {
    return {SeqStep::kRestart, 0};
  }
  missed += seq - last - 1;
  return {SeqStep::kGap, seq - last - 1};
}

}  // namespace openral::hal
