#include <gtest/gtest.h>

#include <cmath>

#include "hmi_bridge/core/interaction_counter.h"
#include "hmi_bridge/core/json_commands.h"
#include "hmi_bridge/core/outbound_queue.h"
#include "hmi_bridge/core/reply_tracker.h"
#include "hmi_bridge/core/victim_registry.h"

namespace usar::bridge {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

OperatorCommand joystick(const std::string& id, const std::string& robot = "robot_1") {
  return JoystickCommand{{id, "op", robot}, 0.5, 0, false};
}

Reply verdict(const std::string& id, bool ok, const std::string& why = {}) {
  Reply r;
  r.command_id = id;
  r.operator_id = "op";
  r.accepted = ok;
  r.reason = why;
  return r;
}

TEST(ReplyTracker, EveryForwardedCommandGetsExactlyOneReply) {
  ReplyTracker t(1.0);
  const auto t0 = Clock::now();
  t.forward(joystick("a"), t0);
  t.forward(joystick("b"), t0);
  auto ra = t.complete(verdict("a", true));
  ASSERT_TRUE(ra);
  EXPECT_TRUE(ra->accepted);
  EXPECT_EQ(ra->command_kind, "joystick");
  EXPECT_EQ(ra->robot_id, "robot_1");
  EXPECT_FALSE(t.complete(verdict("a", true))) << "a second verdict is dropped";
  EXPECT_TRUE(t.expire(t0 + 500ms).empty());
  auto expired = t.expire(t0 + 1100ms);
  ASSERT_EQ(expired.size(), 1u);
  EXPECT_EQ(expired[0].command_id, "b");
  EXPECT_FALSE(expired[0].accepted);
  EXPECT_NE(expired[0].reason.find("robot_1 did not answer within 1 s"), std::string::npos) << expired[0].reason;
  EXPECT_FALSE(t.complete(verdict("b", true))) << "a late verdict is dropped";
  EXPECT_EQ(t.pending(), 0u);
}

TEST(ReplyTracker, RepeatedCommandIdsAreRefused) {
  ReplyTracker t(1.0, 3);
  EXPECT_TRUE(t.admit({"a", "op", "r"}));
  EXPECT_FALSE(t.admit({"a", "op", "r"}));
  EXPECT_TRUE(t.admit({"a", "other_op", "r"})) << "ids are per operator";
  EXPECT_TRUE(t.admit({"b", "op", "r"}));
  EXPECT_TRUE(t.admit({"c", "op", "r"}));
  EXPECT_TRUE(t.admit({"a", "op", "r"})) << "only the most recent ids are remembered";
}

TEST(ReplyTracker, GroupsAnswerOnceWhenEveryMemberAnswered) {
  ReplyTracker t(1.0);
  const auto t0 = Clock::now();
  const OperatorCommand stop = EstopCommand{{"s", "op", "*"}, true};
  t.forward_group(stop, {{"s@robot_1", "robot_1"}, {"s@robot_2", "robot_2"}}, t0);
  EXPECT_FALSE(t.complete(verdict("s@robot_1", true)));
  auto r = t.complete(verdict("s@robot_2", true));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->command_id, "s");
  EXPECT_TRUE(r->accepted);

  t.forward_group(stop, {{"s@robot_1", "robot_1"}, {"s@robot_2", "robot_2"}, {"s@robot_3", "robot_3"}}, t0);
  EXPECT_FALSE(t.complete(verdict("s@robot_1", false, "busy")));
  EXPECT_FALSE(t.complete(verdict("s@robot_2", true)));
  auto expired = t.expire(t0 + 2s);
  ASSERT_EQ(expired.size(), 1u);
  EXPECT_FALSE(expired[0].accepted);
  EXPECT_NE(expired[0].reason.find("robot_1: busy"), std::string::npos) << expired[0].reason;
  EXPECT_NE(expired[0].reason.find("robot_3: did not answer"), std::string::npos) << expired[0].reason;
}

