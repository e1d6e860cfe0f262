// Teleoperation (thesis 4.7.1-4.7.3): the joystick, the waypoint manager and
// run-time behaviour editing.
#include <gtest/gtest.h>

#include <cmath>

#include "robot_controller/core/behaviour.h"
#include "robot_controller/core/schema_types.h"
#include "robot_controller/core/teleop/joystick.h"
#include "robot_controller/core/teleop/waypoint_manager.h"

namespace usar::controller {
namespace {

SimTime at(double s) { return SimTime::from_seconds(s); }

TEST(Joystick, VectorIsGainTimesTheStickEq48And49) {
  TeleopConfig c;  // gain 30, timeout 0.5 s
  Joystick j(c);
  ASSERT_TRUE(j.set({0.6, 0.3, false}, at(1)).accepted);
  const ActionVector v = j.vector(at(1.2));
  EXPECT_NEAR(v.magnitude(), 30.0 * std::hypot(0.6, 0.3), 1e-9);  // speed = sqrt(x^2 + y^2), eq. 4.8
  EXPECT_NEAR(v.orientation(), std::atan2(0.3, 0.6), 1e-9);       // angle from straight ahead, eq. 4.9
  EXPECT_TRUE(j.active(at(1.2)));
  EXPECT_FALSE(j.reverse(at(1.2)));
  ASSERT_TRUE(j.set({-0.5, 0.2, false}, at(2)).accepted);
  EXPECT_TRUE(j.reverse(at(2)));
  EXPECT_GT(std::abs(j.vector(at(2)).orientation()), kPi / 2);
}

TEST(Joystick, StaleInputCountsAsReleasedAndReleaseIsZeroNeverTheLastValue) {
  TeleopConfig c;
  Joystick j(c);
  EXPECT_TRUE(j.vector(at(0)).is_zero());  // never touched
  j.set({1.0, 0.0, false}, at(1));
  EXPECT_FALSE(j.vector(at(1.5)).is_zero());
  EXPECT_TRUE(j.vector(at(1.51)).is_zero());  // older than 0.5 s: released
  EXPECT_FALSE(j.active(at(1.51)));
  EXPECT_TRUE(j.stale(at(1.51)));
  j.set({1.0, 0.0, false}, at(2));
  j.set({0.7, 0.7, true}, at(2.1));  // released: zero, whatever the stick position says
  EXPECT_TRUE(j.vector(at(2.1)).is_zero());
  EXPECT_FALSE(j.active(at(2.1)));
}

TEST(Joystick, RefusesNonFiniteAndOutOfRangeDeflectionsAndKeepsTheOldValue) {
  TeleopConfig c;
  Joystick j(c);
  j.set({0.5, 0.0, false}, at(1));
  for (const JoystickInput& bad : {JoystickInput{std::nan(""), 0.0, false}, JoystickInput{0.0, INFINITY, false},
                                   JoystickInput{0.9, 0.9, false}, JoystickInput{-1.5, 0.0, false}}) {
    const CommandResult r = j.set(bad, at(1.1));
    EXPECT_FALSE(r.accepted);
    EXPECT_FALSE(r.reason.empty());
  }
  EXPECT_NE(j.set({0.9, 0.9, false}, at(1.1)).reason.find("out of range (allowed: 0 .. 1)"), std::string::npos);
  EXPECT_NEAR(j.vector(at(1.2)).magnitude(), 15.0, 1e-9);  // still the accepted 0.5
}

TEST(WaypointManager, FifoQueueNextWithinTwelveCentimetres) {
  TeleopConfig c;  // reached 0.12 m, gain 30, slow radius 0.5 m
  WaypointManager w(c);
  ASSERT_TRUE(w.add({{1.0, 0.0}, {1.0, 1.0}}, std::nullopt).accepted);
  ASSERT_TRUE(w.add({{0.0, 1.0}}, std::nullopt).accepted);
  EXPECT_EQ(w.size(), 3u);
  EXPECT_EQ(w.at(0), Vec2(1.0, 0.0));
  EXPECT_EQ(w.update({0.87, 0.0}), 0);  // 13 cm: not yet
  EXPECT_EQ(w.update({0.89, 0.0}), 1);  // 11 cm: next
  EXPECT_EQ(w.at(0), Vec2(1.0, 1.0));
  EXPECT_EQ(w.update({1.0, 0.95}), 1);
  EXPECT_EQ(w.at(0), Vec2(0.0, 1.0));
  EXPECT_EQ(w.reached(), 2u);
  w.clear();
  EXPECT_TRUE(w.empty());
  EXPECT_TRUE(w.vector({0, 0, 0}).is_zero());
}

TEST(WaypointManager, VectorPointsAtTheNextWaypointWithItsOwnGain) {
  TeleopConfig c;
  WaypointManager w(c);
  w.add({{0.0, 4.0}}, std::nullopt);
  const ActionVector v = w.vector({0.0, 0.0, 0.0});
  EXPECT_NEAR(v.magnitude(), 30.0, 1e-9);
  EXPECT_NEAR(v.orientation(), kPi / 2, 1e-9);  // to the left of a robot facing +x
  ASSERT_TRUE(w.set_gain(60.0).accepted);
  EXPECT_NEAR(w.vector({0.0, 0.0, 0.0}).magnitude(), 60.0, 1e-9);
  EXPECT_NEAR(w.vector({0.0, 3.75, 0.0}).magnitude(), 60.0 * 0.25 / 0.5, 1e-9);  // slows within 0.5 m
  EXPECT_FALSE(w.set_gain(-1).accepted);
  EXPECT_FALSE(w.set_gain(std::nan("")).accepted);
  EXPECT_EQ(w.gain(), 60.0);
}

TEST(WaypointManager, RefusesBadPointsWholeAndOverflow) {
  TeleopConfig c;
  c.max_waypoints = 3;
  WaypointManager w(c);
  const auto arena = std::make_pair(Vec2(0, 0), Vec2(20, 20));
  CommandResult r = w.add({{1, 1}, {25, 3}}, arena);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("waypoint 2 (25, 3) is outside the arena [0, 20] x [0, 20] m"), std::string::npos) << r.reason;
  EXPECT_TRUE(w.empty());  // all or none
  EXPECT_FALSE(w.add({{1, std::nan("")}}, arena).accepted);
  EXPECT_FALSE(w.add({}, arena).accepted);
  EXPECT_TRUE(w.add({{1, 1}, {2, 2}}, arena).accepted);
  r = w.add({{3, 3}, {4, 4}}, arena);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("at most 3"), std::string::npos);
  EXPECT_EQ(w.size(), 2u);
  // The ring wraps without losing order.
  w.update({1, 1});
  EXPECT_TRUE(w.add({{3, 3}, {4, 4}}, arena).accepted);
  EXPECT_EQ(w.at(0), Vec2(2, 2));
  EXPECT_EQ(w.at(2), Vec2(4, 4));
}

