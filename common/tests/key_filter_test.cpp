#include "common/dds/key_filter.h"

#include <gtest/gtest.h>
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <usar_idl/sensorsPubSubTypes.h>

#include "common/dds/key_filter_limits.h"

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

std::vector<std::string> robot_ids(std::size_t n) {
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < n; ++i) ids.push_back("robot_" + std::to_string(i));
  return ids;
}

TEST(KeyFilter, ParametersPackKeysIntoFewQuotedStringsThatFitFastDdsAnnouncements) {
  for (std::size_t n : {1u, 10u, 250u, 1000u, 2000u}) {
    const auto keys = robot_ids(n);
    const auto params = key_filter_parameters(keys);
    EXPECT_EQ(key_filter_keys(params), keys) << n << " keys come back in order";
    for (const auto& p : params) {
      EXPECT_LE(p.size(), kKeyFilterParameterChars) << p;
      EXPECT_EQ(p.front(), '\'');
      EXPECT_EQ(p.back(), '\'');
    }
    // What a remote Fast DDS writer parses (99 parameters) holds 2,000 robots packed, not 99.
    EXPECT_LE(params.size(), kKeyFilterMaxParameters) << n;
  }
  EXPECT_EQ(key_filter_parameters(robot_ids(250)).size(), 10u);
  EXPECT_EQ(key_filter_parameters({}), std::vector<std::string>{});
}

// The default plan hosts one robot per controller process (and the secure launch does): its
// reader announces exactly what it announced before the packing, one quoted key and "key = %0".
TEST(KeyFilter, AOneKeyFilterIsAnnouncedAsBeforeThePacking) {
  EXPECT_EQ(key_filter_parameters({"robot_1"}), std::vector<std::string>{"'robot_1'"});
  EXPECT_EQ(key_filter_expression("key", key_filter_parameters({"robot_1"}).size()), "key = %0");
  // The control: more keys than one do change (one parameter of three keys, not three).
  EXPECT_EQ(key_filter_parameters({"robot_1", "robot_2", "robot_3"}), std::vector<std::string>{"'robot_1,robot_2,robot_3'"});
}

TEST(KeyFilter, ParametersKeepEmptyKeysAndReadUnquotedOnes) {
  EXPECT_EQ(key_filter_parameters({""}), std::vector<std::string>{"''"});
  EXPECT_EQ(key_filter_keys({"''"}), std::vector<std::string>{""}) << "one empty key: it passes only an empty id";
  EXPECT_EQ(key_filter_keys(key_filter_parameters({"", "a", ""})), (std::vector<std::string>{"", "a", ""}));
  EXPECT_EQ(key_filter_keys({"robot_1"}), std::vector<std::string>{"robot_1"});
  EXPECT_EQ(key_filter_keys({"'robot_1'", "'robot_2,robot_3'"}),
            (std::vector<std::string>{"robot_1", "robot_2", "robot_3"}));
}

TEST(KeyFilter, ParametersRefuseKeysThatWouldChangeTheirMeaning) {
  EXPECT_THROW(key_filter_parameters({"robot_1,robot_2"}), std::invalid_argument);
  EXPECT_THROW(key_filter_parameters({"robot_'1"}), std::invalid_argument);
  EXPECT_THROW(key_filter_parameters({std::string(kKeyFilterParameterChars - 1, 'r')}), std::invalid_argument);
  EXPECT_NO_THROW(key_filter_parameters({std::string(kKeyFilterParameterChars - 2, 'r')}));
}

TEST(KeyFilter, TheFactoryPassesExactlyThePackedKeys) {
  const auto keys = robot_ids(1000);
  const auto params = key_filter_parameters(keys);
  using Size = eprosima::fastdds::dds::LoanableCollection::size_type;
  eprosima::fastdds::dds::LoanableSequence<const char*> seq(static_cast<Size>(params.size()));
  seq.length(static_cast<Size>(params.size()));
  for (std::size_t i = 0; i < params.size(); ++i) seq[static_cast<Size>(i)] = params[i].c_str();
  eprosima::fastdds::dds::IContentFilter* f = nullptr;
  ASSERT_EQ(key_filter_factory().create_content_filter(kKeyFilterClass, "t", nullptr, "", seq, f),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  ASSERT_NE(f, nullptr);
  auto* k = static_cast<KeyFilter*>(f);
  EXPECT_EQ(k->keys(), keys);
  for (const char* id : {"robot_0", "robot_999", "robot_1000", "robot_"}) {
    usar_msgs::msg::dds_::SensorFrame_ frame;
    frame.robot_id(id);
    const auto bytes = serialize(frame);
    EXPECT_EQ(k->matches(bytes.data(), bytes.size()), std::string(id) == "robot_0" || std::string(id) == "robot_999")
        << id;
  }
  key_filter_factory().delete_content_filter(kKeyFilterClass, f);
}

TEST(KeyFilter, AFilterIsTooLargeBeyondWhatRemoteWritersParse) {
  EXPECT_EQ(key_filter_too_large(key_filter_parameters(robot_ids(2000)), 2000), "");
  const auto params = key_filter_parameters(robot_ids(2500));
  ASSERT_GT(params.size(), kKeyFilterMaxParameters);
  const std::string why = key_filter_too_large(params, 2500);
  EXPECT_NE(why.find("2500 keys take " + std::to_string(params.size()) + " filter parameters"), std::string::npos) << why;
  EXPECT_NE(why.find("controller.robots_per_process"), std::string::npos) << why;
}

}  // namespace
}  // namespace usar::dds