TEST(InteractionCounter, CountsKindsPerRobotAndJoystickDeflectionsNotMessages) {
  InteractionCounter c(0.5);
  c.count("op", "robot_1", "waypoint_add");
  c.count("op", "robot_1", "waypoint_add");
  c.count("op", "robot_2", "waypoint_clear");
  const auto t0 = Clock::now();
  for (int i = 0; i < 20; ++i) c.joystick("op", "robot_1", false, t0 + i * 50ms);  // one deflection held 1 s
  c.joystick("op", "robot_1", true, t0 + 1s);
  c.joystick("op", "robot_1", false, t0 + 1100ms);  // a second push
  c.joystick("op", "robot_1", false, t0 + 3s);      // after idling: a third
  c.rejected("op");
  EXPECT_EQ(c.count_of("op", "robot_1", "waypoint_add"), 2u);
  EXPECT_EQ(c.count_of("op", "robot_1", "joystick"), 3u);
  EXPECT_EQ(c.total("op"), 6u);
  const auto snap = c.snapshot();
  ASSERT_EQ(snap.size(), 1u);
  EXPECT_EQ(snap[0].rejected, 1u);
}

// Lockstep: wall time between two messages of one held joystick says only how loaded the machine
// was, so a deflection ends at its release alone; the control above: with an idleness, it counts.
TEST(InteractionCounter, WithoutAnIdlenessOnlyAReleaseEndsADeflection) {
  InteractionCounter c(std::nullopt);
  const auto t0 = Clock::now();
  c.joystick("op", "robot_1", false, t0);
  c.joystick("op", "robot_1", false, t0 + 3s);  // a long wait (a loaded machine): the same deflection
  EXPECT_EQ(c.count_of("op", "robot_1", "joystick"), 1u);
  c.joystick("op", "robot_1", true, t0 + 4s);
  c.joystick("op", "robot_1", false, t0 + 4100ms);
  EXPECT_EQ(c.count_of("op", "robot_1", "joystick"), 2u) << "a push after the release";
}

TEST(VictimRegistry, MergesNearbySightingsAndKeepsOperatorLabelsAuthoritative) {
  VictimRegistry r(0.5);
  auto changed = r.on_candidates("robot_1", {{Vec2(5, 5), VictimLabel::kUnknown}, {Vec2(8, 8), VictimLabel::kUnknown}},
                                 SimTime::from_seconds(1));
  EXPECT_EQ(changed.size(), 2u);
  changed = r.on_candidates("robot_2", {{Vec2(5.2, 5.1), VictimLabel::kUnknown}}, SimTime::from_seconds(2));
  EXPECT_TRUE(changed.empty()) << "the same victim seen by another robot is not new";
  EXPECT_EQ(r.records().size(), 2u);
  EXPECT_EQ(r.find(1)->sightings, 2u);
  EXPECT_EQ(r.find(1)->first_seen_by, "robot_1");
  // A robot's own classification labels an unknown victim...
  changed = r.on_candidates("robot_2", {{Vec2(8, 8.1), VictimLabel::kNegative}}, SimTime::from_seconds(3));
  ASSERT_EQ(changed.size(), 1u);
  EXPECT_EQ(r.find(2)->label, VictimLabel::kNegative);
  EXPECT_EQ(r.find(2)->label_source, "robot");
  // ...an operator may correct it, and a robot never overrides the operator.
  EXPECT_FALSE(r.label(2, VictimLabel::kReal, "op", SimTime::from_seconds(4)));
  r.on_candidates("robot_1", {{Vec2(8, 8), VictimLabel::kNegative}}, SimTime::from_seconds(5));
  EXPECT_EQ(r.find(2)->label, VictimLabel::kReal);
  EXPECT_EQ(r.find(2)->labelled_by, "op");
  EXPECT_TRUE(r.label(99, VictimLabel::kReal, "op", SimTime::from_seconds(6)).has_value());
}

