#include "openral_hal/node/participant_security.hpp"

#include <dlfcn.h>
#include <spdlog/spdlog.h>

#include <ctime>
#include <filesystem>

#include "openral_hal/config_error.hpp"

namespace openral::hal
{
namespace
{

namespace fs = std::filesystem;

constexpr const char * kDefaultEnclave = "/panda_mobile_hal";
constexpr const char * kPlugins[] = {"libdds_security_auth.so", "libdds_security_ac.so",
                                     "libdds_security_crypto.so"};

}  // namespace

std::string security_plugin_dir()
{
  // Ask the dynamic linker where libddsc is, rather than baking one machine's path in.
  Dl_info info{};
  if (dladdr(reinterpret_cast<void *>(&dds_create_participant), &info) == 0 ||
      info.dli_fname == nullptr) {
    throw ConfigError("security: cannot locate libddsc to find the DDS Security plugins");
  }
  const fs::path lib_dir = fs::canonical(info.dli_fname).parent_path();
  std::string searched;
  for (const fs::path & dir : {lib_dir / "libddsc0debian", lib_dir}) {
    bool all = true;
    for (const char * plugin : kPlugins) all = all && fs::exists(dir / plugin);
    if (all) return dir.string();
    searched += (searched.empty() ? "" : ", ") + dir.string();
  }
  throw ConfigError(
      "security: DDS Security plugins (libdds_security_{auth,ac,crypto}.so) not found in " +
      searched + " (the bundled build installs them beside libddsc: scripts/build_cyclonedds.sh)");
}

QosPtr secure_participant_qos(const EnclaveFiles & files)
{
  const std::string dir = security_plugin_dir() + "/";
  QosPtr qos(dds_create_qos());
  const auto prop = [&](const char * name, const std::string & value) {
    dds_qset_prop(qos.get(), name, value.c_str());
  };
  const auto file = [&](const char * name, const std::string & path) {
    prop(name, "file:" + path);
  };
  prop("dds.sec.auth.library.path", dir + kPlugins[0]);
  prop("dds.sec.auth.library.init", "init_authentication");
  prop("dds.sec.auth.library.finalize", "finalize_authentication");
  prop("dds.sec.access.library.path", dir + kPlugins[1]);
  prop("dds.sec.access.library.init", "init_access_control");
  prop("dds.sec.access.library.finalize", "finalize_access_control");
  prop("dds.sec.crypto.library.path", dir + kPlugins[2]);
  prop("dds.sec.crypto.library.init", "init_crypto");
  prop("dds.sec.crypto.library.finalize", "finalize_crypto");
  file("dds.sec.auth.identity_ca", files.identity_ca);
  file("dds.sec.auth.identity_certificate", files.certificate);
  file("dds.sec.auth.private_key", files.private_key);
  file("dds.sec.access.permissions_ca", files.permissions_ca);
  file("dds.sec.access.governance", files.governance);
  file("dds.sec.access.permissions", files.permissions);
  return qos;
}

QosPtr participant_qos_from_environment(const std::string & enclave_option)
{
  const SecuritySettings settings =
      SecuritySettings::from_environment(enclave_option, kDefaultEnclave);
  std::string warning;
  const std::optional<EnclaveFiles> files = checked_enclave(settings, warning, std::time(nullptr));
  if (!files) {
    if (!warning.empty()) spdlog::warn("security: {}", warning);
    return nullptr;
  }
  spdlog::info("security: DDS Security on, enclave {} from keystore {} ({})", settings.enclave,
               settings.keystore,
               settings.strategy == SecurityStrategy::kEnforce ? "Enforce" : "Permissive");
  return secure_participant_qos(*files);
}

}  // namespace openral::hal
