// In lockstep a forwarded command waits for its verdict past hmi.reply_timeout_s while its
// recipient is alive (docs/operator-api.md, "Replies in lockstep"): the lockstep's rule
// (lockstep::PeerLiveness, common/lockstep/peer_wait.h) applied to the bridge's forwards by
// RouteGate::reaches() (which says why it is not that class), without DDS. Each case that
// waits has its control (the same recipient gone, or real time) that gets the timeout.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "hmi_bridge/core/command_gateway.h"
#include "hmi_bridge/core/periodic_schedule.h"
#include "hmi_bridge/core/route_gate.h"
#include "hmi_bridge/tests/route_fixture.h"

namespace usar::bridge {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

using testing::mode;
using testing::participant;

Reply verdict_on(const std::string& id, const std::string& robot = "robot_2") {
  return testing::verdict(id, true, robot);
}

std::vector<Reply> replies(const GatewayActions& a) {
  std::vector<Reply> out;
  for (const auto& x : a)
    if (const auto* r = std::get_if<ReplyAction>(&x)) out.push_back(r->reply);
  return out;
}

std::size_t forwards(const GatewayActions& a) {
  std::size_t n = 0;
  for (const auto& x : a) n += std::holds_alternative<ForwardAction>(x);
  return n;
}

class ReplyWaitTest : public ::testing::Test {
 protected:
  explicit ReplyWaitTest(double live_wait_s = 120.0) : dut_(options(live_wait_s)), registry_(0.5) {
    knowledge_.robot_seen("robot_1");
    knowledge_.robot_seen("robot_2");
    knowledge_.set_arena(20, 20);
    knowledge_.set_alert({7, "robot_1", true, false, ""});
  }
  static CommandGateway::Options options(double live_wait_s) {
    CommandGateway::Options o;
    o.reply_timeout_s = 1.0;
    o.lockstep = live_wait_s > 0;
    o.live_reply_wait_s = live_wait_s;
    return o;
  }
  GatewayActions handle(const OperatorCommand& c, Clock::time_point t) {
    return dut_.handle(c, 0, knowledge_, registry_, SimTime::from_seconds(1), t);
  }
  /// `robot`'s controller runs on participant `p`: its status, its readers matched on every route.
  void controller_up(const std::string& robot, const ParticipantKey& p) {
    dut_.status_from(robot, p);
    for (Route r : {Route::kJoystick, Route::kWaypoints, Route::kBehaviour, Route::kMode, Route::kEstop})
      dut_.reader_changed(r, p, true);
  }
  /// Sends mode `id` to robot_2 at t0_ (its route is up), then expires at t0_ + `after`.
  std::vector<Reply> sent_then_expired(const std::string& id, Clock::duration after) {
    EXPECT_EQ(forwards(handle(mode(id), t0_)), 1u);
    return replies(dut_.expire(t0_ + after));
  }
  /// robot_2's status comes from controller_, none of whose readers has matched: mode "m" to
  /// robot_2 at t0_ is held.
  void held_mode() {
    dut_.status_from("robot_2", controller_);
    EXPECT_TRUE(handle(mode("m"), t0_).empty()) << "held: no matched reader yet";
  }
  /// The reason a held forward to robot_2 gets when its time runs out before its reader matched.
  static std::string not_reachable(const std::string& after) {
    return "robot_2's controller is not reachable yet (no matched reader) after " + after +
           "; the command was not sent";
  }
  CommandGateway dut_;
  FleetKnowledge knowledge_;
  VictimRegistry registry_;
  Clock::time_point t0_ = Clock::now();
  const ParticipantKey controller_ = participant(1);
};

class RealTimeReplyTest : public ReplyWaitTest {
 protected:
  RealTimeReplyTest() : ReplyWaitTest(0.0) {}
};

TEST_F(ReplyWaitTest, ALiveControllerIsWaitedForPastTheTimeoutAndItsVerdictRelayed) {
  controller_up("robot_2", controller_);
  EXPECT_TRUE(sent_then_expired("m", 1s).empty());
  EXPECT_TRUE(replies(dut_.expire(t0_ + 60s)).empty()) << "a loaded machine: a minute of wall time";
  const auto r = replies(dut_.verdict(verdict_on("m"), t0_ + 61s));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].accepted) << r[0].reason;
  EXPECT_EQ(dut_.pending(), 0u);
}

