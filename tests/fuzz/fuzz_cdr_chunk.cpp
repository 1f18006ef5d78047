// libFuzzer target: raw XCDR1 bytes of one command type -> Cyclone's own deserializer
// (dds_stream_normalize_data validates, dds_stream_read builds the sample: what a reader's
// serdata does) -> the node's Decoder. Built once per type (OPENRAL_FUZZ_TYPE,
// tests/fuzz/CMakeLists.txt). Input: the 4-byte encapsulation header (CDR_BE 00 00 / CDR_LE 00 01,
// then options) and the body.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/q_protocol.h>  // CDR_ENC_VERSION_1

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "openral_hal/decoder.hpp"
#include "openral_msgs/msg/ActionChunk.h"
#include "openral_msgs/msg/BodyTwistChunk.h"
#include "openral_msgs/msg/CartesianDeltaChunk.h"
#include "openral_msgs/msg/GripperPositionChunk.h"
#include "openral_msgs/msg/JointPositionChunk.h"

#define OPENRAL_CAT2(a, b) a##b
#define OPENRAL_CAT(a, b) OPENRAL_CAT2(a, b)
using Sample = OPENRAL_CAT(openral_msgs_msg_dds__, OPENRAL_CAT(OPENRAL_FUZZ_TYPE, _));
static const dds_topic_descriptor_t & kDesc =
    OPENRAL_CAT(openral_msgs_msg_dds__, OPENRAL_CAT(OPENRAL_FUZZ_TYPE, __desc));

namespace
{

const openral::hal::Decoder & decoder()
{
  static const openral::hal::RobotDescription description =
      openral::hal::RobotDescription::load(OPENRAL_SOURCE_DIR "/config/panda_mobile/robot.yaml");
  static const openral::hal::Decoder d(description);
  return d;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  if (size < 4 || size > (1u << 20) || data[0] != 0 || data[1] > 1) {
    return -1;  // not XCDR1: a reader never gets this far (not added to the corpus)
  }
  const bool little_endian = data[1] == 1;
  const bool bswap = little_endian != (DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN);
  // normalize swaps in place: a writable copy, never empty (an empty body has no data pointer).
  const auto n = static_cast<std::uint32_t>(size - 4);
  std::vector<char> body(n + 1);
  std::memcpy(body.data(), data + 4, n);
  std::uint32_t off = 0;
  static const bool trace =
      std::getenv("OPENRAL_FUZZ_TRACE") != nullptr;  // what happened to each input
  if (dds_stream_normalize_data(body.data(), &off, n, bswap, CDR_ENC_VERSION_1, kDesc.m_ops) ==
      nullptr) {
    if (trace) std::fprintf(stderr, "cyclone refused\n");
    return 0;  // Cyclone refuses it: the sample is never delivered
  }
  dds_istream_t is;
  dds_istream_init(&is, n, body.data(), CDR_ENC_VERSION_1);
  Sample sample;
  std::memset(&sample, 0, sizeof sample);
  (void)dds_stream_read(&is, reinterpret_cast<char *>(&sample), kDesc.m_ops);
  dds_istream_fini(&is);
  openral::hal::AnyChunk chunk;
  openral::hal::Refusal why;
  const bool accepted = decoder().decode(sample, chunk, why);
  if (trace)
    std::fprintf(stderr, "decoder %s %s\n", accepted ? "accepted" : "refused",
                 openral::hal::drop_reason_name(why.reason));
  if (accepted) {
    // An accepted chunk must be what the accumulator can hold.
    const std::size_t rows = std::visit([](const auto & c) { return c.horizon; }, chunk);
    if (rows < 1 || rows > openral::hal::kMaxHorizon) std::abort();
  }
  dds_stream_free_sample(&sample, kDesc.m_ops);
  return 0;
}
