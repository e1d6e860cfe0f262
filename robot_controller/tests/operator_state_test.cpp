// What the operator set on a robot outlives its controller process: the state's revision
// counts every change that matters (and nothing else), the YAML file reads back to the same
// state, and a fresh controller restored from it behaves as the one that died.
#include <gtest/gtest.h>

#include "robot_controller/config/behaviour_yaml.h"
#include "robot_controller/config/operator_state_yaml.h"
#include "robot_controller/core/controller.h"
#include "robot_controller/tests/toy_world.h"

namespace usar::controller {
namespace {

SimTime at(double s) { return SimTime::from_seconds(s); }

ControllerConfig config() {
  ControllerConfig c;
  c.mediator.mode = Mode::kAutonomous;
  c.map.width_m = 10.0;
  c.map.height_m = 10.0;
  return c;
}

void expect_same(const OperatorState& a, const OperatorState& b) {
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_DOUBLE_EQ(a.autonomy_weight, b.autonomy_weight);
  EXPECT_EQ(a.override_on, b.override_on);
  EXPECT_EQ(a.emergency_stopped, b.emergency_stopped);
  EXPECT_DOUBLE_EQ(a.waypoint_gain, b.waypoint_gain);
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) {
    EXPECT_DOUBLE_EQ(a.waypoints[i].x(), b.waypoints[i].x()) << i;
    EXPECT_DOUBLE_EQ(a.waypoints[i].y(), b.waypoints[i].y()) << i;
  }
  EXPECT_EQ(a.active_behaviour, b.active_behaviour);
  EXPECT_EQ(behaviour_set_to_yaml(a.active_behaviour, a.behaviours),
            behaviour_set_to_yaml(b.active_behaviour, b.behaviours));
}

// A controller the operator has worked on: weighted 0.3, override on, two waypoints with gain 2.5,
// a behaviour edited and a new one made active.
void operate(RobotController& c) {
  ASSERT_TRUE(c.mode({ModeAction::kSetMode, static_cast<int>(Mode::kWeighted), 0, false}, at(1)).accepted);
  ASSERT_TRUE(c.mode({ModeAction::kSetWeight, 0, 0.3, false}, at(1)).accepted);
  ASSERT_TRUE(c.mode({ModeAction::kSetOverride, 0, 0, true}, at(1)).accepted);
  ASSERT_TRUE(c.waypoints({WaypointAction::kSetGain, {}, 2.5}, at(2)).accepted);
  ASSERT_TRUE(c.waypoints({WaypointAction::kAdd, {Vec2(2.0, 3.0), Vec2(4.5, 1.25)}, 0}, at(2)).accepted);
  BehaviourInput add;
  add.action = BehaviourAction::kAdd;
  add.behaviour = "careful";
  ASSERT_TRUE(c.behaviour(add, at(3)).accepted);
  BehaviourInput schema;
  schema.action = BehaviourAction::kAddSchema;
  schema.behaviour = "careful";
  schema.schema = "avoid";
  schema.schema_type = "avoid_static_obstacles";
  ASSERT_TRUE(c.behaviour(schema, at(3)).accepted);
  BehaviourInput gain;
  gain.action = BehaviourAction::kSetParam;
  gain.behaviour = "careful";
  gain.schema = "avoid";
  gain.param = "gain";
  gain.value = 7.5;
  ASSERT_TRUE(c.behaviour(gain, at(3)).accepted);
  BehaviourInput sw;
  sw.action = BehaviourAction::kSwitch;
  sw.behaviour = "careful";
  ASSERT_TRUE(c.behaviour(sw, at(3)).accepted);
}

TEST(OperatorState, TheRevisionCountsAcceptedChangesOnly) {
  RobotController dut_("robot_1", config());
  std::uint64_t r = dut_.operator_revision();
  ASSERT_TRUE(dut_.mode({ModeAction::kSetMode, static_cast<int>(Mode::kWeighted), 0, false}, at(1)).accepted);
  EXPECT_EQ(dut_.operator_revision(), ++r);
  EXPECT_FALSE(dut_.mode({ModeAction::kSetWeight, 0, 1.5, false}, at(1)).accepted);
  EXPECT_EQ(dut_.operator_revision(), r) << "a refused command changes nothing";
  ASSERT_TRUE(dut_.joystick({0.5, 0.0, false}, at(1)).accepted);
  EXPECT_EQ(dut_.operator_revision(), r) << "the joystick is not part of the state that outlives a restart";
  ASSERT_TRUE(dut_.waypoints({WaypointAction::kAdd, {Vec2(2.0, 3.0)}, 0}, at(1)).accepted);
  EXPECT_EQ(dut_.operator_revision(), ++r);
  ASSERT_TRUE(dut_.emergency_stop(true, "op", "c1", at(1)).accepted);
  EXPECT_EQ(dut_.operator_revision(), ++r);
  BehaviourInput save;
  save.action = BehaviourAction::kSave;
  ASSERT_TRUE(dut_.behaviour(save, at(1)).accepted);
  EXPECT_EQ(dut_.operator_revision(), r) << "saving a behaviour set changes nothing";
}

TEST(OperatorState, AWaypointReachedIsAChange) {
  RobotController dut_("robot_1", config());
  ASSERT_TRUE(dut_.waypoints({WaypointAction::kAdd, {Vec2(1.0, 1.0), Vec2(5.0, 5.0)}, 0}, at(0)).accepted);
  const std::uint64_t r = dut_.operator_revision();
  toy::World world(10.0, 10.0);
  Perception p;
  world.perceive({1.0, 1.0, 0.0}, 1, p);  // on the first waypoint
  dut_.tick(p);
  EXPECT_EQ(dut_.waypoint_queue().size(), 1u);
  EXPECT_EQ(dut_.operator_revision(), r + 1);
  EXPECT_EQ(dut_.operator_state().waypoints.size(), 1u);
}

TEST(OperatorState, AFreshControllerRestoredFromTheFileHasTheSameState) {
  RobotController before("robot_2", config());
  operate(before);
  const OperatorState saved = before.operator_state();
  EXPECT_EQ(saved.mode, Mode::kWeighted);
  EXPECT_EQ(saved.active_behaviour, "careful");
  ASSERT_EQ(saved.waypoints.size(), 2u);

  const std::string yaml = operator_state_to_yaml("robot_2", saved);
  const ParsedOperatorState parsed = parse_operator_state(yaml, "robot_2.yaml");
  ASSERT_TRUE(parsed.ok) << parsed.error << "\n" << yaml;
  EXPECT_EQ(parsed.robot_id, "robot_2");
  expect_same(parsed.state, saved);

  RobotController after("robot_2", config());
  const std::uint64_t r = after.operator_revision();
  ASSERT_TRUE(after.restore(parsed.state, at(0)).accepted);
  EXPECT_GT(after.operator_revision(), r);
  expect_same(after.operator_state(), saved);
  EXPECT_EQ(after.current_mode(), Mode::kWeighted);
  EXPECT_TRUE(after.override_on());
  EXPECT_EQ(after.behaviours().active_name(), "careful");
  EXPECT_DOUBLE_EQ(after.waypoint_queue().gain(), 2.5);
}

TEST(OperatorState, AnEngagedEmergencyStopStaysEngagedAcrossARestart) {
  RobotController before("robot_1", config());
  ASSERT_TRUE(before.emergency_stop(true, "op", "c1", at(1)).accepted);
  RobotController after("robot_1", config());
  ASSERT_TRUE(after.restore(before.operator_state(), at(0)).accepted);
  EXPECT_TRUE(after.emergency_stopped());
  // Control: without the e-stop a restored controller is not stopped.
  RobotController free_before("robot_1", config());
  RobotController free_after("robot_1", config());
  ASSERT_TRUE(free_after.restore(free_before.operator_state(), at(0)).accepted);
  EXPECT_FALSE(free_after.emergency_stopped());
}

TEST(OperatorState, ARestoreThisConfigurationCannotHoldIsRefusedAndChangesNothing) {
  RobotController before("robot_1", config());
  operate(before);
  OperatorState bad = before.operator_state();
  bad.behaviours.erase(bad.behaviours.begin() + 1);  // the FSM's approach behaviour is required
  RobotController dut_("robot_1", config());
  const OperatorState fresh = dut_.operator_state();
  const std::uint64_t r = dut_.operator_revision();
  const CommandResult res = dut_.restore(bad, at(0));
  EXPECT_FALSE(res.accepted);
  EXPECT_NE(res.reason.find("restored behaviour set"), std::string::npos) << res.reason;
  expect_same(dut_.operator_state(), fresh);
  EXPECT_EQ(dut_.operator_revision(), r);
  OperatorState far = before.operator_state();
  far.waypoints.push_back(Vec2(50.0, 1.0));  // outside the 10 m arena
  EXPECT_FALSE(dut_.restore(far, at(0)).accepted);
  expect_same(dut_.operator_state(), fresh);
}

TEST(OperatorStateYaml, IsStrictAndSaysWhereAndWhat) {
  RobotController c("robot_1", config());
  const std::string good = operator_state_to_yaml("robot_1", c.operator_state());
  ASSERT_TRUE(parse_operator_state(good, "f.yaml").ok);
  const ParsedOperatorState odd = parse_operator_state(good + "speed: 3\n", "f.yaml");
  EXPECT_FALSE(odd.ok);
  EXPECT_NE(odd.error.find("unknown key 'speed'"), std::string::npos) << odd.error;
  const ParsedOperatorState pairs = parse_operator_state("robot: r\nmode: weighted\nautonomy_weight: 0.5\n"
                                                         "override: false\nemergency_stop: false\nwaypoint_gain: 1\n"
                                                         "waypoints_xy: [1, 2, 3]\n" +
                                                             behaviour_set_to_yaml("explore", c.behaviour_configs()),
                                                         "f.yaml");
  EXPECT_FALSE(pairs.ok);
  EXPECT_NE(pairs.error.find("waypoints_xy: 3 numbers: expected pairs x, y"), std::string::npos) << pairs.error;
  const ParsedOperatorState mode = parse_operator_state("mode: fast\n", "f.yaml");
  EXPECT_FALSE(mode.ok);
  EXPECT_NE(mode.error.find("'fast' is not allowed"), std::string::npos) << mode.error;
  EXPECT_NE(mode.error.find("robot: missing"), std::string::npos) << mode.error;
  EXPECT_FALSE(parse_operator_state("", "f.yaml").ok);
  EXPECT_FALSE(parse_operator_state("[1, 2", "f.yaml").ok);
}

}  // namespace
}  // namespace usar::controller