// ---- behaviour editing ----

BehaviourSet make_set() { return BehaviourSet(builtin_behaviours(), "explore", 1, {"approach"}); }

TEST(BehaviourSet, SwitchAddRemoveBehavioursWithReasons) {
  BehaviourSet s = make_set();
  const auto rev = s.revision();
  EXPECT_EQ(s.active_name(), "explore");
  EditResult r = s.switch_to("wander");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "no behaviour 'wander' (defined: explore, approach)");
  EXPECT_EQ(s.revision(), rev);  // refused: nothing changed
  BehaviourConfig wander;
  wander.name = "wander";
  wander.schemas.push_back(default_schema("ahead", "move_ahead"));
  ASSERT_TRUE(s.add_behaviour(wander).ok);
  EXPECT_FALSE(s.add_behaviour(wander).ok);  // twice
  ASSERT_TRUE(s.switch_to("wander").ok);
  EXPECT_EQ(s.active_name(), "wander");
  r = s.remove_behaviour("wander");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("is active"), std::string::npos);
  r = s.remove_behaviour("approach");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("required"), std::string::npos);
  EXPECT_TRUE(s.remove_behaviour("explore").ok);
  EXPECT_EQ(s.active_name(), "wander");
  EXPECT_EQ(s.names(), (std::vector<std::string>{"approach", "wander"}));
  EXPECT_EQ(s.revision(), rev + 3);  // add, switch, remove
}

