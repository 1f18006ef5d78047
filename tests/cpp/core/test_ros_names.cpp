#include "openral_hal/ros_names.hpp"

#include <gtest/gtest.h>

#include <string>

#include "openral_hal/config_error.hpp"

namespace openral::hal
{
namespace
{

TEST(RosNames, RootAndEmptyAreTheRootNamespace)
{
  EXPECT_EQ(normalize_namespace(""), "/");
  EXPECT_EQ(normalize_namespace("/"), "/");
}

TEST(RosNames, RelativeNamespaceIsMadeAbsolute)
{
  EXPECT_EQ(normalize_namespace("robot1"), "/robot1");
  EXPECT_EQ(normalize_namespace("/fleet/robot_2"), "/fleet/robot_2");
}

TEST(RosNames, InvalidNamespacesNameTheFieldAndTheRule)
{
  const auto refused = [](const std::string & ns, const std::string & rule) {
    try {
      normalize_namespace(ns);
    } catch (const ConfigError & e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("'namespace'"), std::string::npos) << what;
      EXPECT_NE(what.find(rule), std::string::npos) << what;
      return;
    }
    ADD_FAILURE() << "accepted " << ns;
  };
  refused("/robot1/", "trailing");
  refused("/a//b", "empty token");
  refused("/1robot", "digit");
  refused("/ro-bot", "letters, digits");
  refused("/ro bot", "letters, digits");
  refused("/" + std::string(kMaxNamespaceLength, 'a'), "at most");
}

TEST(RosNames, NodeNames)
{
  EXPECT_NO_THROW(validate_node_name("panda_mobile_hal"));
  EXPECT_THROW(validate_node_name(""), ConfigError);
  EXPECT_THROW(validate_node_name("panda/hal"), ConfigError);
  EXPECT_THROW(validate_node_name("9hal"), ConfigError);
}

TEST(RosNames, DdsTopicNamesFollowRmwCyclonedds)
{
  EXPECT_EQ(dds_topic_name("/", "joint_states"), "rt/joint_states");
  EXPECT_EQ(dds_topic_name("/robot1", "joint_states"), "rt/robot1/joint_states");
  EXPECT_EQ(dds_topic_name("/fleet/r2", "openral/safe_action/body_twist"),
            "rt/fleet/r2/openral/safe_action/body_twist");
}

}  // namespace
}  // namespace openral::hal
