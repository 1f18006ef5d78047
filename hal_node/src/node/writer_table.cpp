#include "openral_hal/node/writer_table.hpp"

#include <spdlog/spdlog.h>

#include <memory>

namespace openral::hal
{
namespace
{

struct EndpointDeleter
{
  void operator()(dds_builtintopic_endpoint_t * e) const noexcept
  {
    dds_builtintopic_free_endpoint(e);
  }
};

}  // namespace

WriterTable::WriterTable(const DdsGraph & graph, bool allow_hashless)
{
  for (int t = 0; t < static_cast<int>(CommandTopic::kCount); ++t) {
    gates_.emplace_back(graph.reader(static_cast<CommandTopic>(t)), allow_hashless);
  }
}

std::optional<WriterRecord> WriterTable::look_up(CommandTopic topic,
                                                 dds_instance_handle_t publication)
{
  const WriterGate & gate = gates_[static_cast<std::size_t>(topic)];
  const std::unique_ptr<dds_builtintopic_endpoint_t, EndpointDeleter> writer(
      dds_get_matched_publication_data(gate.reader(), publication));
  if (!writer) {
    spdlog::warn(
        "{}: a sample of writer {:#x}, which is no longer matched: refused, its type is unproven",
        gate.topic(), publication);
    return std::nullopt;
  }
  WriterRecord r;
  r.verdict = gate.judge(*writer);
  r.source = writer->participant_instance_handle;
  if (topic != CommandTopic::kCmdVel && alive_.insert(r.source).second) {
    const auto & g = writer->participant_key.v;
    spdlog::info(
        "command source {:#x} is participant "
        "{:02x}{:02x}{:02x}{:02x}:{:02x}{:02x}{:02x}{:02x}:{:02x}{:02x}{:02x}{:02x}",
        r.source, g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], g[8], g[9], g[10], g[11]);
  }
  return r;
}

std::vector<dds_instance_handle_t> WriterTable::matched(CommandTopic topic) const
{
  const dds_entity_t reader = gates_[static_cast<std::size_t>(topic)].reader();
  std::vector<dds_instance_handle_t> handles(16);
  for (;;) {
    const dds_return_t n = dds_get_matched_publications(reader, handles.data(), handles.size());
    if (n < 0) {
      return {};
    }
    if (static_cast<std::size_t>(n) <= handles.size()) {
      handles.resize(static_cast<std::size_t>(n));
      return handles;
    }
    handles.resize(static_cast<std::size_t>(n));  // more than fit: ask again with room for all
  }
}

}  // namespace openral::hal
