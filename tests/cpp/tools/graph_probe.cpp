/// @file
/// graph_probe: what a plain (unsecured) participant discovers. Watches Cyclone's builtin
/// topics for S seconds and prints one JSON line: the number of remote participants seen and
/// the topic names of the remote writers and readers seen.
///
/// Usage: graph_probe --domain N [--seconds S]
/// Exit: 0 printed, 1 error. Refuses to start without CYCLONEDDS_URI (this project never uses
/// Cyclone's default configuration, which multicasts on the external interface).

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>

#include "dds/dds.h"

namespace
{

/// Topic names of the endpoints of other participants than `self` that `reader` holds.
void take_endpoints(dds_entity_t reader, const dds_guid_t & self, std::set<std::string> & names)
{
  void * samples[64] = {};
  dds_sample_info_t infos[64];
  const dds_return_t n = dds_take(reader, samples, infos, 64, 64);
  for (dds_return_t i = 0; i < n; ++i) {
    const auto * e = static_cast<const dds_builtintopic_endpoint_t *>(samples[i]);
    if (infos[i].valid_data && std::memcmp(e->participant_key.v, self.v, sizeof self.v) != 0)
      names.insert(e->topic_name);
  }
  if (n > 0) dds_return_loan(reader, samples, n);
}

void print(const char * key, const std::set<std::string> & names)
{
  std::printf("\"%s\": [", key);
  const char * sep = "";
  for (const std::string & name : names) {
    std::printf("%s\"%s\"", sep, name.c_str());  // DDS topic names hold no quotes or backslashes
    sep = ", ";
  }
  std::printf("]");
}

}  // namespace

int main(int argc, char ** argv)
{
  int domain = -1;
  double seconds = 3.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--domain") == 0) domain = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--seconds") == 0) seconds = std::atof(argv[i + 1]);
  }
  if (domain < 0 || std::getenv("CYCLONEDDS_URI") == nullptr) {
    std::fprintf(
        stderr,
        "usage: CYCLONEDDS_URI=file://...loopback.xml graph_probe --domain N [--seconds S]\n");
    return 1;
  }
  const dds_entity_t participant =
      dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (participant < 0) return 1;
  dds_guid_t self;
  dds_get_guid(participant, &self);
  const dds_entity_t participants =
      dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
  const dds_entity_t writers =
      dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  const dds_entity_t readers =
      dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  std::set<std::string> remote_participants, writer_topics, reader_topics;
  const dds_time_t end = dds_time() + static_cast<dds_duration_t>(seconds * 1e9);
  while (dds_time() < end) {
    void * samples[64] = {};
    dds_sample_info_t infos[64];
    const dds_return_t n = dds_take(participants, samples, infos, 64, 64);
    for (dds_return_t i = 0; i < n; ++i) {
      const auto * p = static_cast<const dds_builtintopic_participant_t *>(samples[i]);
      if (infos[i].valid_data && std::memcmp(p->key.v, self.v, sizeof self.v) != 0) {
        remote_participants.insert(
            std::string(reinterpret_cast<const char *>(p->key.v), sizeof p->key.v));
      }
    }
    if (n > 0) dds_return_loan(participants, samples, n);
    take_endpoints(writers, self, writer_topics);
    take_endpoints(readers, self, reader_topics);
    dds_sleepfor(DDS_MSECS(50));
  }
  std::printf("{\"participants\": %zu, ", remote_participants.size());
  print("writers", writer_topics);
  std::printf(", ");
  print("readers", reader_topics);
  std::printf("}\n");
  dds_delete(participant);
  return 0;
}
