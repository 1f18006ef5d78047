#include "openral_hal/type_identity.hpp"

#include "openral_msgs/type_hashes.hpp"

namespace openral::hal
{

std::optional<std::string_view> rihs01_of(std::string_view dds_type_name) noexcept
{
  for (const msgs::TypeHash & t : msgs::kTypeHashes) {
    if (dds_type_name == t.dds_type) {
      return std::string_view(t.rihs01);
    }
  }
  return std::nullopt;
}

std::string type_hash_user_data(std::string_view rihs01)
{
  return "typehash=" + std::string(rihs01) + ";";
}

std::optional<std::string_view> announced_type_hash(std::string_view user_data) noexcept
{
  constexpr std::string_view kKey = "typehash=";
  while (!user_data.empty()) {
    const std::size_t end = user_data.find(';');
    const std::string_view pair = user_data.substr(0, end);
    if (pair.substr(0, kKey.size()) == kKey) {
      return pair.substr(kKey.size());
    }
    if (end == std::string_view::npos) {
      break;
    }
    user_data.remove_prefix(end + 1);
  }
  return std::nullopt;
}

bool admitted(WriterVerdict v, bool allow_hashless) noexcept
{
  return v == WriterVerdict::kAccepted || (v == WriterVerdict::kNoHash && allow_hashless);
}

WriterVerdict judge_writer(std::string_view ours,
                           std::optional<std::string_view> announced) noexcept
{
  if (!announced) {
    return WriterVerdict::kNoHash;
  }
  return *announced == ours ? WriterVerdict::kAccepted : WriterVerdict::kWrongHash;
}

}  // namespace openral::hal
