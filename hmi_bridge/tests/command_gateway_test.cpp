#include <gtest/gtest.h>

#include <chrono>
#include <map>

#include "hmi_bridge/core/command_gateway.h"
#include "hmi_bridge/tests/route_fixture.h"

namespace usar::bridge {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

using testing::forwards;
using testing::replies;
using testing::verdict;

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
    testing::routes_up(dut_, {"robot_1", "robot_2"});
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

// Command ids as idempotency keys (docs/operator-api.md, "Command ids").

TEST_F(CommandGatewayTest, AReSentAnsweredIdGetsTheSameVerdictAgainMarkedAsAReplayNotAppliedNotCounted) {
  const OperatorCommand w = WaypointCommand{{"w-1", "op", "robot_1"}, WaypointAction::kAdd, {Vec2(1, 1)}, 0};
  ASSERT_EQ(forwards(handle(w)).size(), 1u);
  ASSERT_EQ(replies(dut_.verdict(verdict("w-1", true), t0_)).size(), 1u);
  const OperatorCommand bad = WaypointCommand{{"w-2", "op", "robot_1"}, WaypointAction::kAdd, {Vec2(2, 2)}, 0};
  ASSERT_EQ(forwards(handle(bad)).size(), 1u);
  ASSERT_EQ(replies(dut_.verdict(verdict("w-2", false, "robot_1", "no path"), t0_)).size(), 1u);
  const OperatorCommand label = LabelCommand{{"l-1", "op", "robot_1"}, 1, VictimLabel::kReal};
  ASSERT_TRUE(replies(handle(label))[0].reply.accepted);
  const auto total = dut_.counter().total("op");
  const auto rejected = dut_.counter().snapshot().at(0).rejected;

  const auto again = handle(w);
  EXPECT_TRUE(forwards(again).empty()) << "not forwarded twice";
  const auto again_replies = replies(again);
  ASSERT_EQ(again_replies.size(), 1u);
  const Reply& r = again_replies[0].reply;
  EXPECT_TRUE(r.accepted);
  EXPECT_TRUE(is_replay(r));
  EXPECT_EQ(r.reason, "replay: accepted before; not applied again");
  EXPECT_EQ(r.command_kind, "waypoint");
  EXPECT_EQ(r.robot_id, "robot_1");
  const auto refused = replies(handle(bad));
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_FALSE(refused[0].reply.accepted) << "the same status";
  EXPECT_EQ(refused[0].reply.reason, "replay: no path") << "the same reason, marked";
  const auto relabel = handle(label);
  ASSERT_EQ(relabel.size(), 1u) << "no victim record published again";
  EXPECT_TRUE(replies(relabel)[0].reply.accepted);
  EXPECT_TRUE(is_replay(replies(relabel)[0].reply));
  EXPECT_EQ(dut_.counter().total("op"), total) << "a replay is not a second interaction";
  EXPECT_EQ(dut_.counter().snapshot().at(0).rejected, rejected) << "nor a rejection";
  EXPECT_EQ(dut_.replays(), 3u);
  // Control: a new id with the same content is a new command.
  const auto fresh = handle(WaypointCommand{{"w-3", "op", "robot_1"}, WaypointAction::kAdd, {Vec2(1, 1)}, 0});
  EXPECT_EQ(forwards(fresh).size(), 1u);
  const auto fresh_reply = replies(dut_.verdict(verdict("w-3", true), t0_));
  ASSERT_EQ(fresh_reply.size(), 1u);
  EXPECT_FALSE(is_replay(fresh_reply[0].reply));
  EXPECT_EQ(dut_.counter().total("op"), total + 1);
}

TEST_F(CommandGatewayTest, AReSentIdNamingAnotherCommandIsRefusedAndTheFirstVerdictStays) {
  const OperatorCommand w = WaypointCommand{{"w", "op", "robot_1"}, WaypointAction::kAdd, {Vec2(1, 1)}, 0};
  handle(w);
  dut_.verdict(verdict("w", true), t0_);
  for (const OperatorCommand& other : std::vector<OperatorCommand>{
           WaypointCommand{{"w", "op", "robot_1"}, WaypointAction::kAdd, {Vec2(1, 1.5)}, 0},  // another point
           WaypointCommand{{"w", "op", "robot_2"}, WaypointAction::kAdd, {Vec2(1, 1)}, 0},    // another robot
           WaypointCommand{{"w", "op", "robot_1"}, WaypointAction::kClear, {Vec2(1, 1)}, 0},  // another action
           SelectCommand{{"w", "op", "robot_1"}}}) {                                          // another kind
    const auto a = handle(other);
    EXPECT_TRUE(forwards(a).empty());
    ASSERT_EQ(replies(a).size(), 1u);
    EXPECT_FALSE(replies(a)[0].reply.accepted);
    EXPECT_FALSE(is_replay(replies(a)[0].reply));
    EXPECT_NE(replies(a)[0].reply.reason.find("duplicate command id 'w'"), std::string::npos) << replies(a)[0].reply.reason;
  }
  EXPECT_EQ(dut_.controlled_robot(), "") << "the select under the reused id was not applied";
  const auto again = replies(handle(w));
  ASSERT_EQ(again.size(), 1u);
  EXPECT_TRUE(again[0].reply.accepted) << "the id still names its first command: " << again[0].reply.reason;
  // Ids are per operator: another operator's "w" is its own command.
  EXPECT_EQ(forwards(handle(WaypointCommand{{"w", "other", "robot_1"}, WaypointAction::kAdd, {Vec2(1, 1)}, 0})).size(), 1u);
}

TEST_F(CommandGatewayTest, AReSendWhileTheVerdictIsPendingGetsItAfterTheFirstReplyFromTheClientThatReSentIt) {
  const OperatorCommand m = ModeCommand{{"m", "op", "robot_1"}, ModeAction::kSetWeight, controller::Mode::kWeighted, 0.5, false};
  ASSERT_EQ(forwards(handle(m, 4)).size(), 1u);  // over WebSocket client 4
  EXPECT_TRUE(handle(m).empty()) << "re-sent over DDS while robot_1 has not answered: not forwarded, no reply yet";
  EXPECT_TRUE(handle(m, 9).empty()) << "and from WebSocket client 9";
  const auto done = replies(dut_.verdict(verdict("m", true), t0_));
  ASSERT_EQ(done.size(), 3u);
  EXPECT_FALSE(is_replay(done[0].reply));
  EXPECT_EQ(done[0].ws_client, 4u);
  EXPECT_TRUE(done[1].reply.accepted);
  EXPECT_TRUE(is_replay(done[1].reply));
  EXPECT_EQ(done[1].ws_client, 0u);
  EXPECT_TRUE(is_replay(done[2].reply));
  EXPECT_EQ(done[2].ws_client, 9u);
  EXPECT_EQ(dut_.counter().total("op"), 1u);
  // Expired: the timeout's refusal is the verdict, replayed the same way.
  const OperatorCommand j = JoystickCommand{{"j", "op", "robot_1"}, 0.5, 0, false};
  handle(j);
  handle(j);
  const auto expired = replies(dut_.expire(t0_ + 2s));
  ASSERT_EQ(expired.size(), 2u);
  EXPECT_FALSE(expired[1].reply.accepted);
  EXPECT_EQ(expired[1].reply.reason, "replay: " + expired[0].reply.reason);
}

TEST_F(CommandGatewayTest, OverDdsAndOverTheWebSocketTheSameIdIsTheSameCommand) {
  const OperatorCommand s = SelectCommand{{"s", "op", "robot_2"}};
  ASSERT_TRUE(replies(handle(s))[0].reply.accepted);  // DDS
  const auto again = replies(handle(s, 12));         // the same command from a WebSocket client
  ASSERT_EQ(again.size(), 1u);
  EXPECT_TRUE(is_replay(again[0].reply));
  EXPECT_EQ(again[0].ws_client, 12u) << "the replay goes to the client that re-sent it";
}

TEST(CommandLedger, KeepsTheNewestIdsAndEachOperatorsNewestVerdictsOldestForgottenFirst) {
  CommandLedger l(4, 2);
  using Seen = CommandLedger::Seen;
  const auto answer = [&](const std::string& op, const std::string& id) {
    Reply r;
    r.operator_id = op;
    r.command_id = id;
    r.accepted = true;
    return l.answer(r);
  };
  for (const char* id : {"a", "b", "c"}) {
    ASSERT_EQ(l.admit({id, "op", "robot_1"}, "d").seen, Seen::kNew);
    ASSERT_TRUE(answer("op", id));
  }
  EXPECT_FALSE(answer("op", "a")) << "one verdict per id";
  EXPECT_EQ(l.admit({"a", "op", "robot_1"}, "d").seen, Seen::kVerdictForgotten) << "a's verdict: the op's oldest";
  EXPECT_EQ(l.admit({"b", "op", "robot_1"}, "d").seen, Seen::kAnswered);
  EXPECT_EQ(l.admit({"c", "op", "robot_1"}, "d").seen, Seen::kAnswered);
  EXPECT_EQ(l.admit({"b", "op", "robot_1"}, "other").seen, Seen::kOtherCommand);
  EXPECT_EQ(l.admit({"x", "other", "robot_1"}, "d").seen, Seen::kNew);
  EXPECT_TRUE(answer("other", "x"));
  EXPECT_EQ(l.admit({"b", "op", "robot_1"}, "d").seen, Seen::kAnswered) << "another operator's verdicts do not push out op's";
  EXPECT_EQ(l.admit({"y", "other", "robot_1"}, "d").seen, Seen::kNew);
  EXPECT_EQ(l.admit({"y", "other", "robot_1"}, "d").seen, Seen::kPending);
  EXPECT_EQ(l.window().size(), 4u);
  EXPECT_EQ(l.window().front().second, "b") << "the oldest id, a, is forgotten first";
  EXPECT_EQ(l.admit({"a", "op", "robot_1"}, "d2").seen, Seen::kNew) << "forgotten: a new command";
  EXPECT_FALSE(l.find({"op", "b"}).has_value());
  EXPECT_LE(l.verdicts_kept(), 3u);
  // Restored: what was not answered before the restart says so, the bounds apply again.
  CommandLedger r(4, 2);
  std::vector<CommandLedger::Entry> entries;
  for (const auto& k : l.window()) entries.push_back(*l.find(k));
  r.restore(entries);
  EXPECT_EQ(r.admit({"y", "other", "robot_1"}, "d").seen, Seen::kUnanswered);
  EXPECT_EQ(r.admit({"x", "other", "robot_1"}, "d").seen, Seen::kAnswered);
  EXPECT_EQ(r.admit({"c", "op", "robot_1"}, "d").seen, Seen::kAnswered);
  EXPECT_EQ(r.window(), l.window());
}

TEST(CommandDigest, NamesTheCommandWithoutItsIdFieldByField) {
  const WaypointCommand w{{"id-1", "op", "robot_1"}, WaypointAction::kAdd, {Vec2(1, 2)}, 0.5};
  WaypointCommand renamed = w;
  renamed.h.command_id = "id-2";
  EXPECT_EQ(command_digest(w), command_digest(renamed));
  EXPECT_EQ(command_digest(w).size(), 16u);
  std::vector<OperatorCommand> changed;
  for (int i = 0; i < 5; ++i) changed.push_back(w);
  std::get<WaypointCommand>(changed[0]).h.operator_id = "op2";
  std::get<WaypointCommand>(changed[1]).h.robot_id = "robot_2";
  std::get<WaypointCommand>(changed[2]).points[0] = Vec2(1, 2.000001);
  std::get<WaypointCommand>(changed[3]).gain = 0.25;
  std::get<WaypointCommand>(changed[4]).action = WaypointAction::kClear;
  for (const auto& c : changed) EXPECT_NE(command_digest(c), command_digest(w));
  EXPECT_NE(command_digest(BehaviourCommand{{"b", "op", "robot_1"}, BehaviourAction::kSetParam, "explore", "s", "", "gain", 1, ""}),
            command_digest(BehaviourCommand{{"b", "op", "robot_1"}, BehaviourAction::kSetParam, "explore", "s", "", "gain", 2, ""}));
  EXPECT_NE(command_digest(AlertCommand{{"a", "op", ""}, 7, true, ""}), command_digest(AlertCommand{{"a", "op", ""}, 7, false, ""}));
  EXPECT_NE(command_digest(SelectCommand{{"s", "op", "robot_1"}}), command_digest(EstopCommand{{"s", "op", "robot_1"}, true}));
}

// A CDR client can send strings that are not UTF-8 (fuzz_operator_cdr found that the digest threw
// on them, out of the gateway): each still gets its own digest, and the gateway answers the command.
TEST(CommandDigest, StringsThatAreNotUtf8HaveTheirOwnDigest) {
  const auto param = [](std::string p) {
    return BehaviourCommand{{"b", "op", "robot_1"}, BehaviourAction::kSetParam, "explore", "avoid", "", std::move(p), 1, ""};
  };
  std::string a, b;
  EXPECT_NO_THROW(a = command_digest(param("gai\x88\xff")));
  EXPECT_NO_THROW(b = command_digest(param("gai\x89\xff")));
  EXPECT_EQ(a.size(), 16u);
  EXPECT_NE(a, b) << "two different byte strings, two digests";
  EXPECT_EQ(a, command_digest(param("gai\x88\xff")));
  EXPECT_NE(a, command_digest(param("gain")));
}

}  // namespace
}  // namespace usar::bridge