TEST(BehaviourSet, AddRemoveSchemasAndSetAnyGainOrParameter) {
  BehaviourSet s = make_set();
  ASSERT_TRUE(s.add_schema("explore", "ahead2", "move_ahead").ok);
  EXPECT_EQ(s.find("explore")->size(), 5);
  EditResult r = s.add_schema("explore", "x", "teleport");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("unknown schema type 'teleport' (allowed: move_ahead, noise, move_to_goal, avoid_static_obstacles)"),
            std::string::npos);
  EXPECT_FALSE(s.add_schema("explore", "ahead2", "move_ahead").ok);  // name taken
  EXPECT_FALSE(s.add_schema("explore", "bad name!", "move_ahead").ok);
  ASSERT_TRUE(s.remove_schema("explore", "ahead2").ok);
  EXPECT_FALSE(s.remove_schema("explore", "ahead2").ok);
  ASSERT_TRUE(s.set_param("explore", "avoid_static_obstacles", "gain", 1.5).ok);
  ASSERT_TRUE(s.set_param("explore", "avoid_static_obstacles", "influence", 0.9).ok);
  r = s.set_param("explore", "avoid_static_obstacles", "influence", -2.0);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("influence = -2 is out of range (allowed: 0.05 .. 20 m)"), std::string::npos) << r.reason;
  EXPECT_FALSE(s.set_param("explore", "avoid_static_obstacles", "gain", std::nan("")).ok);
  r = s.set_param("explore", "avoid_static_obstacles", "speed", 1.0);
  EXPECT_NE(r.reason.find("allowed: gain, influence, safety_margin, exponent"), std::string::npos) << r.reason;
  EXPECT_FALSE(s.set_param("explore", "noise", "persistence", 2.5).ok);  // whole cycles only
  const auto cfg = s.find("explore")->config();
  for (const auto& sc : cfg.schemas)
    if (sc.type == "avoid_static_obstacles") {
      EXPECT_EQ(sc.gain, 1.5);
      EXPECT_EQ(sc.params.get_or("influence", 0), 0.9);
    }
}

TEST(BehaviourSet, EditedParametersTakeEffectImmediately) {
  BehaviourSet s = make_set();
  Perception p;
  p.laser.angle_min = -kPi / 2;
  p.laser.angle_increment = kPi / 360;
  p.laser.range_max = 8;
  p.laser.ranges.assign(361, std::numeric_limits<float>::infinity());
  p.laser.ranges[180] = 1.0f;  // 1 m ahead
  ObstaclesSchema o;
  o.update(p.laser);
  std::vector<SchemaOutput> out(kMaxSchemasPerBehaviour);
  SchemaContext ctx{p, o, std::nullopt};
  s.find("explore")->evaluate(ctx, out);
  EXPECT_GT(out[2].vector.magnitude(), 0.0);  // inside 1.28 m
  s.set_param("explore", "avoid_static_obstacles", "influence", 0.9);
  s.find("explore")->evaluate(ctx, out);
  EXPECT_EQ(out[2].vector.magnitude(), 0.0);  // now outside the influence
  s.set_param("explore", "move_ahead", "gain", 12.0);
  s.find("explore")->evaluate(ctx, out);
  EXPECT_NEAR(out[1].vector.magnitude(), 12.0, 1e-9);
}

TEST(BehaviourSet, ReplaceIsCheckedWhole) {
  BehaviourSet s = make_set();
  std::vector<BehaviourConfig> only_explore{thesis_explore_behaviour()};
  EditResult r = s.replace(only_explore, "explore");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("'approach' is required"), std::string::npos);
  auto set = builtin_behaviours();
  EXPECT_FALSE(s.replace(set, "nope").ok);
  set[0].schemas[0].gain = -3;
  EXPECT_FALSE(s.replace(set, "explore").ok);
  set[0].schemas[0].gain = 3;
  ASSERT_TRUE(s.replace(set, "approach").ok);
  EXPECT_EQ(s.active_name(), "approach");
  EXPECT_EQ(s.find("explore")->config().schemas[0].gain, 3);
  EXPECT_THROW(BehaviourSet(only_explore, "explore", 1, {"approach"}), std::invalid_argument);
}

}  // namespace
}  // namespace usar::controller
