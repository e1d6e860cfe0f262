#include "common/dds/key_filter.h"

#include <gtest/gtest.h>
#include <usar_idl/sensorsPubSubTypes.h>

namespace usar::dds {
namespace {

std::vector<unsigned char> serialize(const usar_msgs::msg::dds_::SensorFrame_& f) {
  usar_msgs::msg::dds_::SensorFrame_PubSubType t;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(t.getSerializedSizeProvider(const_cast<void*>(static_cast<const void*>(&f)))());
  EXPECT_TRUE(t.serialize(const_cast<void*>(static_cast<const void*>(&f)), &payload));
  return {payload.data, payload.data + payload.length};
}

TEST(KeyFilter, MatchesTheFirstStringMemberExactly) {
  usar_msgs::msg::dds_::SensorFrame_ f;
  f.robot_id("robot_1");
  f.tick(3);
  const auto bytes = serialize(f);
  EXPECT_TRUE(KeyFilter({"robot_1"}).matches(bytes.data(), bytes.size()));
  EXPECT_TRUE(KeyFilter({"robot_9", "robot_1"}).matches(bytes.data(), bytes.size()));
  EXPECT_FALSE(KeyFilter({"robot_10"}).matches(bytes.data(), bytes.size()));
  EXPECT_FALSE(KeyFilter({"robot_"}).matches(bytes.data(), bytes.size())) << "prefixes do not match";
  EXPECT_FALSE(KeyFilter({}).matches(bytes.data(), bytes.size()));
}

TEST(KeyFilter, RejectsTruncatedOrMalformedPayloadsWithoutReadingPastThem) {
  usar_msgs::msg::dds_::SensorFrame_ f;
  f.robot_id("robot_1");
  auto bytes = serialize(f);
  KeyFilter k({"robot_1"});
  for (std::size_t n = 0; n < 15; ++n) EXPECT_FALSE(k.matches(bytes.data(), n)) << n;
  bytes[4] = 0xff;  // absurd string length
  EXPECT_FALSE(k.matches(bytes.data(), bytes.size()));
  EXPECT_FALSE(k.matches(nullptr, 100));
}

TEST(KeyFilter, ExpressionListsOneTermPerKey) {
  EXPECT_EQ(key_filter_expression("robot_id", 3), "robot_id = %0 OR robot_id = %1 OR robot_id = %2");
}

}  // namespace
}  // namespace usar::dds
