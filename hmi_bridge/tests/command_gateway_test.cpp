#include <gtest/gtest.h>

#include <chrono>
#include <map>

#include "hmi_bridge/core/command_gateway.h"

namespace usar::bridge {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

std::vector<ReplyAction> replies(const GatewayActions& a) {
  std::vector<ReplyAction> out;
  for (const auto& x : a)
    if (const auto* r = std::get_if<ReplyAction>(&x)) out.push_back(*r);
  return out;
}

std::vector<ForwardAction> forwards(const GatewayActions& a) {
  std::vector<ForwardAction> out;
  for (const auto& x : a)
    if (const auto* f = std::get_if<ForwardAction>(&x)) out.push_back(*f);
  return out;
}

Reply verdict(const std::string& id, bool ok, const std::string& robot = "robot_1", const std::string& why = {}) {
  Reply r;
  r.command_id = id;
  r.operator_id = "op";
  r.robot_id = robot;
  r.accepted = ok;
  r.reason = why;
  return r;
}

class CommandGatewayTest : public ::testing::Test {
 protected:
  CommandGatewayTest() : dut_(options(false)), registry_(0.5) {
    RobotKnowledge r1;
    r1.robot_id = "robot_1";
    r1.behaviours = {{"explore", {}}};
    knowledge_.set_behaviours(r1);
    knowledge_.robot_seen("robot_2");
    knowledge_.set_arena(20, 20);
    knowledge_.set_alert({7, "robot_1", true, false, ""});
    registry_.on_candidates("robot_1", {{Vec2(5, 5), VictimLabel::kUnknown}}, SimTime::from_seconds(1));
    knowledge_.set_victim({1, VictimLabel::kUnknown});
  }
  static CommandGateway::Options options(bool lockstep) {
    CommandGateway::Options o;
    o.reply_timeout_s = 1.0;
    o.lockstep = lockstep;
    return o;
  }
  GatewayActions handle(const OperatorCommand& c, std::uint64_t client = 0) {
    return dut_.handle(c, client, knowledge_, registry_, SimTime::from_seconds(3), t0_);
  }
  CommandGateway dut_;
  FleetKnowledge knowledge_;
  VictimRegistry registry_;
  Clock::time_point t0_ = Clock::now();
};

TEST_F(CommandGatewayTest, SelectRepliesAtOnceAndNamesTheControlledRobot) {
  const auto a = handle(SelectCommand{{"s1", "op", "robot_2"}});
  ASSERT_EQ(a.size(), 1u);
  const auto r = replies(a);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].reply.accepted);
  EXPECT_EQ(r[0].reply.detail, "controlling robot_2");
  EXPECT_EQ(dut_.controlled_robot(), "robot_2");
  EXPECT_EQ(dut_.selected_by("op"), "robot_2");
  EXPECT_EQ(dut_.selected_by("someone_else"), "robot_2") << "falls back to the controlled robot";
  EXPECT_EQ(dut_.counter().total("op"), 1u);
}

TEST_F(CommandGatewayTest, EachRobotCommandGoesToItsRouteAndWaitsForTheVerdict) {
  const std::map<Route, OperatorCommand> cases{
      {Route::kJoystick, JoystickCommand{{"j", "op", "robot_1"}, 0.5, 0, false}},
      {Route::kWaypoints, WaypointCommand{{"w", "op", "robot_1"}, WaypointAction::kAdd, {Vec2(1, 1)}, 0}},
      {Route::kBehaviour, BehaviourCommand{{"b", "op", "robot_1"}, BehaviourAction::kSwitch, "explore", "", "", "", 0, ""}},
      {Route::kMode, ModeCommand{{"m", "op", "robot_1"}, ModeAction::kSetWeight, controller::Mode::kWeighted, 0.5, false}},
      {Route::kEstop, EstopCommand{{"e", "op", "robot_1"}, true}},
      {Route::kIntervention, AlertCommand{{"a", "op", "robot_1"}, 7, true, ""}},
  };
  for (const auto& [route, c] : cases) {
    const auto a = handle(c);
    const auto f = forwards(a);
    ASSERT_EQ(a.size(), 1u) << header(c).command_id;
    ASSERT_EQ(f.size(), 1u) << header(c).command_id;
    EXPECT_EQ(f[0].route, route);
    EXPECT_EQ(header(f[0].command).command_id, header(c).command_id);
    EXPECT_TRUE(replies(a).empty()) << "the reply waits for the verdict";
  }
  EXPECT_EQ(dut_.pending(), cases.size());
  const auto done = dut_.verdict(verdict("j", true), t0_);
  ASSERT_EQ(replies(done).size(), 1u);
  EXPECT_TRUE(replies(done)[0].reply.accepted);
  EXPECT_EQ(replies(done)[0].reply.command_kind, "joystick");
  EXPECT_TRUE(dut_.verdict(verdict("j", true), t0_).empty()) << "a second verdict is dropped";
  const auto refused = dut_.verdict(verdict("w", false, "robot_1", "no path"), t0_);
  ASSERT_EQ(replies(refused).size(), 1u);
  EXPECT_FALSE(replies(refused)[0].reply.accepted);
  EXPECT_EQ(dut_.counter().total("op"), 1u) << "only the accepted one counts";
}

