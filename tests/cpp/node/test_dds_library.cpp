// DdsLibrary: which Cyclone DDS the node runs on, and the fixes a system build lacks.

#include <gtest/gtest.h>

#include "openral_hal/node/dds_library.hpp"

namespace openral::hal
{
namespace
{

bool any_mentions(const std::vector<std::string> & lines, const std::string & what)
{
  for (const std::string & line : lines) {
    if (line.find(what) != std::string::npos) return true;
  }
  return false;
}

TEST(DdsLibrary, TheBundledBuildCarriesEveryFix)
{
  const DdsLibrary lib = linked_dds_library();
  if (lib.patches.empty()) GTEST_SKIP() << "built with -DOPENRAL_CYCLONEDDS=system";
  EXPECT_EQ(lib.version, "0.10.5");
  EXPECT_FALSE(lib.type_discovery);
  EXPECT_TRUE(missing_dds_fixes(lib).empty());
  EXPECT_EQ(describe(lib), "Cyclone DDS 0.10.5 + 0001-sedp-announce-participant-guid");
}

TEST(DdsLibrary, AnUnpatchedSystemBuildNamesBothMissingFixes)
{
  const DdsLibrary ros_cyclone{"0.10.2", {}, true};
  const std::vector<std::string> missing = missing_dds_fixes(ros_cyclone);
  ASSERT_EQ(missing.size(), 2U);
  EXPECT_TRUE(any_mentions(missing, "PID_PARTICIPANT_GUID"));
  EXPECT_TRUE(any_mentions(missing, "_CREATED_BY_BARE_DDS_APP_"));
  EXPECT_TRUE(any_mentions(missing, "type discovery"));
  EXPECT_EQ(describe(ros_cyclone), "Cyclone DDS 0.10.2 (system build, unpatched)");
}

TEST(DdsLibrary, ASystemBuildWithoutTypeDiscoveryLacksOnlyTheNamingFix)
{
  const std::vector<std::string> missing = missing_dds_fixes({"0.10.5", {}, false});
  ASSERT_EQ(missing.size(), 1U);
  EXPECT_TRUE(any_mentions(missing, "PID_PARTICIPANT_GUID"));
}

}  // namespace
}  // namespace openral::hal
