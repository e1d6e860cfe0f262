// The operator's robot commands (common/dds/command_convert.h), the one conversion the bridge
// and the controller share: every action both ways, bodies unchanged, unknown actions refused
// (nullopt), a mode as received. No DDS traffic: messages are built and read in memory.
#include <gtest/gtest.h>

#include "common/dds/command_convert.h"

namespace usar::dds {
namespace {

namespace msg = usar_msgs::msg::dds_;

TEST(CommandConvert, AJoystickRoundTrips) {
  const JoystickInput in = from_msg(to_msg(JoystickInput{0.6, -0.2, true}));
  EXPECT_EQ(in.forward, 0.6);
  EXPECT_EQ(in.left, -0.2);
  EXPECT_TRUE(in.released);
}

TEST(CommandConvert, EveryWaypointActionRoundTripsWithItsPointsAndGain) {
  for (WaypointAction a : {WaypointAction::kAdd, WaypointAction::kClear, WaypointAction::kSetGain}) {
    const std::optional<WaypointInput> in = from_msg(to_msg(WaypointInput{a, {Vec2(1, 2), Vec2(-3, 4.5)}, 0.7}));
    ASSERT_TRUE(in);
    EXPECT_EQ(in->action, a);
    ASSERT_EQ(in->points.size(), 2u);
    EXPECT_EQ(in->points[1].x(), -3.0);
    EXPECT_EQ(in->points[1].y(), 4.5);
    EXPECT_EQ(in->gain, 0.7);
  }
  EXPECT_EQ(to_msg(WaypointInput{WaypointAction::kClear, {}, 0}).action(), msg::WAYPOINT_CLEAR);
  msg::WaypointCommand_ bad;
  bad.action(static_cast<msg::WaypointAction_>(7));
  EXPECT_FALSE(from_msg(bad));
}

TEST(CommandConvert, EveryModeActionAndModeRoundTripsAndAnUnknownModeReadsAsReceived) {
  for (ModeAction a : {ModeAction::kSetMode, ModeAction::kSetWeight, ModeAction::kSetOverride})
    for (int mode = 0; mode < 5; ++mode) {
      const std::optional<ModeInput> in = from_msg(to_msg(ModeInput{a, mode, 0.25, true}));
      ASSERT_TRUE(in);
      EXPECT_EQ(in->action, a);
      EXPECT_EQ(in->mode, mode);
      EXPECT_EQ(in->autonomy_weight, 0.25);
      EXPECT_TRUE(in->override_on);
    }
  EXPECT_EQ(to_msg(ModeInput{ModeAction::kSetMode, 4, 0, false}).mode(), msg::MODE_BEHAVIOUR_WEIGHTING);
  msg::ModeCommand_ m;
  m.action(msg::MODE_ACTION_SET_MODE);
  m.mode(static_cast<msg::Mode_>(9));
  EXPECT_EQ(from_msg(m)->mode, 9);  // the controller refuses it by its number
  m.mode(static_cast<msg::Mode_>(4000000000u));
  EXPECT_EQ(from_msg(m)->mode, -1);
  m.action(static_cast<msg::ModeAction_>(3));
  EXPECT_FALSE(from_msg(m));
}

TEST(CommandConvert, EveryBehaviourActionRoundTripsWithItsFields) {
  for (int a = 0; a <= static_cast<int>(BehaviourAction::kLoad); ++a) {
    const BehaviourRequest out{static_cast<BehaviourAction>(a), "careful", "avoid", "avoid_static_obstacles",
                               "influence", 0.8, "name: x\n"};
    const std::optional<BehaviourRequest> in = from_msg(to_msg(out));
    ASSERT_TRUE(in) << a;
    EXPECT_EQ(static_cast<int>(in->action), a);
    EXPECT_EQ(in->behaviour, "careful");
    EXPECT_EQ(in->schema, "avoid");
    EXPECT_EQ(in->schema_type, "avoid_static_obstacles");
    EXPECT_EQ(in->param, "influence");
    EXPECT_EQ(in->value, 0.8);
    EXPECT_EQ(in->document, "name: x\n");
  }
  EXPECT_EQ(to_msg(BehaviourRequest{BehaviourAction::kSave, "", "", "", "", 0, ""}).action(), msg::BEHAVIOUR_SAVE);
  msg::BehaviourCommand_ bad;
  bad.action(static_cast<msg::BehaviourAction_>(8));
  EXPECT_FALSE(from_msg(bad));
}

}  // namespace
}  // namespace usar::dds