TEST_F(CommandGatewayTest, EveryRejectionReasonRepliesAtOnceAndForwardsNothing) {
  const std::vector<OperatorCommand> bad{
      JoystickCommand{{"j", "op", "robot_9"}, 0.5, 0, false},                        // unknown robot
      JoystickCommand{{"j2", "op", "robot_1"}, 5.0, 0, false},                       // out of range
      WaypointCommand{{"w", "op", "robot_1"}, WaypointAction::kAdd, {Vec2(500, 1)}, 0},  // outside the arena
      ModeCommand{{"m", "op", "robot_1"}, ModeAction::kSetWeight, controller::Mode::kWeighted, 2.0, false},
      LabelCommand{{"l", "op", "robot_1"}, 1, VictimLabel::kUnknown},                // no label
      LabelCommand{{"l2", "op", "robot_1"}, 42, VictimLabel::kReal},                 // no such victim
      AlertCommand{{"a", "op", "robot_1"}, 99, true, ""},                            // no such alert
  };
  for (const auto& c : bad) {
    const auto a = handle(c, 5);
    const auto r = replies(a);
    ASSERT_EQ(a.size(), 1u) << header(c).command_id;
    ASSERT_EQ(r.size(), 1u);
    EXPECT_FALSE(r[0].reply.accepted);
    EXPECT_FALSE(r[0].reply.reason.empty());
    EXPECT_EQ(r[0].ws_client, 5u) << "the refusal goes back to the client that sent it";
  }
  EXPECT_EQ(dut_.pending(), 0u);
  EXPECT_EQ(dut_.counter().snapshot().at(0).rejected, bad.size());
}

TEST_F(CommandGatewayTest, RepeatedIdsAreRefused) {
  handle(SelectCommand{{"x", "op", "robot_1"}});
  const auto r = replies(handle(SelectCommand{{"x", "op", "robot_2"}}));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_FALSE(r[0].reply.accepted);
  EXPECT_NE(r[0].reply.reason.find("duplicate command id 'x'"), std::string::npos) << r[0].reply.reason;
  EXPECT_EQ(dut_.controlled_robot(), "robot_1");
}

TEST_F(CommandGatewayTest, EstopForEveryRobotFansOutAndRepliesOnceWhenAllAnswered) {
  const auto f = forwards(handle(EstopCommand{{"e", "op", "*"}, true}, 3));
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].route, Route::kEstop);
  EXPECT_EQ(header(f[0].command).command_id, "e@robot_1");
  EXPECT_EQ(header(f[0].command).robot_id, "robot_1");
  EXPECT_EQ(header(f[1].command).command_id, "e@robot_2");
  EXPECT_TRUE(dut_.verdict(verdict("e@robot_1", true), t0_).empty());
  const auto r = replies(dut_.verdict(verdict("e@robot_2", true, "robot_2"), t0_));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].reply.accepted);
  EXPECT_EQ(r[0].reply.command_id, "e");
  EXPECT_EQ(r[0].ws_client, 3u) << "the verdict's reply reaches the client the command came from";
}

