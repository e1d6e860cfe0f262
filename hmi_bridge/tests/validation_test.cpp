// The bridge validates every command before any robot sees it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hmi_bridge/core/fleet_knowledge.h"

namespace usar::bridge {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

class ValidationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fleet_.robot_seen("robot_1");
    fleet_.robot_seen("robot_2");
    fleet_.set_arena(20, 20);
    RobotKnowledge k;
    k.robot_id = "robot_1";
    k.active_behaviour = "explore";
    k.behaviours = {{"explore", {{"avoid", "avoid_static_obstacles"}, {"ahead", "move_ahead"}}}, {"careful", {}}};
    k.schema_types = {{"avoid_static_obstacles",
                       {{"gain", 2, 0, 1000, "", "", false}, {"influence", 1.28, 0.05, 20, "m", "", false}}},
                      {"move_ahead", {{"gain", 30, 0, 1000, "", "", false}}}};
    fleet_.set_behaviours(k);
    fleet_.set_victim({7, VictimLabel::kUnknown});
    fleet_.set_alert({3, "robot_1", true, false, ""});
    fleet_.set_alert({4, "robot_1", false, false, ""});
    fleet_.set_alert({5, "robot_1", true, true, "op_a"});
  }
  std::string check(const OperatorCommand& c) { return validate(c, fleet_, limits_); }
  static CommandHeader h(const std::string& robot = "robot_1") { return {"c1", "op", robot}; }

  FleetKnowledge fleet_;
  ValidationLimits limits_;
};

struct BadCommand {
  const char* what;
  OperatorCommand command;
  const char* reason;  ///< a substring of the expected reason
};

TEST_F(ValidationTest, TheBadCommandTableIsRefusedWithTheRightReason) {
  BehaviourCommand set_gain{h(), BehaviourAction::kSetParam, "explore", "avoid", "", "gain", -5, ""};
  BehaviourCommand unknown_param = set_gain;
  unknown_param.param = "bravery";
  BehaviourCommand nan_gain = set_gain;
  nan_gain.value = kNaN;
  WaypointCommand too_many{h(), WaypointAction::kAdd, std::vector<Vec2>(101, Vec2(1, 1)), 0};
  BehaviourCommand huge{h(), BehaviourAction::kLoad, "", "", "", "", 0, std::string(70000, 'x')};
  const std::vector<BadCommand> table = {
      {"unknown robot", JoystickCommand{h("robot_9"), 0.5, 0, false}, "unknown robot 'robot_9' (known robots: robot_1, robot_2)"},
      {"empty robot", SelectCommand{h("")}, "robot_id is empty"},
      {"empty command id", JoystickCommand{{"", "op", "robot_1"}, 0, 0, false}, "command_id is empty"},
      {"empty operator", JoystickCommand{{"c", "", "robot_1"}, 0, 0, false}, "operator_id is empty"},
      {"NaN joystick", JoystickCommand{h(), kNaN, 0, false}, "forward = nan is not a finite number"},
      {"infinite joystick", JoystickCommand{h(), 0, kInf, false}, "left = inf is not a finite number"},
      {"joystick outside disc", JoystickCommand{h(), 0.9, 0.9, false}, "outside the unit disc"},
      {"no waypoints", WaypointCommand{h(), WaypointAction::kAdd, {}, 0}, "needs at least one point"},
      {"NaN waypoint", WaypointCommand{h(), WaypointAction::kAdd, {Vec2(kNaN, 1)}, 0}, "is not a finite point"},
      {"waypoint outside", WaypointCommand{h(), WaypointAction::kAdd, {Vec2(50, 1)}, 0}, "is outside the arena"},
      {"too many waypoints", too_many, "101 waypoints in one command; at most 100 allowed"},
      {"negative waypoint gain", WaypointCommand{h(), WaypointAction::kSetGain, {}, -1}, "waypoint gain -1 is out of range"},
      {"unknown behaviour", BehaviourCommand{h(), BehaviourAction::kSwitch, "sprint", "", "", "", 0, ""},
       "robot robot_1 has no behaviour 'sprint' (it has: explore, careful)"},
      {"behaviours not yet known", BehaviourCommand{h("robot_2"), BehaviourAction::kSwitch, "explore", "", "", "", 0, ""},
       "has not published its behaviours yet"},
      {"remove active", BehaviourCommand{h(), BehaviourAction::kRemove, "explore", "", "", "", 0, ""}, "is active"},
      {"duplicate behaviour", BehaviourCommand{h(), BehaviourAction::kAdd, "careful", "", "", "", 0, ""}, "already has"},
      {"bad behaviour name", BehaviourCommand{h(), BehaviourAction::kAdd, "a b", "", "", "", 0, ""}, "must be 1..64"},
      {"unknown schema type", BehaviourCommand{h(), BehaviourAction::kAddSchema, "explore", "s", "teleport", "", 0, ""},
       "unknown schema type 'teleport' (allowed: avoid_static_obstacles, move_ahead)"},
      {"unknown schema", BehaviourCommand{h(), BehaviourAction::kRemoveSchema, "explore", "noise", "", "", 0, ""},
       "has no schema 'noise' (it has: avoid, ahead)"},
      {"negative gain", set_gain, "gain = -5 is out of range (allowed: 0 .. 1000)"},
      {"unknown parameter", unknown_param, "has no parameter 'bravery' (allowed: gain, influence)"},
      {"NaN gain", nan_gain, "gain = nan is not a finite number"},
      {"oversized", huge, "bytes; at most 65536 allowed"},
      {"weight above 1", ModeCommand{h(), ModeAction::kSetWeight, controller::Mode::kWeighted, 1.5, false},
       "autonomy_weight 1.5 is out of range (allowed: 0 .. 1)"},
      {"NaN weight", ModeCommand{h(), ModeAction::kSetWeight, controller::Mode::kWeighted, kNaN, false}, "not a finite"},
      {"label unseen victim", LabelCommand{{"c", "op", ""}, 99, VictimLabel::kReal}, "no victim 99 in the registry"},
      {"label unknown", LabelCommand{{"c", "op", ""}, 7, VictimLabel::kUnknown}, "must be LABEL_REAL or LABEL_NEGATIVE"},
      {"unknown alert", AlertCommand{{"c", "op", ""}, 42, true, ""}, "no alert 42"},
      {"resolved alert", AlertCommand{{"c", "op", ""}, 4, false, ""}, "already resolved"},
      {"acknowledged twice", AlertCommand{{"c", "op", ""}, 5, true, ""}, "already acknowledged by op_a"},
      {"estop unknown robot", EstopCommand{h("robot_x"), true}, "unknown robot 'robot_x'"},
      {"control characters", JoystickCommand{{"c\n1", "op", "robot_1"}, 0, 0, false}, "printable characters"},
  };
  for (const auto& row : table) {
    const std::string reason = check(row.command);
    EXPECT_NE(reason.find(row.reason), std::string::npos) << row.what << ": got '" << reason << "'";
  }
}

