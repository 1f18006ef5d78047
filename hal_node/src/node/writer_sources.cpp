#include "openral_hal/node/writer_sources.hpp"

#include <spdlog/spdlog.h>

#include <memory>

namespace openral::hal
{
namespace
{

struct EndpointDeleter
{
  void operator()(dds_builtintopic_endpoint_t * e) const noexcept { dds_builtintopic_free_endpoint(e); }
};

}  // namespace

std::uint64_t WriterSources::source_of(dds_entity_t reader, dds_instance_handle_t publication)
{
  if (const auto it = participant_of_.find(publication); it != participant_of_.end()) {
    return it->second;
  }
  const std::unique_ptr<dds_builtintopic_endpoint_t, EndpointDeleter> writer(
    dds_get_matched_publication_data(reader, publication));
  if (!writer) {
    return publication;
  }
  const std::uint64_t source = writer->participant_instance_handle;
  participant_of_.emplace(publication, source);
  if (alive_.insert(source).second) {
    const auto & g = writer->participant_key.v;
    spdlog::info(
      "command source {:#x} is participant {:02x}{:02x}{:02x}{:02x}:{:02x}{:02x}{:02x}{:02x}:{:02x}{:02x}{:02x}{:02x}",
      source, g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], g[8], g[9], g[10], g[11]);
  }
  return source;
}

std::vector<dds_instance_handle_t> WriterSources::matched(dds_entity_t reader)
{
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
