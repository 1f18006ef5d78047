/// @file
/// wire_probe: read ONE openral_msgs::msg::dds_::CartesianDeltaChunk_ from
/// rt/openral/safe_action/cartesian_delta (RELIABLE, KEEP_LAST 8, VOLATILE) with the C API and
/// the idlc-generated type, print it as one JSON line on stdout and exit.
///
/// Usage: wire_probe --domain N [--timeout-s S]
/// Prints "READY" on stderr once the reader exists. Exit: 0 sample printed, 2 timed out,
/// 1 error. Refuses to start without CYCLONEDDS_URI (this project never uses Cyclone's default
/// configuration, which multicasts on the external interface).

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "dds/dds.h"
#include "openral_msgs/msg/CartesianDeltaChunk.h"

namespace
{

constexpr const char * kTopic = "rt/openral/safe_action/cartesian_delta";

void print_json_string(const char * s)
{
  std::putchar('"');
  for (const char * p = s == nullptr ? "" : s; *p != '\0'; ++p) {
    const auto c = static_cast<unsigned char>(*p);
    if (c == '"' || c == '\\') {
      std::printf("\\%c", c);
    } else if (c < 0x20) {
      std::printf("\\u%04x", c);
    } else {
      std::putchar(c);
    }
  }
  std::putchar('"');
}

void print_sample(const openral_msgs_msg_dds__CartesianDeltaChunk_ & s)
{
  std::printf("{\"trace_id\": %" PRIu64 ", \"seq\": %" PRIu64
              ", \"chunk_count\": %u, \"stamp\": {\"sec\": %" PRId32 ", \"nanosec\": %" PRIu32
              "}, \"frame_id\": ",
              s.header.trace_id, s.header.seq, static_cast<unsigned>(s.header.chunk_count),
              s.header.stamp.sec, s.header.stamp.nanosec);
  print_json_string(s.header.frame_id);
  std::printf(", \"ee_name\": ");
  print_json_string(s.header.ee_name);
  std::printf(", \"rows\": [");
  for (std::uint32_t k = 0; k < s.rows._length; ++k) {
    std::printf("%s[", k ? ", " : "");
    for (int i = 0; i < 6; ++i) {
      // %.17g round-trips every finite double exactly.
      std::printf("%s%.17g", i ? ", " : "", s.rows._buffer[k].delta[i]);
    }
    std::printf("]");
  }
  std::printf("]}\n");
  std::fflush(stdout);
}

int fail(const char * what, dds_return_t rc)
{
  std::fprintf(stderr, "wire_probe: %s: %s\n", what, dds_strretcode(rc));
  return 1;
}

}  // namespace

int main(int argc, char ** argv)
{
  long domain = -1;
  double timeout_s = 10.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--domain" && i + 1 < argc) {
      domain = std::strtol(argv[++i], nullptr, 10);
    } else if (a == "--timeout-s" && i + 1 < argc) {
      timeout_s = std::strtod(argv[++i], nullptr);
    } else {
      std::fprintf(stderr, "usage: wire_probe --domain N [--timeout-s S]\n");
      return 1;
    }
  }
  if (domain < 0 || domain > 232 || !(timeout_s > 0.0)) {
    std::fprintf(stderr, "wire_probe: --domain 0..232 and a positive --timeout-s are required\n");
    return 1;
  }
  const char * uri = std::getenv("CYCLONEDDS_URI");
  if (uri == nullptr || uri[0] == '\0') {
    std::fprintf(stderr,
                 "wire_probe: CYCLONEDDS_URI is not set; refusing to use Cyclone's "
                 "default (multicast, external interface) configuration\n");
    return 1;
  }

  const dds_entity_t participant =
      dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (participant < 0) {
    return fail("create participant", participant);
  }
  int status = 1;
  do {
    const dds_entity_t topic = dds_create_topic(
        participant, &openral_msgs_msg_dds__CartesianDeltaChunk__desc, kTopic, nullptr, nullptr);
    if (topic < 0) {
      status = fail("create topic", topic);
      break;
    }
    dds_qos_t * qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 8);
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
    dds_delete_qos(qos);
    if (reader < 0) {
      status = fail("create reader", reader);
      break;
    }
    const dds_entity_t waitset = dds_create_waitset(participant);
    const dds_entity_t cond = dds_create_readcondition(reader, DDS_ANY_STATE);
    dds_waitset_attach(waitset, cond, reader);
    std::fprintf(stderr, "READY\n");
    std::fflush(stderr);

    const dds_time_t deadline = dds_time() + static_cast<dds_duration_t>(timeout_s * 1e9);
    status = 2;
    while (status == 2 && dds_time() < deadline) {
      const dds_return_t n = dds_waitset_wait_until(waitset, nullptr, 0, deadline);
      if (n < 0) {
        status = fail("waitset", n);
        break;
      }
      void * samples[1] = {nullptr};  // loaned from the middleware
      dds_sample_info_t info[1];
      const dds_return_t got = dds_take(reader, samples, info, 1, 1);
      if (got < 0) {
        status = fail("take", got);
        break;
      }
      if (got > 0 && info[0].valid_data) {
        print_sample(*static_cast<openral_msgs_msg_dds__CartesianDeltaChunk_ *>(samples[0]));
        status = 0;
      }
      if (got > 0) {
        dds_return_loan(reader, samples, got);
      }
    }
    if (status == 2) {
      std::fprintf(stderr, "wire_probe: no sample on %s within %.1f s\n", kTopic, timeout_s);
    }
  } while (false);
  dds_delete(participant);
  return status;
}
