#include "hmi_bridge/core/foxglove/protocol.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "hmi_bridge/core/foxglove/viz.h"

namespace usar::bridge::foxglove {
namespace {

using nlohmann::json;

TEST(Protocol, ServerMessagesFollowTheSpec) {
  const json info = json::parse(server_info("srv", {"clientPublish", "time"}, {"json", "cdr"}, "s1", {{"k", "v"}}));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["capabilities"], json::array({"clientPublish", "time"}));
  EXPECT_EQ(info["supportedEncodings"], json::array({"json", "cdr"}));
  const json adv = json::parse(advertise({{3, "status", "cdr", "usar_msgs::msg::dds_::RobotStatus_", "idl", "omgidl"}}));
  EXPECT_EQ(adv["op"], "advertise");
  EXPECT_EQ(adv["channels"][0]["id"], 3);
  EXPECT_EQ(adv["channels"][0]["schemaEncoding"], "omgidl");
  EXPECT_EQ(json::parse(status(StatusLevel::kWarning, "x"))["level"], 1);
}

TEST(Protocol, BinaryFramesAreLittleEndianWithTheRightOpcodes) {
  const std::string f = message_data(0x01020304u, 0x1122334455667788ull, "ab");
  ASSERT_EQ(f.size(), 1u + 4 + 8 + 2);
  EXPECT_EQ(f[0], 0x01);
  EXPECT_EQ(static_cast<unsigned char>(f[1]), 0x04);
  EXPECT_EQ(static_cast<unsigned char>(f[4]), 0x01);
  EXPECT_EQ(static_cast<unsigned char>(f[5]), 0x88);
  EXPECT_EQ(static_cast<unsigned char>(f[12]), 0x11);
  EXPECT_EQ(f.substr(13), "ab");
  const std::string t = time_frame(5);
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(t[0], 0x02);
  EXPECT_EQ(t[1], 5);
}

TEST(Protocol, ClientFramesAreParsedAndMalformedOnesExplained) {
  auto s = parse_client_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":3}]})");
  ASSERT_TRUE(std::holds_alternative<Subscribe>(s));
  EXPECT_EQ(std::get<Subscribe>(s).subscriptions[0], std::make_pair(1u, 3u));
  EXPECT_TRUE(std::holds_alternative<ParseError>(parse_client_text("{")));
  EXPECT_TRUE(std::holds_alternative<ParseError>(parse_client_text(R"({"op":"subscribe","subscriptions":[{"id":-1}]})")));
  EXPECT_TRUE(std::holds_alternative<Unsupported>(parse_client_text(R"({"op":"getParameters"})")));
  std::string bin("\x01\x07\x00\x00\x00{}", 7);
  auto d = parse_client_binary(bin);
  ASSERT_TRUE(std::holds_alternative<ClientData>(d));
  EXPECT_EQ(std::get<ClientData>(d).channel_id, 7u);
  EXPECT_EQ(std::get<ClientData>(d).payload, "{}");
  EXPECT_TRUE(std::holds_alternative<ParseError>(parse_client_binary(std::string("\x01\x07", 2))));
  EXPECT_TRUE(std::holds_alternative<ParseError>(parse_client_binary(std::string("\x05\x00\x00\x00\x00", 5))));
}

TEST(Protocol, SessionTracksSubscriptionsAndRefusesBadRequests) {
  Session s;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> added;
  auto r = s.on_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":3},{"id":2,"channelId":99}]})", {3, 4},
                     {"json"}, &added);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NE(r[0].find("unknown channel 99"), std::string::npos);
  EXPECT_EQ(added, (std::vector<std::pair<std::uint32_t, std::uint32_t>>{{1, 3}}));
  EXPECT_EQ(s.subscriptions_for(3), std::vector<std::uint32_t>{1});
  r = s.on_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":4}]})", {3, 4}, {"json"});
  ASSERT_EQ(r.size(), 1u) << "subscription ids may not be reused while active";
  r = s.on_text(R"({"op":"unsubscribe","subscriptionIds":[1]})", {3, 4}, {"json"});
  EXPECT_TRUE(r.empty()) << "a known subscription is removed without a status";
  EXPECT_TRUE(s.subscriptions_for(3).empty());
  // An unknown (or already removed) subscription id is a bad request like any other: a warning.
  r = s.on_text(R"({"op":"unsubscribe","subscriptionIds":[1,77]})", {3, 4}, {"json"});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NE(r[0].find("unknown subscription id 1"), std::string::npos) << r[0];
  EXPECT_NE(r[0].find("\"level\":1"), std::string::npos) << "a warning: " << r[0];
  EXPECT_NE(r[1].find("unknown subscription id 77"), std::string::npos) << r[1];
  r = s.on_text(R"({"op":"advertise","channels":[{"id":5,"topic":"t","encoding":"protobuf","schemaName":"x"}]})", {}, {"json"});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NE(r[0].find("not supported (supported: json)"), std::string::npos);
  s.on_text(R"({"op":"advertise","channels":[{"id":6,"topic":"joystick","encoding":"json","schemaName":"x"}]})", {}, {"json"});
  ASSERT_TRUE(s.client_channel(6).has_value());
  EXPECT_EQ(s.client_channel(6)->topic, "joystick");
  r = s.on_text(R"({"op":"unadvertise","channelIds":[6,8]})", {}, {"json"});
  ASSERT_EQ(r.size(), 1u) << "only the unknown client channel is refused";
  EXPECT_NE(r[0].find("unknown client channel id 8"), std::string::npos) << r[0];
  EXPECT_FALSE(s.client_channel(6).has_value());
}

TEST(Viz, MessagesCarryFoxgloveSchemasAndFields) {
  EXPECT_FALSE(json_schema("foxglove.Grid").empty());
  EXPECT_FALSE(json_schema("foxglove.SceneUpdate").empty());
  EXPECT_TRUE(json_schema("foxglove.Nope").empty());
  GridImage g;
  g.width = 2;
  g.height = 1;
  g.classes = {1, 2};
  const json grid_msg = json::parse(grid(SimTime::from_seconds(1.5), "map", g));
  EXPECT_EQ(grid_msg["column_count"], 2);
  EXPECT_EQ(grid_msg["timestamp"]["sec"], 1);
  EXPECT_EQ(grid_msg["timestamp"]["nsec"], 500000000);
  EXPECT_EQ(grid_msg["data"].get<std::string>().size(), 12u) << "8 bytes of RGBA in base64";
  RobotViz r;
  r.robot_id = "robot_1";
  r.waypoints = {Vec2(1, 1)};
  const json scene = json::parse(scene_update(SimTime{}, "map", 0.4, {r}, {{1, Vec2(2, 2), VictimLabel::kReal}}));
  ASSERT_EQ(scene["entities"].size(), 2u);
  EXPECT_EQ(scene["entities"][0]["cubes"].size(), 1u);
  EXPECT_EQ(scene["entities"][0]["spheres"].size(), 1u);
}

}  // namespace
}  // namespace usar::bridge::foxglove