// The control: real time keeps hmi.reply_timeout_s for the same live controller.
TEST_F(RealTimeReplyTest, ALiveControllerGetsTheTimeout) {
  controller_up("robot_2", controller_);
  const auto r = sent_then_expired("m", 1s);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_FALSE(r[0].accepted);
  EXPECT_EQ(r[0].reason, "robot_2 did not answer within 1 s; the command may not have been applied");
  EXPECT_TRUE(replies(dut_.verdict(verdict_on("m"), t0_ + 2s)).empty()) << "a late verdict is dropped";
}

// The control of AHeldForwardForAControllerTheSupervisorSaysRunsWaitsForItsReader: real time keeps 1 s.
TEST_F(RealTimeReplyTest, AHeldForwardForAControllerTheSupervisorSaysRunsGetsTheTimeout) {
  dut_.supervisor_says("controller", {"robot_2"}, true);
  held_mode();
  EXPECT_EQ(replies(dut_.expire(t0_ + 1s)).size(), 1u);
}

TEST_F(ReplyWaitTest, ALiveControllerSilentForTheWedgedBoundGetsARejectionNamingIt) {
  controller_up("robot_2", controller_);
  EXPECT_TRUE(sent_then_expired("m", 119s).empty());
  const auto r = replies(dut_.expire(t0_ + 120s));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_FALSE(r[0].accepted);
  EXPECT_EQ(r[0].reason, "robot_2 did not answer within 120 s; the command may not have been applied");
}

TEST_F(ReplyWaitTest, AControllerTheSupervisorDeclaredNotRunningGetsTheTimeout) {
  controller_up("robot_2", controller_);
  controller_up("robot_1", participant(2));
  EXPECT_EQ(forwards(handle(mode("m"), t0_)), 1u);
  EXPECT_EQ(forwards(handle(mode("other", "robot_1"), t0_)), 1u);
  dut_.supervisor_says("controller", {"robot_2"}, false);  // killed: its reader is matched until the lease
  const auto r = replies(dut_.expire(t0_ + 1s));
  ASSERT_EQ(r.size(), 1u) << "robot_1's controller still runs: waited for";
  EXPECT_EQ(r[0].command_id, "m");
  EXPECT_EQ(r[0].reason, "robot_2 did not answer within 1 s; the command may not have been applied");
}

TEST_F(ReplyWaitTest, AControllerDeclaredNotRunningAfterTheTimeoutIsRejectedAtTheNextExpiry) {
  controller_up("robot_2", controller_);
  EXPECT_TRUE(sent_then_expired("m", 5s).empty());
  dut_.supervisor_says("controller", {"robot_2"}, true);  // running: nothing changes
  EXPECT_TRUE(replies(dut_.expire(t0_ + 6s)).empty());
  dut_.supervisor_says("controller", {"robot_2"}, false);
  const auto r = replies(dut_.expire(t0_ + 6s));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_FALSE(r[0].accepted);
}

TEST_F(ReplyWaitTest, AControllerWhoseReaderUnmatchedGetsTheTimeout) {
  controller_up("robot_2", controller_);
  EXPECT_EQ(forwards(handle(mode("m"), t0_)), 1u);
  WaypointCommand w;
  w.h = {"w", "op", "robot_2"};
  w.points.emplace_back(1.0, 1.0);
  EXPECT_EQ(forwards(handle(w, t0_)), 1u);
  dut_.reader_changed(Route::kMode, controller_, false);  // its mode reader left (discovery dropped it)
  const auto r = replies(dut_.expire(t0_ + 1s));
  ASSERT_EQ(r.size(), 1u) << "per route: the waypoint reader is still matched";
  EXPECT_EQ(r[0].command_id, "m");
}

TEST_F(ReplyWaitTest, AControllerReplacedByANewStatusPublisherGetsTheTimeoutAndTheNewOneIsWaitedFor) {
  controller_up("robot_2", controller_);
  EXPECT_EQ(forwards(handle(mode("to-old"), t0_)), 1u);
  const ParticipantKey restarted = participant(9);
  controller_up("robot_2", restarted);  // the old one's reader still matched (its lease)
  EXPECT_EQ(forwards(handle(mode("to-new"), t0_)), 1u);
  const auto r = replies(dut_.expire(t0_ + 1s));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].command_id, "to-old");
  EXPECT_TRUE(replies(dut_.expire(t0_ + 30s)).empty()) << "the new controller is alive";
}

TEST_F(ReplyWaitTest, ALateStatusOfAControllerDeclaredGoneDoesNotMakeItAliveAgain) {
  controller_up("robot_2", controller_);
  dut_.supervisor_says("controller", {"robot_2"}, false);
  dut_.status_from("robot_2", controller_);  // a sample written before it died, delivered late
  EXPECT_EQ(sent_then_expired("m", 1s).size(), 1u);
}