// An alert the intervention service retired is forgotten: the bridge keeps no more alerts than
// the service does (the soak's finding, docs/reliability.md); the others stay.
TEST_F(ValidationTest, AForgottenAlertIsUnknownAndTheOthersStay) {
  EXPECT_EQ(fleet_.alert_count(), 3u);
  EXPECT_EQ(check(AlertCommand{{"c", "op", ""}, 4, false, ""}), "alert 4 is already resolved");
  fleet_.forget_alert(4);
  fleet_.forget_alert(99);  // unknown: ignored
  EXPECT_EQ(check(AlertCommand{{"c", "op", ""}, 4, false, ""}), "no alert 4");
  EXPECT_EQ(check(AlertCommand{{"c", "op", ""}, 3, true, "on it"}), "");
  EXPECT_EQ(fleet_.alert_count(), 2u);
}

TEST_F(ValidationTest, GoodCommandsPass) {
  const std::vector<OperatorCommand> good = {
      SelectCommand{h()},
      JoystickCommand{h(), 0.6, -0.6, false},
      JoystickCommand{h(), 0, 0, true},
      WaypointCommand{h(), WaypointAction::kAdd, {Vec2(1, 1), Vec2(19.9, 0.1)}, 0},
      WaypointCommand{h(), WaypointAction::kClear, {}, 0},
      WaypointCommand{h(), WaypointAction::kSetGain, {}, 120},
      BehaviourCommand{h(), BehaviourAction::kSwitch, "careful", "", "", "", 0, ""},
      BehaviourCommand{h(), BehaviourAction::kSetParam, "explore", "avoid", "", "influence", 0.8, ""},
      BehaviourCommand{h(), BehaviourAction::kAddSchema, "careful", "ahead2", "move_ahead", "", 0, ""},
      BehaviourCommand{h(), BehaviourAction::kSave, "", "", "", "", 0, ""},
      ModeCommand{h(), ModeAction::kSetMode, controller::Mode::kTeleoperated, 0, false},
      ModeCommand{h(), ModeAction::kSetWeight, controller::Mode::kWeighted, 0.25, false},
      EstopCommand{h("*"), true},
      LabelCommand{{"c", "op", ""}, 7, VictimLabel::kNegative},
      AlertCommand{{"c", "op", ""}, 3, true, "on it"},
      AlertCommand{{"c", "op", ""}, 5, false, ""},
  };
  for (const auto& c : good) EXPECT_EQ(check(c), "") << interaction_kind(c);
}

}  // namespace
}  // namespace usar::bridge
