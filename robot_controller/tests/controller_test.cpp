// RobotController: one tick end to end, operator commands with their
// verdicts, fail-safe stops, and what each mode does with the operator's input.
#include <gtest/gtest.h>

#include <cmath>

#include "robot_controller/core/controller.h"
#include "robot_controller/tests/toy_world.h"

namespace usar::controller {
namespace {

SimTime at(double s) { return SimTime::from_seconds(s); }

ControllerConfig cfg(Mode mode = Mode::kWeighted) {
  ControllerConfig c;
  c.mediator.mode = mode;
  c.map.width_m = 10.0;
  c.map.height_m = 10.0;
  return c;
}

class ControllerTest : public ::testing::Test {
 protected:
  void SetUp() override { world_.add_box({7.0, 4.0, 7.5, 4.5}); }
  const TickOutput& tick(RobotController& c, Pose2D pose, Tick k) {
    world_.perceive(pose, k, p_);
    return c.tick(p_);
  }
  toy::World world_{10.0, 10.0};
  Perception p_;
};

TEST_F(ControllerTest, ATickFillsEverythingTheStatusReports) {
  RobotController c("robot_1", cfg(Mode::kAutonomous));
  const TickOutput& out = tick(c, {5, 5, 0}, 1);
  EXPECT_TRUE(out.stop_reason.empty());
  EXPECT_EQ(out.behaviour, "explore");
  EXPECT_EQ(out.fsm_state, FsmState::kExplore);
  EXPECT_EQ(out.schema_count, 4);
  EXPECT_EQ(out.schemas[1].type, "move_ahead");
  EXPECT_EQ(out.goal.kind, GoalKind::kFrontier);
  EXPECT_GT(out.command.linear, 0.0);
  EXPECT_EQ(out.tick, 1u);
  ASSERT_NE(c.map(), nullptr);
  EXPECT_FALSE(c.map()->changes().empty());  // the box's and walls' returns went into the map
  EXPECT_GT(c.search_map()->searched_cells(), 10u);
  EXPECT_LT(c.operator_input_age(at(0.1)), 0.0);  // no operator input yet
}

TEST_F(ControllerTest, TheMapWaitsForTheArenaWhenNoExtentIsConfigured) {
  ControllerConfig c0 = cfg();
  c0.map.width_m = c0.map.height_m = 0.0;
  RobotController c("robot_1", c0);
  EXPECT_EQ(c.map(), nullptr);
  tick(c, {5, 5, 0}, 1);  // still drives (no frontier goals yet)
  c.set_arena(10.0, 10.0);
  ASSERT_NE(c.map(), nullptr);
  EXPECT_NEAR(c.map()->geometry().origin_x, -0.5, 1e-12);  // the margin around the announced arena
  EXPECT_EQ(c.map()->geometry().width, 550);
  tick(c, {5, 5, 0}, 2);
  EXPECT_EQ(c.last().goal.kind, GoalKind::kFrontier);
}

TEST_F(ControllerTest, InvalidOdometryStopsWithAReason) {
  RobotController c("robot_1", cfg());
  world_.perceive({5, 5, 0}, 1, p_);
  p_.pose.x = std::nan("");
  const TickOutput& out = c.tick(p_);
  EXPECT_EQ(out.command.linear, 0.0);
  EXPECT_EQ(out.command.angular, 0.0);
  EXPECT_NE(out.stop_reason.find("invalid odometry"), std::string::npos);
}

TEST_F(ControllerTest, AnUnusableLaserStopsWithAReason) {
  RobotController c("robot_1", cfg());
  world_.perceive({5, 5, 0}, 1, p_);
  for (auto& r : p_.laser.ranges) r = std::nanf("");
  const TickOutput& out = c.tick(p_);
  EXPECT_EQ(out.command.linear, 0.0);
  EXPECT_NE(out.stop_reason.find("laser unusable: 361 of 361 beams invalid"), std::string::npos) << out.stop_reason;
  // A few bad beams are skipped, not fatal.
  world_.perceive({5, 5, 0}, 2, p_);
  p_.laser.ranges[3] = std::nanf("");
  EXPECT_TRUE(c.tick(p_).stop_reason.empty());
  EXPECT_EQ(c.last().invalid_beams, 1);
}

TEST_F(ControllerTest, EmergencyStopWinsOverEveryModeAndOverride) {
  RobotController c("robot_1", cfg(Mode::kTeleoperated));
  c.mode({ModeAction::kSetOverride, 0, 0.0, true}, at(0));
  ASSERT_TRUE(c.joystick({1.0, 0.0, false}, at(0.1)).accepted);
  EXPECT_GT(tick(c, {5, 5, 0}, 1).command.linear, 0.0);
  ASSERT_TRUE(c.emergency_stop(true, "alice", "c1", at(0.1)).accepted);
  for (int mode = 0; mode <= 4; ++mode) {
    c.mode({ModeAction::kSetMode, mode, 0.0, false}, at(0.1));
    c.joystick({1.0, 0.0, false}, at(0.15));
    const TickOutput& out = tick(c, {5, 5, 0}, 2 + static_cast<Tick>(mode));
    EXPECT_EQ(out.command.linear, 0.0) << mode;
    EXPECT_EQ(out.command.angular, 0.0) << mode;
    EXPECT_NE(out.stop_reason.find("emergency stop engaged by operator 'alice' (command 'c1')"), std::string::npos);
  }
  EXPECT_TRUE(c.emergency_stopped());
  ASSERT_TRUE(c.emergency_stop(false, "alice", "c2", at(1)).accepted);
  c.mode({ModeAction::kSetMode, static_cast<int>(Mode::kTeleoperated), 0.0, false}, at(1));
  c.joystick({1.0, 0.0, false}, at(1));
  const TickOutput& out = tick(c, {5, 5, 0}, 10);
  EXPECT_TRUE(out.stop_reason.empty());
  EXPECT_GT(out.command.linear, 0.0);
  EXPECT_EQ(c.emergency_stop(false, "bob", "c3", at(2)).detail, "the emergency stop was not engaged");
}

TEST_F(ControllerTest, TeleoperatedObeysTheJoystickAndTheRobotDoesNotMoveOnItsOwn) {
  RobotController c("robot_1", cfg(Mode::kTeleoperated));
  const TickOutput& idle = tick(c, {5, 5, 0}, 1);
  EXPECT_EQ(idle.command.linear, 0.0);
  EXPECT_EQ(idle.command.angular, 0.0);
  EXPECT_FALSE(idle.autonomy.is_zero());  // the autonomy still runs, for the status
  c.joystick({0.5, 0.0, false}, at(0.1));
  EXPECT_NEAR(tick(c, {5, 5, 0}, 2).command.linear, 0.25, 1e-9);  // 0.5 * 30 = 15 of 30: half speed
  // Pulled back: it drives backwards, the thesis's "below the horizontal line".
  c.joystick({-0.5, 0.0, false}, at(0.2));
  const TickOutput& back = tick(c, {5, 5, 0}, 3);
  EXPECT_TRUE(back.reverse);
  EXPECT_LT(back.command.linear, 0.0);
  // Stale: released, zero (never the last value).
  const TickOutput& stale = tick(c, {5, 5, 0}, 9);  // 0.9 s > 0.5 s after the last input
  EXPECT_EQ(stale.command.linear, 0.0);
  EXPECT_EQ(stale.command.angular, 0.0);
}

TEST_F(ControllerTest, CommandVerdictsAreExplicit) {
  RobotController c("robot_1", cfg(Mode::kWeighted));
  struct Case {
    const char* what;
    CommandResult result;
    const char* reason;  // substring; nullptr = accepted
  };
  BehaviourInput sw;
  sw.action = BehaviourAction::kSwitch;
  sw.behaviour = "nope";
  BehaviourInput gain;
  gain.action = BehaviourAction::kSetParam;
  gain.behaviour = "explore";
  gain.schema = "noise";
  gain.param = "gain";
  gain.value = 4.0;
  BehaviourInput bad_gain = gain;
  bad_gain.value = std::nan("");
  BehaviourInput load;
  load.action = BehaviourAction::kLoad;
  WaypointInput far;
  far.points = {{12.0, 3.0}};
  WaypointInput set_gain;
  set_gain.action = WaypointAction::kSetGain;
  set_gain.gain = 1e9;
  const std::vector<Case> cases = {
      {"joystick NaN", c.joystick({std::nan(""), 0, false}, at(0)), "not a finite number"},
      {"joystick too far", c.joystick({1.0, 1.0, false}, at(0)), "out of range"},
      {"joystick", c.joystick({0.3, 0.1, false}, at(0)), nullptr},
      {"mode 9", c.mode({ModeAction::kSetMode, 9, 0, false}, at(0)), "mode 9 is not one of"},
      {"weight 1.5", c.mode({ModeAction::kSetWeight, 0, 1.5, false}, at(0)), "out of range (allowed: 0 .. 1)"},
      {"weight inf", c.mode({ModeAction::kSetWeight, 0, INFINITY, false}, at(0)), "out of range"},
      {"weight 0.7", c.mode({ModeAction::kSetWeight, 0, 0.7, false}, at(0)), nullptr},
      {"waypoint outside", c.waypoints(far, at(0)), "outside the arena [0, 10] x [0, 10] m"},
      {"waypoint gain", c.waypoints(set_gain, at(0)), "out of range (allowed: 0 .. 1000)"},
      {"switch unknown", c.behaviour(sw, at(0)), "no behaviour 'nope' (defined: explore, approach)"},
      {"gain NaN", c.behaviour(bad_gain, at(0)), "not a finite number"},
      {"gain", c.behaviour(gain, at(0)), nullptr},
      {"load without document", c.behaviour(load, at(0)), "needs a document"},
  };
  for (const auto& k : cases) {
    if (k.reason == nullptr) {
      EXPECT_TRUE(k.result.accepted) << k.what << ": " << k.result.reason;
      EXPECT_TRUE(k.result.reason.empty()) << k.what;
    } else {
      EXPECT_FALSE(k.result.accepted) << k.what;
      EXPECT_NE(k.result.reason.find(k.reason), std::string::npos) << k.what << ": " << k.result.reason;
    }
  }
  EXPECT_EQ(c.autonomy_weight(), 0.7);
  EXPECT_EQ(c.current_mode(), Mode::kWeighted);
  EXPECT_TRUE(c.waypoint_queue().empty());
}

TEST_F(ControllerTest, FullyAutonomousRefusesBehaviourEditsAndSaysWhichModesAllowThem) {
  RobotController c("robot_1", cfg(Mode::kAutonomous));
  BehaviourInput gain;
  gain.action = BehaviourAction::kSetParam;
  gain.behaviour = "explore";
  gain.schema = "noise";
  gain.param = "gain";
  gain.value = 4.0;
  const CommandResult r = c.behaviour(gain, at(0));
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("mode autonomous runs its behaviours unchanged"), std::string::npos) << r.reason;
  BehaviourInput save;
  save.action = BehaviourAction::kSave;
  EXPECT_TRUE(c.behaviour(save, at(0)).accepted);  // reading is always fine
  // Accepted joystick input in a mode that does not execute it says so.
  const CommandResult j = c.joystick({0.5, 0.0, false}, at(0));
  EXPECT_TRUE(j.accepted);
  EXPECT_NE(j.detail.find("does not execute joystick input"), std::string::npos);
}

TEST_F(ControllerTest, BehaviourSwitchingSuspendsTheFsmAndRunsTheChosenBehaviour) {
  world_.add_victim({{8.0, 5.0}, true, 1});
  RobotController c("robot_1", cfg(Mode::kAutonomous));
  tick(c, {5, 5, 0}, 1);
  EXPECT_EQ(tick(c, {5, 5, 0}, 2).fsm_state, FsmState::kApproach);  // the victim ahead is an object of interest
  c.mode({ModeAction::kSetMode, static_cast<int>(Mode::kBehaviourSwitching), 0, false}, at(0.2));
  BehaviourInput sw;
  sw.action = BehaviourAction::kSwitch;
  sw.behaviour = "approach";
  ASSERT_TRUE(c.behaviour(sw, at(0.2)).accepted);
  const TickOutput& out = tick(c, {5, 5, 0}, 3);
  EXPECT_TRUE(out.fsm_suspended);
  EXPECT_EQ(out.fsm_state, FsmState::kExplore);  // reset, not approaching on its own
  EXPECT_EQ(out.behaviour, "approach");          // but running what the operator chose
  EXPECT_EQ(out.goal.kind, GoalKind::kFrontier);
}

TEST_F(ControllerTest, WeightedModeBlendsAndWaypointsGuideTheAutonomy) {
  RobotController c("robot_1", cfg(Mode::kWeighted));
  WaypointInput add;
  add.points = {{5.0, 8.0}};
  ASSERT_TRUE(c.waypoints(add, at(0)).accepted);
  const TickOutput& out = tick(c, {5, 5, 0}, 1);
  EXPECT_EQ(out.goal.kind, GoalKind::kWaypoint);
  EXPECT_FALSE(out.waypoint.is_zero());
  EXPECT_GT(out.blended.orientation(), 0.2);  // pulled left, towards the waypoint
  EXPECT_NEAR(c.operator_input_age(at(0.1)), 0.1, 1e-9);
}

TEST_F(ControllerTest, TheSameSeedAndInputsGiveTheSameCommands) {
  RobotController a("robot_1", cfg(Mode::kAutonomous)), b("robot_1", cfg(Mode::kAutonomous)),
      other("robot_2", cfg(Mode::kAutonomous));
  bool differs = false;
  for (Tick k = 1; k < 200; ++k) {
    const Pose2D pose{3.0 + 0.01 * static_cast<double>(k), 5.0, 0.01 * static_cast<double>(k)};
    const Velocity va = tick(a, pose, k).command;
    const Velocity vb = tick(b, pose, k).command;
    EXPECT_EQ(va.linear, vb.linear);
    EXPECT_EQ(va.angular, vb.angular);
    differs = differs || tick(other, pose, k).command.angular != va.angular;  // another robot draws other noise
  }
  EXPECT_TRUE(differs);
}

TEST(ControllerConstruction, RefusesAnUnknownActiveBehaviour) {
  ControllerConfig c;
  c.active_behaviour = "wander";
  EXPECT_THROW(RobotController("robot_1", c), std::invalid_argument);
}

// The robot's maps are sparse: in a 200 m arena, after a minute of exploring a
// corner, the occupancy grid holds the tiles it has seen (not 10,050^2 cells of
// 4 bytes, 404 MB) and the searched map a few tiles (not 804^2 bytes).
TEST(RobotController, MapsHoldWhatTheRobotHasSeenNotTheArena) {
  toy::World w(10.0, 8.0);
  w.add_box({3.0, 2.0, 3.5, 2.5});
  w.add_box({6.0, 5.0, 6.5, 5.5});
  ControllerConfig cfg;
  cfg.map.origin_x_m = -0.5;
  cfg.map.origin_y_m = -0.5;
  cfg.map.width_m = 201.0;
  cfg.map.height_m = 201.0;
  RobotController c("robot_1", cfg);
  toy::Plant plant;
  plant.pose = {5.0, 3.0, 0.4};
  Perception p;
  for (Tick k = 0; k < 600; ++k) {
    w.perceive(plant.pose, k, p);
    plant.step(c.tick(p).command, 0.1);
  }
  const GridGeometry& g = c.map()->geometry();
  ASSERT_EQ(g.cells(), 10050u * 10050u);
  EXPECT_GT(c.map()->count_at_least(20), 100u) << "the robot mapped its walls";
  EXPECT_GT(c.search_map()->searched_cells(), 100u) << "and searched";
  EXPECT_LT(c.map()->cell_bytes(), 3000000u) << c.map()->tile_count() << " tiles";  // a 10 x 8 m world: ~48 tiles
  EXPECT_LE(c.search_map()->tile_count(), 4u);  // 64 x 64 search cells of 25 cm: 16 m a side
}

}  // namespace
}  // namespace usar::controller