TEST_F(ReplyWaitTest, AHeldForwardReleasedToALiveControllerIsWaitedFor) {
  held_mode();
  EXPECT_EQ(forwards(dut_.reader_changed(Route::kMode, controller_, true)), 1u);
  EXPECT_TRUE(replies(dut_.expire(t0_ + 10s)).empty());
  EXPECT_EQ(replies(dut_.verdict(verdict_on("m"), t0_ + 11s)).size(), 1u);
}

// Nobody vouches for the controller (no supervisor said it runs): the timeout.
TEST_F(ReplyWaitTest, AHeldForwardWhoseRouteNeverCameUpGetsTheTimeout) {
  held_mode();
  const auto r = replies(dut_.expire(t0_ + 1s));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].reason, not_reachable("1 s"));
}

// docs/operator-api.md, "After a controller starts": a controller the launcher started (or
// restarted) whose reader has not matched yet is starting; its held forward waits for the match
// like a sent one for its verdict, not hmi.reply_timeout_s of a loaded machine's wall time.
TEST_F(ReplyWaitTest, AHeldForwardForAControllerTheSupervisorSaysRunsWaitsForItsReader) {
  dut_.supervisor_says("controller", {"robot_1", "robot_2"}, true);
  held_mode();
  EXPECT_TRUE(replies(dut_.expire(t0_ + 1s)).empty());
  EXPECT_TRUE(replies(dut_.expire(t0_ + 60s)).empty()) << "a loaded machine: a minute for discovery";
  EXPECT_EQ(forwards(dut_.reader_changed(Route::kMode, controller_, true)), 1u) << "still held, released now";
  EXPECT_TRUE(replies(dut_.expire(t0_ + 61s)).empty()) << "sent to a live controller: its verdict is waited for";
  const auto r = replies(dut_.verdict(verdict_on("m"), t0_ + 62s));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].accepted) << r[0].reason;
}

TEST_F(ReplyWaitTest, AHeldForwardForARunningControllerWhoseReaderNeverMatchesGetsTheLiveWaitsBound) {
  dut_.supervisor_says("controller", {"robot_2"}, true);
  EXPECT_TRUE(handle(mode("m"), t0_).empty()) << "held: no status yet";
  EXPECT_TRUE(replies(dut_.expire(t0_ + 119s)).empty());
  const auto r = replies(dut_.expire(t0_ + 120s));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].reason,
            "robot_2's controller is not reachable yet (no status from it) after 120 s; the command was not sent");
  EXPECT_EQ(dut_.routes().held(), 0u);
}

// The controls: the supervisor says the controller is not running (killed, restarting, down).
TEST_F(ReplyWaitTest, AHeldForwardForAControllerTheSupervisorSaysIsNotRunningGetsTheTimeout) {
  dut_.supervisor_says("controller", {"robot_2"}, true);
  dut_.supervisor_says("controller", {"robot_2"}, false);
  held_mode();
  const auto r = replies(dut_.expire(t0_ + 1s));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].reason, not_reachable("1 s"));
}

TEST_F(ReplyWaitTest, AHeldForwardWhoseControllerDiesWhileWaitingIsRejectedAtTheNextExpiry) {
  dut_.supervisor_says("controller", {"robot_1", "robot_2"}, true);
  held_mode();
  EXPECT_TRUE(handle(mode("other", "robot_1"), t0_).empty());
  EXPECT_TRUE(replies(dut_.expire(t0_ + 5s)).empty());
  dut_.supervisor_says("controller", {"robot_2"}, false);  // its process hosts robot_2 only
  const auto r = replies(dut_.expire(t0_ + 5s));
  ASSERT_EQ(r.size(), 1u) << "robot_1's controller still starting: waited for";
  EXPECT_EQ(r[0].command_id, "m");
  EXPECT_EQ(r[0].reason, not_reachable("1 s"));
}