// The registry's revision (what a reader checks for gaps, issue 21 item 5): +1 per record that
// changes (new, labelled by a robot or an operator), never for a sighting that changes no label,
// and a restored registry continues above the newest revision it was given.
TEST(VictimRegistry, EveryChangeGetsTheNextRevisionAndARestoreContinuesTheCount) {
  VictimRegistry r(0.5);
  EXPECT_EQ(r.revision(), 0u);
  r.on_candidates("robot_1", {{Vec2(5, 5), VictimLabel::kUnknown}, {Vec2(8, 8), VictimLabel::kUnknown}},
                  SimTime::from_seconds(1));
  EXPECT_EQ(r.find(1)->revision, 1u);
  EXPECT_EQ(r.find(2)->revision, 2u);
  // The control: a sighting that only moves the mean changes no revision.
  EXPECT_TRUE(r.on_candidates("robot_2", {{Vec2(5.1, 5), VictimLabel::kUnknown}}, SimTime::from_seconds(2)).empty());
  EXPECT_EQ(r.revision(), 2u);
  EXPECT_EQ(r.find(1)->revision, 1u);
  r.on_candidates("robot_2", {{Vec2(8, 8), VictimLabel::kReal}}, SimTime::from_seconds(3));  // a robot's label
  EXPECT_EQ(r.find(2)->revision, 3u);
  EXPECT_FALSE(r.label(1, VictimLabel::kNegative, "op", SimTime::from_seconds(4)));
  EXPECT_EQ(r.find(1)->revision, 4u);
  EXPECT_TRUE(r.label(1, VictimLabel::kUnknown, "op", SimTime::from_seconds(5)).has_value());
  EXPECT_EQ(r.revision(), 4u) << "a refused label changes nothing";

  VictimRegistry restored(0.5);
  std::vector<VictimRecord> records;
  for (const auto& [id, rec] : r.records()) records.push_back(rec);
  restored.restore(records);
  EXPECT_EQ(restored.revision(), 4u);
  restored.on_candidates("robot_3", {{Vec2(15, 15), VictimLabel::kUnknown}}, SimTime::from_seconds(6));
  EXPECT_EQ(restored.find(3)->revision, 5u);
}

TEST(OutboundQueue, DropsOldestVisualisationFirstAndNeverControlMessages) {
  OutboundQueue q(3);
  auto f = [](const char* s, bool droppable) { return Frame{std::make_shared<const std::string>(s), true, droppable, {}}; };
  EXPECT_TRUE(q.push(f("viz1", true)));
  EXPECT_TRUE(q.push(f("ctl1", false)));
  EXPECT_TRUE(q.push(f("viz2", true)));
  EXPECT_TRUE(q.push(f("ctl2", false)));  // drops viz1
  EXPECT_EQ(q.dropped(), 1u);
  EXPECT_EQ(*q.pop()->data, "ctl1");
  EXPECT_TRUE(q.push(f("ctl3", false)));
  EXPECT_TRUE(q.push(f("viz3", true)));   // full of control + viz2: viz2 is dropped for it
  EXPECT_EQ(q.dropped(), 2u);
  std::vector<std::string> order;
  while (auto x = q.pop()) order.push_back(*x->data);
  EXPECT_EQ(order, (std::vector<std::string>{"ctl2", "ctl3", "viz3"}));
  OutboundQueue full(2);
  EXPECT_TRUE(full.push(f("c1", false)));
  EXPECT_TRUE(full.push(f("c2", false)));
  EXPECT_TRUE(full.push(f("v", true))) << "a droppable frame that does not fit is itself dropped";
  EXPECT_FALSE(full.push(f("c3", false))) << "a client full of control messages must be disconnected";
}

