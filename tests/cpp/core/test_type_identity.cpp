#include "openral_hal/type_identity.hpp"

#include <gtest/gtest.h>

namespace openral::hal
{
namespace
{

constexpr std::string_view kJointState =
    "RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e";
constexpr std::string_view kTwist =
    "RIHS01_9c45bf16fe0983d80e3cfe750d6835843d265a9a6c46bd2e609fcddde6fb8d2a";

TEST(TypeIdentity, BuildTimeHashesOfStandardTypesAreRos2s)
{
  EXPECT_EQ(rihs01_of("sensor_msgs::msg::dds_::JointState_"), kJointState);
  EXPECT_EQ(rihs01_of("geometry_msgs::msg::dds_::Twist_"), kTwist);
  EXPECT_FALSE(rihs01_of("sensor_msgs::msg::dds_::Imu_"));
  for (const char * t :
       {"openral_msgs::msg::dds_::CartesianDeltaChunk_", "openral_msgs::msg::dds_::ActionChunk_",
        "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_"}) {
    const auto h = rihs01_of(t);
    ASSERT_TRUE(h) << t;
    EXPECT_EQ(h->size(), 7u + 64u) << t;
  }
}

TEST(TypeIdentity, ParsesTheHashAmongOtherUserDataPairs)
{
  EXPECT_EQ(announced_type_hash("typehash=RIHS01_ab;"), "RIHS01_ab");
  EXPECT_EQ(announced_type_hash("enclave=/;typehash=RIHS01_cd;x=1;"), "RIHS01_cd");
  EXPECT_EQ(announced_type_hash("typehash=RIHS01_ef"), "RIHS01_ef");  // no final ';'
  EXPECT_FALSE(announced_type_hash(""));
  EXPECT_FALSE(announced_type_hash("enclave=/;"));
  EXPECT_FALSE(announced_type_hash("xtypehash=RIHS01_ab;"));
  EXPECT_EQ(type_hash_user_data(kTwist), "typehash=" + std::string(kTwist) + ";");
  EXPECT_EQ(announced_type_hash(type_hash_user_data(kTwist)), kTwist);
}

TEST(TypeIdentity, VerdictsAndTheHashlessSwitch)
{
  EXPECT_EQ(judge_writer(kTwist, kTwist), WriterVerdict::kAccepted);
  EXPECT_EQ(judge_writer(kTwist, kJointState), WriterVerdict::kWrongHash);
  EXPECT_EQ(judge_writer(kTwist, std::string_view("")), WriterVerdict::kWrongHash);
  EXPECT_EQ(judge_writer(kTwist, std::nullopt), WriterVerdict::kNoHash);
  EXPECT_TRUE(admitted(WriterVerdict::kAccepted, false));
  EXPECT_FALSE(admitted(WriterVerdict::kWrongHash, true));
  EXPECT_FALSE(admitted(WriterVerdict::kNoHash, false));
  EXPECT_TRUE(admitted(WriterVerdict::kNoHash, true));
}

}  // namespace
}  // namespace openral::hal