TEST_F(CommandGatewayTest, LabelsChangeTheRegistryAndPublishTheRecordBeforeTheReply) {
  const auto a = handle(LabelCommand{{"l", "op", "robot_1"}, 1, VictimLabel::kReal});
  ASSERT_EQ(a.size(), 2u);
  ASSERT_TRUE(std::holds_alternative<PublishVictimAction>(a[0]));
  EXPECT_EQ(std::get<PublishVictimAction>(a[0]).victim_id, 1u);
  ASSERT_TRUE(std::holds_alternative<ReplyAction>(a[1]));
  EXPECT_TRUE(std::get<ReplyAction>(a[1]).reply.accepted);
  EXPECT_FALSE(std::get<ReplyAction>(a[1]).publish_counts);
  EXPECT_EQ(registry_.find(1)->label, VictimLabel::kReal);
  EXPECT_EQ(registry_.find(1)->labelled_by, "op");
  EXPECT_EQ(registry_.find(1)->labelled_at.ns, SimTime::from_seconds(3).ns) << "stamped with the decision time";
}

TEST_F(CommandGatewayTest, LockstepRepliesCarryTheCountsAsOfEachReply) {
  CommandGateway lock(options(true));
  const auto a = lock.handle(LabelCommand{{"l", "op", "robot_1"}, 1, VictimLabel::kReal}, 0, knowledge_, registry_,
                             SimTime::from_seconds(3), t0_);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_TRUE(std::holds_alternative<PublishRegistryProgressAction>(a[1]));
  const auto& r = std::get<ReplyAction>(a[2]);
  EXPECT_TRUE(r.publish_counts);
  ASSERT_EQ(r.counts.size(), 1u);
  EXPECT_EQ(r.counts[0].total, 1u);
  lock.handle(JoystickCommand{{"j1", "op", "robot_1"}, 0.5, 0, false}, 0, knowledge_, registry_, {}, t0_);
  lock.handle(WaypointCommand{{"w1", "op", "robot_1"}, WaypointAction::kClear, {}, 0}, 0, knowledge_, registry_, {}, t0_);
  const auto expired = replies(lock.expire(t0_ + 2s));
  ASSERT_EQ(expired.size(), 2u);
  EXPECT_EQ(expired[0].counts.at(0).rejected, 1u) << "each reply carries the counts as of itself";
  EXPECT_EQ(expired[1].counts.at(0).rejected, 2u);
}

TEST_F(CommandGatewayTest, MalformedCommandsGetOneRejection) {
  const auto r = replies(dut_.malformed({"z", "op", "robot_1"}, "mode 9 is not a mode", t0_));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_FALSE(r[0].reply.accepted);
  EXPECT_EQ(r[0].reply.command_kind, "malformed");
  EXPECT_EQ(r[0].reply.reason, "malformed command: mode 9 is not a mode");
}

// Sweep: whatever mix of commands and verdicts arrives, every command gets exactly one reply.
TEST_F(CommandGatewayTest, SweepEveryCommandGetsExactlyOneReply) {
  std::map<std::string, int> replies_of;
  std::vector<std::string> ids;
  auto record = [&](const GatewayActions& a) {
    for (const auto& r : replies(a)) ++replies_of[r.reply.command_id];
  };
  for (int i = 0; i < 60; ++i) {
    const std::string id = "c" + std::to_string(i);
    const std::string robot = i % 7 == 0 ? "robot_9" : (i % 2 ? "robot_1" : "robot_2");
    OperatorCommand c;
    switch (i % 4) {
      case 0: c = JoystickCommand{{id, "op", robot}, 0.1 * (i % 12), 0, i % 3 == 0}; break;
      case 1: c = SelectCommand{{id, "op", robot}}; break;
      case 2: c = EstopCommand{{id, "op", i % 8 == 2 ? "*" : robot}, true}; break;
      default: c = ModeCommand{{id, "op", robot}, ModeAction::kSetWeight, controller::Mode::kWeighted, 0.25, false};
    }
    ids.push_back(id);
    const auto a = handle(c);
    record(a);
    for (const auto& f : forwards(a))
      if (i % 3 != 0) record(dut_.verdict(verdict(header(f.command).command_id, i % 5 != 0, header(f.command).robot_id), t0_));
    record(handle(c));  // a repeat: refused, and its refusal answers the repeat, not the original
  }
  record(dut_.expire(t0_ + 2s));
  EXPECT_EQ(dut_.pending(), 0u);
  for (const auto& id : ids) EXPECT_EQ(replies_of[id], 2) << id << ": one reply for it, one for its repeat";
}

}  // namespace
}  // namespace usar::bridge
