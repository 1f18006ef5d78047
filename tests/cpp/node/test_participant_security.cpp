// The node's DDS Security participant QoS: Cyclone's plugins found for this libddsc, and the
// dds.sec.* properties naming them and the enclave's files.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "openral_hal/node/participant_security.hpp"

namespace openral::hal
{
namespace
{

std::string prop(const dds_qos_t * qos, const char * name)
{
  char * value = nullptr;
  if (!dds_qget_prop(qos, name, &value)) return "<unset>";
  std::string out = value;
  dds_free(value);
  return out;
}

TEST(ParticipantSecurity, PluginsAreFoundNextToTheLoadedLibddsc)
{
  const std::string dir = security_plugin_dir();
  for (const char * lib :
       {"libdds_security_auth.so", "libdds_security_ac.so", "libdds_security_crypto.so"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + lib)) << dir << "/" << lib;
  }
}

TEST(ParticipantSecurity, QosNamesThePluginsAndTheEnclaveFiles)
{
  const QosPtr qos = secure_participant_qos(EnclaveFiles::in_keystore("/ks", "/policy"));
  EXPECT_EQ(prop(qos.get(), "dds.sec.auth.identity_certificate"),
            "file:/ks/enclaves/policy/cert.pem");
  EXPECT_EQ(prop(qos.get(), "dds.sec.auth.private_key"), "file:/ks/enclaves/policy/key.pem");
  EXPECT_EQ(prop(qos.get(), "dds.sec.access.governance"),
            "file:/ks/enclaves/policy/governance.p7s");
  EXPECT_EQ(prop(qos.get(), "dds.sec.access.permissions"),
            "file:/ks/enclaves/policy/permissions.p7s");
  EXPECT_EQ(prop(qos.get(), "dds.sec.crypto.library.init"), "init_crypto");
  EXPECT_EQ(prop(qos.get(), "dds.sec.access.library.path"),
            security_plugin_dir() + "/libdds_security_ac.so");
}

TEST(ParticipantSecurity, DisabledSecurityMeansAPlainParticipant)
{
  unsetenv("ROS_SECURITY_ENABLE");
  EXPECT_EQ(participant_qos_from_environment(""), nullptr);
}

}  // namespace
}  // namespace openral::hal
