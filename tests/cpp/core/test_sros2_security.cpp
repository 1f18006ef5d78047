// SROS2 settings and keystore checks, on a real keystore made by scripts/keystore.sh.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "openral_hal/config_error.hpp"
#include "openral_hal/sros2_security.hpp"

namespace openral::hal
{
namespace
{

namespace fs = std::filesystem;

class Sros2Security : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    root_ = fs::temp_directory_path() / ("openral-sros2-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    const std::string cmd = "bash " OPENRAL_SOURCE_DIR "/scripts/keystore.sh " +
                            (root_ / "ks").string() + " >/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  void SetUp() override
  {
    for (const char * v : {"ROS_SECURITY_ENABLE", "ROS_SECURITY_STRATEGY", "ROS_SECURITY_KEYSTORE",
                           "ROS_SECURITY_ENCLAVE_OVERRIDE"}) {
      unsetenv(v);
    }
  }

  static SecuritySettings enforced(const fs::path & keystore,
                                   const std::string & enclave = "/panda_mobile_hal")
  {
    return {true, SecurityStrategy::kEnforce, keystore.string(), enclave};
  }

  /// The ConfigError message of checked_enclave, or "" if it passed.
  static std::string refusal(const SecuritySettings & s, std::time_t now = std::time(nullptr))
  {
    std::string warning;
    try {
      checked_enclave(s, warning, now);
    } catch (const ConfigError & e) {
      return e.what();
    }
    return "";
  }

  static inline fs::path root_;
};

TEST_F(Sros2Security, EnvironmentFollowsRclPrecedenceForTheEnclave)
{
  EXPECT_FALSE(SecuritySettings::from_environment("", "/panda_mobile_hal").enabled);
  setenv("ROS_SECURITY_ENABLE", "true", 1);
  setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
  setenv("ROS_SECURITY_KEYSTORE", "/ks", 1);
  SecuritySettings s = SecuritySettings::from_environment("", "/panda_mobile_hal");
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.strategy, SecurityStrategy::kEnforce);
  EXPECT_EQ(s.keystore, "/ks");
  EXPECT_EQ(s.enclave, "/panda_mobile_hal");
  EXPECT_EQ(SecuritySettings::from_environment("/option", "/panda_mobile_hal").enclave, "/option");
  setenv("ROS_SECURITY_ENCLAVE_OVERRIDE", "/override", 1);
  EXPECT_EQ(SecuritySettings::from_environment("/option", "/panda_mobile_hal").enclave,
            "/override");
}

TEST_F(Sros2Security, AmbiguousValuesAreRefusedNotReadAsOff)
{
  setenv("ROS_SECURITY_ENABLE", "True", 1);
  EXPECT_THROW(SecuritySettings::from_environment("", "/a"), ConfigError);
  setenv("ROS_SECURITY_ENABLE", "true", 1);
  setenv("ROS_SECURITY_STRATEGY", "enforce", 1);
  EXPECT_THROW(SecuritySettings::from_environment("", "/a"), ConfigError);
  unsetenv("ROS_SECURITY_STRATEGY");
  for (const char * bad : {"relative", "/a/../b", "/a/", "/a b"}) {
    EXPECT_THROW(SecuritySettings::from_environment(bad, "/a"), ConfigError) << bad;
  }
}

TEST_F(Sros2Security, GoodEnclaveIsAcceptedWithItsSixFiles)
{
  std::string warning;
  const auto files =
      checked_enclave(enforced(root_ / "ks", "/teleop"), warning, std::time(nullptr));
  ASSERT_TRUE(files.has_value());
  EXPECT_EQ(files->certificate, (root_ / "ks/enclaves/teleop/cert.pem").string());
  EXPECT_TRUE(warning.empty());
}

TEST_F(Sros2Security, MissingFilesStopEnforceAndWarnUnderPermissive)
{
  const fs::path ks = root_ / "ks";
  EXPECT_NE(refusal(enforced(ks, "/nobody")).find("enclaves/nobody/identity_ca.cert.pem: missing"),
            std::string::npos);
  SecuritySettings permissive = enforced(root_ / "nowhere");
  permissive.strategy = SecurityStrategy::kPermissive;
  std::string warning;
  EXPECT_FALSE(checked_enclave(permissive, warning, std::time(nullptr)).has_value());
  EXPECT_NE(warning.find("WITHOUT DDS Security"), std::string::npos) << warning;
  SecuritySettings off = permissive;
  off.enabled = false;
  EXPECT_FALSE(checked_enclave(off, warning, std::time(nullptr)).has_value());
}

TEST_F(Sros2Security, CertificatesOutsideTheirValidityAreRefused)
{
  const std::time_t in_twenty_years = std::time(nullptr) + 20LL * 365 * 24 * 3600;
  const std::string late = refusal(enforced(root_ / "ks"), in_twenty_years);
  EXPECT_NE(late.find("identity_ca.cert.pem: expired on"), std::string::npos) << late;
  const std::string early = refusal(enforced(root_ / "ks"), 0);
  EXPECT_NE(early.find("identity_ca.cert.pem: not valid before"), std::string::npos) << early;
}

TEST_F(Sros2Security, AnExpiredGrantIsRefusedEvenWhenProperlySigned)
{
  const fs::path ks = root_ / "expired-grant";
  fs::copy(root_ / "ks", ks, fs::copy_options::recursive | fs::copy_options::copy_symlinks);
  const fs::path dir = ks / "enclaves/observer";
  const std::string cmd =
      "sed -i 's|<not_after>[^<]*</not_after>|<not_after>2020-01-01T00:00:00</not_after>|' " +
      (dir / "permissions.xml").string() + " && openssl smime -sign -text -in " +
      (dir / "permissions.xml").string() + " -out " + (dir / "permissions.p7s").string() +
      " -signer " + (ks / "public/permissions_ca.cert.pem").string() + " -inkey " +
      (ks / "private/permissions_ca.key.pem").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string why = refusal(enforced(ks, "/observer"));
  EXPECT_NE(why.find("observer/permissions.p7s: grant expired on 2020-01-01T00:00:00"),
            std::string::npos)
      << why;
}

TEST_F(Sros2Security, TamperedAndForeignFilesAreNamedWithTheReason)
{
  const fs::path ks = root_ / "broken";
  fs::copy(root_ / "ks", ks, fs::copy_options::recursive | fs::copy_options::copy_symlinks);
  const fs::path dir = ks / "enclaves/policy";

  // A permissions document whose text was edited after signing.
  std::ifstream in(dir / "permissions.p7s");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  s.replace(s.find("rt/cmd_vel"), 10, "rt/cmd_vek");
  std::ofstream(dir / "permissions.p7s") << s;
  EXPECT_NE(refusal(enforced(ks, "/policy"))
                .find("permissions.p7s: signature does not match the content"),
            std::string::npos);

  // Another enclave's key next to this enclave's certificate.
  fs::copy_file(dir / "../teleop/key.pem", dir / "key.pem", fs::copy_options::overwrite_existing);
  EXPECT_NE(refusal(enforced(ks, "/policy")).find("key.pem: not the private key of"),
            std::string::npos);

  // A certificate that is not a certificate.
  std::ofstream(dir / "cert.pem") << "garbage";
  EXPECT_NE(refusal(enforced(ks, "/policy")).find("cert.pem: not a PEM X.509 certificate"),
            std::string::npos);
}

}  // namespace
}  // namespace openral::hal