// The bridge's periodic loop while the lockstep sim is held at a tick (here it could be waiting on
// the very controller that died): a pass every 50 ms of wall time, none with periodic work due
// (periodic_pass()), and the reply deadlines, in wall time, checked on each.
TEST_F(ReplyWaitTest, AControllerKilledWhileTheSimIsHeldIsAnsweredWithinTheTimeoutOfWallTime) {
  controller_up("robot_2", controller_);
  EXPECT_EQ(forwards(handle(mode("m"), t0_)), 1u);
  dut_.supervisor_says("controller", {"robot_2"}, false);
  const double held_at_s = 5.0;  // sim time
  std::uint64_t done = lockstep_iterations(held_at_s, 0).to;
  std::vector<Reply> r;
  Clock::time_point answered{};
  for (auto t = t0_ + 50ms; r.empty() && t <= t0_ + 10s; t += 50ms) {
    const PeriodicPass pass = periodic_pass(true, held_at_s, done);
    EXPECT_EQ(pass.iterations.from, pass.iterations.to) << "the sim is held: no periodic work is due";
    done = pass.iterations.to;
    r = replies(dut_.expire(t));  // as the bridge's loop: on every pass
    answered = t;
  }
  ASSERT_EQ(r.size(), 1u) << "not answered while the sim is held";
  EXPECT_LE(answered - t0_, 1s + 50ms) << "hmi.reply_timeout_s plus one pass";
  EXPECT_EQ(r[0].reason, "robot_2 did not answer within 1 s; the command may not have been applied");
}

TEST_F(ReplyWaitTest, AnEstopForEveryRobotWaitsForTheLiveMembersOnly) {
  controller_up("robot_1", participant(2));
  controller_up("robot_2", controller_);
  EXPECT_EQ(forwards(handle(EstopCommand{{"e", "op", "*"}, true}, t0_)), 2u);
  EXPECT_TRUE(replies(dut_.verdict(verdict_on("e@robot_1", "robot_1"), t0_ + 2s)).empty()) << "robot_2 pending";
  EXPECT_TRUE(replies(dut_.expire(t0_ + 3s)).empty()) << "robot_2 alive";
  dut_.supervisor_says("controller", {"robot_2"}, false);
  const auto r = replies(dut_.expire(t0_ + 3s));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_FALSE(r[0].accepted);
  EXPECT_EQ(r[0].reason, "robot_2: did not answer within 1 s");
}

TEST_F(ReplyWaitTest, AnAlertCommandWaitsWhileTheInterventionServiceIsAlive) {
  const ParticipantKey intervention = participant(5);
  dut_.reader_changed(Route::kIntervention, intervention, true);
  EXPECT_EQ(forwards(handle(AlertCommand{{"a", "op", "robot_1"}, 7, true, ""}, t0_)), 1u);
  EXPECT_TRUE(replies(dut_.expire(t0_ + 10s)).empty());
  dut_.supervisor_says("controller", {"robot_1"}, false);  // another process: nothing changes
  EXPECT_TRUE(replies(dut_.expire(t0_ + 10s)).empty());
  dut_.supervisor_says("intervention", {}, false);
  const auto r = replies(dut_.expire(t0_ + 10s));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].reason, "the intervention service did not answer within 1 s; the command may not have been applied");
  // Restarted: a new participant's reader; a new command waits for it, the old one stays gone.
  dut_.reader_changed(Route::kIntervention, participant(6), true);
  EXPECT_EQ(forwards(handle(AlertCommand{{"b", "op", "robot_1"}, 7, true, ""}, t0_ + 11s)), 1u);
  EXPECT_TRUE(replies(dut_.expire(t0_ + 20s)).empty());
}

// The control: nobody reads the intervention service's commands (it is not up): the timeout.
TEST_F(ReplyWaitTest, AnAlertCommandWithoutAnInterventionReaderGetsTheTimeout) {
  EXPECT_EQ(forwards(handle(AlertCommand{{"a", "op", "robot_1"}, 7, true, ""}, t0_)), 1u);
  EXPECT_EQ(replies(dut_.expire(t0_ + 1s)).size(), 1u);
}

TEST(RouteGateRecipient, AnInterventionRecipientIsAliveWhileOneOfItsReadersIsMatched) {
  RouteGate dut;
  dut.reader_changed(Route::kIntervention, participant(1), true);
  dut.reader_changed(Route::kIntervention, participant(2), true);  // e.g. a recorder
  const auto r = dut.recipient(Route::kIntervention, "robot_1");
  EXPECT_EQ(r.participants.size(), 2u);
  dut.reader_changed(Route::kIntervention, participant(1), false);
  EXPECT_TRUE(dut.reaches(r));
  dut.reader_changed(Route::kIntervention, participant(2), false);
  EXPECT_FALSE(dut.reaches(r));
  EXPECT_TRUE(dut.recipient(Route::kIntervention, "robot_1").participants.empty());
}

}  // namespace
}  // namespace usar::bridge