TEST(JsonCommands, ParsesTheIdlFieldsStrictly) {
  auto ok = parse_operator_json(CommandKind::kWaypoints,
                                R"({"command_id":"w1","operator_id":"op","robot_id":"robot_1","action":"WAYPOINT_ADD",
                                    "points":[{"x":1.5,"y":2}]})");
  ASSERT_TRUE(std::holds_alternative<OperatorCommand>(ok)) << std::get<JsonCommandError>(ok).reason;
  const auto& w = std::get<WaypointCommand>(std::get<OperatorCommand>(ok));
  EXPECT_EQ(w.h.robot_id, "robot_1");
  ASSERT_EQ(w.points.size(), 1u);
  EXPECT_DOUBLE_EQ(w.points[0].x(), 1.5);
  auto short_enum = parse_operator_json(CommandKind::kMode,
                                        R"({"command_id":"m","operator_id":"op","robot_id":"r","action":"set_mode","mode":"teleoperated"})");
  ASSERT_TRUE(std::holds_alternative<OperatorCommand>(short_enum));
  EXPECT_EQ(std::get<ModeCommand>(std::get<OperatorCommand>(short_enum)).mode, controller::Mode::kTeleoperated);

  const std::vector<std::pair<std::string, std::string>> bad = {
      {R"({"command_id":"w","robto_id":"x"})", "unknown field 'robto_id'"},
      {R"({"command_id":5})", "'command_id' must be a string"},
      {R"({"command_id":"w","action":"WAYPOINT_FLY"})", "'action' = \"WAYPOINT_FLY\" is not one of"},
      {R"({"points":[{"x":"a","y":1}]})", "each point must be an object"},
      {R"([1,2])", "must be a JSON object"},
      {R"({not json)", "not valid JSON"},
  };
  for (const auto& [text, reason] : bad) {
    auto r = parse_operator_json(CommandKind::kWaypoints, text);
    ASSERT_TRUE(std::holds_alternative<JsonCommandError>(r)) << text;
    EXPECT_NE(std::get<JsonCommandError>(r).reason.find(reason), std::string::npos)
        << text << " -> " << std::get<JsonCommandError>(r).reason;
  }
}

TEST(JsonCommands, TwistAndGoalPoseFromStandardPanels) {
  auto t = parse_twist_json(R"({"linear":{"x":0.25,"y":0,"z":0},"angular":{"x":0,"y":0,"z":-3.5}})",
                            {"f1", "fox", "robot_2"}, 0.5, 1.75);
  ASSERT_TRUE(std::holds_alternative<OperatorCommand>(t));
  const auto& j = std::get<JoystickCommand>(std::get<OperatorCommand>(t));
  EXPECT_EQ(j.h.robot_id, "robot_2");
  EXPECT_LE(std::hypot(j.forward, j.left), 1.0 + 1e-12);
  EXPECT_GT(j.forward, 0);
  EXPECT_LT(j.left, 0);
  EXPECT_TRUE(std::holds_alternative<JsonCommandError>(parse_twist_json(R"({"linear":{}})", {"f", "fox", "r"}, 0.5, 1.75)));
  auto g = parse_goal_pose_json(R"({"header":{},"pose":{"position":{"x":3,"y":4,"z":0}}})", {"f2", "fox", "robot_1"});
  ASSERT_TRUE(std::holds_alternative<OperatorCommand>(g));
  EXPECT_EQ(std::get<WaypointCommand>(std::get<OperatorCommand>(g)).h.robot_id, "robot_1");
  auto none = parse_goal_pose_json(R"({"pose":{"position":{"x":3,"y":4}}})", {"f3", "fox", ""});
  EXPECT_TRUE(std::holds_alternative<JsonCommandError>(none)) << "no robot selected";
  EXPECT_EQ(robot_of_topic("/robot_7/cmd_vel", "cmd_vel"), "robot_7");
  EXPECT_EQ(robot_of_topic("/cmd_vel", "cmd_vel"), "");
  EXPECT_EQ(robot_of_topic("/a b/cmd_vel", "cmd_vel"), "");
}

}  // namespace
}  // namespace usar::bridge
