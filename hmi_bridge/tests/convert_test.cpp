// The bridge's IDL conversions (hmi_bridge/convert/bridge_convert.h) that the
// integration tests do not reach one by one: a fleet line from a robot's
// summary, attention levels both ways. No DDS traffic.
#include <gtest/gtest.h>
#include <usar_idl/operatorPubSubTypes.h>

#include <string>
#include <variant>

#include "hmi_bridge/convert/bridge_convert.h"

namespace usar::bridge {
namespace {

TEST(BridgeConvert, AFleetLineCarriesTheRobotsStatusAttentionAndLiveness) {
  RobotSummary r;
  r.status.robot_id = "robot_2";
  r.status.tick = 77;
  r.status.pose = {3.0, 4.0, 0.5};
  r.status.mode = ControlMode::kBehaviourWeighting;
  r.status.behaviour = "explore";
  r.status.fsm_state = "explore";
  r.has_status = true;
  r.attention = Attention::kNeedsAttention;
  r.attention_message = "stuck";
  r.open_alerts = 2;
  const msg::FleetRobot_ fr = to_msg(r, true);
  EXPECT_EQ(fr.robot_id(), "robot_2");
  EXPECT_EQ(fr.last_tick(), 77u);
  EXPECT_DOUBLE_EQ(fr.pose().x(), 3.0);
  EXPECT_EQ(fr.mode(), msg::MODE_BEHAVIOUR_WEIGHTING);
  EXPECT_EQ(fr.behaviour(), "explore");
  EXPECT_EQ(fr.attention(), msg::ATTENTION_NEEDS_ATTENTION);
  EXPECT_EQ(fr.attention_message(), "stuck");
  EXPECT_EQ(fr.open_alerts(), 2u);
  EXPECT_TRUE(fr.online());
}

TEST(BridgeConvert, ARobotKnownOnlyFromAlertsSaysAutonomousAsBefore) {
  RobotSummary r;
  r.status.robot_id = "robot_9";
  r.attention = Attention::kOffline;
  const msg::FleetRobot_ fr = to_msg(r, false);
  EXPECT_EQ(fr.mode(), msg::MODE_AUTONOMOUS);
  EXPECT_EQ(fr.attention(), msg::ATTENTION_OFFLINE);
  EXPECT_FALSE(fr.online());
}

TEST(BridgeConvert, AttentionLevelsRoundTripAndAnUnknownLevelReadsOk) {
  for (Attention a : {Attention::kOk, Attention::kNeedsAttention, Attention::kOperatorInControl, Attention::kOffline})
    EXPECT_EQ(attention_from(attention_to(a)), a) << attention_name(a);
  EXPECT_EQ(attention_from(static_cast<msg::AttentionLevel_>(9)), Attention::kOk);
}

// Found by the operator_cdr fuzz target (tests/fuzz/corpus/operator_cdr/empty_select): an
// empty CDR payload (a clientPublish of 5 bytes) copied from a null buffer, undefined behaviour.
TEST(BridgeConvert, AnEmptyCdrPayloadIsRefusedForEveryKindAndARealOneDecodes) {
  for (const CommandKind k : {CommandKind::kSelect, CommandKind::kJoystick, CommandKind::kWaypoints,
                              CommandKind::kBehaviour, CommandKind::kMode, CommandKind::kEstop, CommandKind::kLabel,
                              CommandKind::kAlert}) {
    const JsonCommand r = parse_operator_cdr(k, std::string_view());
    ASSERT_TRUE(std::holds_alternative<JsonCommandError>(r)) << kind_name(k);
    EXPECT_NE(std::get<JsonCommandError>(r).reason.find("does not decode as"), std::string::npos)
        << std::get<JsonCommandError>(r).reason;
  }
  msg::SelectRobot_ m = to_msg(SelectCommand{{"c1", "op", "robot_1"}});
  msg::SelectRobot_PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t p(type.getSerializedSizeProvider(&m)());
  ASSERT_TRUE(type.serialize(&m, &p));
  const JsonCommand ok = parse_operator_cdr(
      CommandKind::kSelect, std::string_view(reinterpret_cast<const char*>(p.data), p.length));
  ASSERT_TRUE(std::holds_alternative<OperatorCommand>(ok)) << std::get<JsonCommandError>(ok).reason;
  EXPECT_EQ(std::get<SelectCommand>(std::get<OperatorCommand>(ok)).h.robot_id, "robot_1");
}

}  // namespace
}  // namespace usar::bridge
