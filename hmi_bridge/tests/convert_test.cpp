// The bridge's IDL conversions (hmi_bridge/convert/bridge_convert.h) that the
// integration tests do not reach one by one: a fleet line from a robot's
// summary, attention levels both ways. No DDS traffic.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace usar::bridge
