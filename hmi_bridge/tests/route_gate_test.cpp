// The bridge's first forward to a controller is never lost (docs/operator-api.md, "After a
// controller starts"): RouteGate's decisions, the gateway holding and releasing forwards, and a
// closed loop against a toy DDS that, like Fast DDS, delivers a sample only to readers matched
// when it is written.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <optional>
#include <set>

#include "hmi_bridge/core/command_gateway.h"
#include "hmi_bridge/core/route_gate.h"
#include "hmi_bridge/tests/route_fixture.h"

namespace usar::bridge {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

using testing::mode;
using testing::participant;
using testing::forwards;
using testing::replies;

TEST(RouteGate, ARouteIsUpOnceTheWriterMatchedAReaderOfTheParticipantThatPublishesTheRobotsStatus) {
  RouteGate dut;
  const auto a = participant(1), other = participant(9);
  EXPECT_EQ(dut.state(Route::kMode, "robot_2"), RouteGate::State::kNoStatus);
  dut.status_from("robot_2", a);
  EXPECT_EQ(dut.state(Route::kMode, "robot_2"), RouteGate::State::kNoMatchedReader);
  dut.reader_changed(Route::kMode, other, true);  // a test's or a recorder's reader: not the controller
  EXPECT_EQ(dut.state(Route::kMode, "robot_2"), RouteGate::State::kNoMatchedReader);
  dut.reader_changed(Route::kMode, a, true);
  EXPECT_EQ(dut.state(Route::kMode, "robot_2"), RouteGate::State::kUp);
  EXPECT_EQ(dut.state(Route::kWaypoints, "robot_2"), RouteGate::State::kNoMatchedReader) << "per topic";
  EXPECT_EQ(dut.state(Route::kIntervention, "robot_2"), RouteGate::State::kUp) << "never held";
  // Two readers of one participant on one topic: up until both are gone.
  dut.reader_changed(Route::kMode, a, true);
  dut.reader_changed(Route::kMode, a, false);
  EXPECT_EQ(dut.state(Route::kMode, "robot_2"), RouteGate::State::kUp);
  dut.reader_changed(Route::kMode, a, false);
  EXPECT_EQ(dut.state(Route::kMode, "robot_2"), RouteGate::State::kNoMatchedReader);
}

TEST(RouteGate, ARestartedControllerANewParticipantTakesTheRouteDownUntilItsReaderMatches) {
  RouteGate dut;
  const auto old_one = participant(1), new_one = participant(2);
  dut.status_from("robot_2", old_one);
  dut.reader_changed(Route::kMode, old_one, true);
  ASSERT_EQ(dut.state(Route::kMode, "robot_2"), RouteGate::State::kUp);
  // The killed controller's reader is still matched (its lease has not run out), the new one's
  // status arrives first.
  dut.status_from("robot_2", new_one);
  EXPECT_EQ(dut.state(Route::kMode, "robot_2"), RouteGate::State::kNoMatchedReader);
  dut.hold(Route::kMode, mode("m1"));
  EXPECT_TRUE(dut.reader_changed(Route::kMode, old_one, false).empty());
  const auto released = dut.reader_changed(Route::kMode, new_one, true);
  ASSERT_EQ(released.size(), 1u);
  EXPECT_EQ(header(released[0].second).command_id, "m1");
  EXPECT_EQ(dut.held(), 0u);
}

TEST(RouteGate, HeldForwardsAreReleasedInTheOrderTheyCameOnlyThoseWhoseRouteIsUp) {
  RouteGate dut;
  const auto a = participant(1), b = participant(2);
  dut.status_from("robot_1", a);
  dut.status_from("robot_2", b);
  dut.hold(Route::kMode, mode("1", "robot_2"));
  dut.hold(Route::kMode, mode("2", "robot_1"));
  dut.hold(Route::kWaypoints, mode("3", "robot_2"));
  dut.hold(Route::kMode, mode("4", "robot_2"));
  const auto r = dut.reader_changed(Route::kMode, b, true);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(header(r[0].second).command_id, "1");
  EXPECT_EQ(header(r[1].second).command_id, "4");
  EXPECT_EQ(dut.held(), 2u);
  EXPECT_EQ(dut.drop({"op", "2"}), "controller is not reachable yet (no matched reader)");
  EXPECT_EQ(dut.drop({"op", "2"}), std::nullopt) << "dropped once";
  EXPECT_EQ(dut.drop({"op", "1"}), std::nullopt) << "sent: not held";
  EXPECT_EQ(dut.held(), 1u);
}

class HoldingGatewayTest : public ::testing::Test {
 protected:
  explicit HoldingGatewayTest(bool hold = true) : dut_(options(hold)), registry_(0.5) {
    knowledge_.robot_seen("robot_1");
    knowledge_.robot_seen("robot_2");
    knowledge_.set_arena(20, 20);
  }
  static CommandGateway::Options options(bool hold) {
    CommandGateway::Options o;
    o.reply_timeout_s = 1.0;
    o.hold_until_route_up = hold;
    return o;
  }
  GatewayActions handle(const OperatorCommand& c, Clock::time_point t) {
    return dut_.handle(c, 0, knowledge_, registry_, SimTime::from_seconds(1), t);
  }
  CommandGateway dut_;
  FleetKnowledge knowledge_;
  VictimRegistry registry_;
  Clock::time_point t0_ = Clock::now();
};

TEST_F(HoldingGatewayTest, AHeldCommandGoesOutWhenTheReaderMatchesAndGetsTheControllersVerdict) {
  const auto c = participant(3);
  EXPECT_TRUE(dut_.status_from("robot_2", c).empty());
  const auto held = handle(mode("m"), t0_);
  EXPECT_TRUE(held.empty()) << "neither sent nor answered yet";
  EXPECT_EQ(dut_.pending(), 1u);
  const auto out = dut_.reader_changed(Route::kMode, c, true);
  const auto f = forwards(out);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].route, Route::kMode);
  EXPECT_EQ(header(f[0].command).command_id, "m");
  Reply v;
  v.command_id = "m";
  v.operator_id = "op";
  v.robot_id = "robot_2";
  v.accepted = true;
  const auto r = replies(dut_.verdict(v, t0_ + 900ms));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].reply.accepted);
  // Up now: the next command goes at once.
  EXPECT_EQ(forwards(handle(mode("n"), t0_ + 950ms)).size(), 1u);
}

TEST_F(HoldingGatewayTest, AHeldCommandThatTimesOutSaysTheControllerIsNotReachableNotThatItDidNotAnswer) {
  dut_.status_from("robot_1", participant(1));
  dut_.status_from("robot_2", participant(2));
  dut_.reader_changed(Route::kMode, participant(1), true);
  EXPECT_TRUE(handle(mode("held"), t0_).empty());
  EXPECT_EQ(forwards(handle(mode("sent", "robot_1"), t0_)).size(), 1u);
  EXPECT_TRUE(dut_.expire(t0_ + 999ms).empty());
  const auto r = replies(dut_.expire(t0_ + 1s));
  ASSERT_EQ(r.size(), 2u);
  std::map<std::string, std::string> why;
  for (const auto& x : r) {
    EXPECT_FALSE(x.reply.accepted);
    why[x.reply.command_id] = x.reply.reason;
  }
  EXPECT_EQ(why["held"],
            "robot_2's controller is not reachable yet (no matched reader) after 1 s; the command was not sent");
  EXPECT_EQ(why["sent"], "robot_1 did not answer within 1 s; the command may not have been applied");
  EXPECT_EQ(dut_.routes().held(), 0u);
  // The route coming up later sends nothing: the command was answered.
  EXPECT_TRUE(forwards(dut_.reader_changed(Route::kMode, participant(2), true)).empty());
}

TEST_F(HoldingGatewayTest, ARobotWithoutStatusIsHeldAndItsReasonSaysSo) {
  EXPECT_TRUE(handle(mode("m"), t0_).empty());
  const auto r = replies(dut_.expire(t0_ + 1s));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].reply.reason,
            "robot_2's controller is not reachable yet (no status from it) after 1 s; the command was not sent");
}

TEST_F(HoldingGatewayTest, AnEstopForEveryRobotGoesAtOnceWhereTheRouteIsUpAndNamesTheUnreachableOne) {
  dut_.status_from("robot_1", participant(1));
  dut_.status_from("robot_2", participant(2));
  dut_.reader_changed(Route::kEstop, participant(1), true);
  const auto f = forwards(handle(EstopCommand{{"e", "op", "*"}, true}, t0_));
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(header(f[0].command).robot_id, "robot_1");
  Reply v;
  v.command_id = "e@robot_1";
  v.operator_id = "op";
  v.robot_id = "robot_1";
  v.accepted = true;
  EXPECT_TRUE(dut_.verdict(v, t0_).empty());
  const auto r = replies(dut_.expire(t0_ + 1s));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_FALSE(r[0].reply.accepted);
  EXPECT_EQ(r[0].reply.reason, "robot_2: controller is not reachable yet (no matched reader)");
}

TEST_F(HoldingGatewayTest, AlertCommandsToTheInterventionServiceAreNeverHeld) {
  knowledge_.set_alert({7, "robot_1", true, false, ""});
  const auto f = forwards(handle(AlertCommand{{"a", "op", "robot_1"}, 7, true, ""}, t0_));
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].route, Route::kIntervention);
}

// A toy DDS on one topic: a sample reaches only the readers matched when it is written (a volatile
// reliable writer, as the controller-command topics are), and a controller answers what it got.
struct ToyDds {
  std::set<ParticipantKey> matched;
  std::vector<std::pair<ParticipantKey, std::string>> delivered;  ///< (controller, command id)
  void write(const ForwardAction& f) {
    for (const auto& p : matched) delivered.emplace_back(p, header(f.command).command_id);
  }
};

// Several controller starts for robot_2, each a new participant: its status reaches the bridge
// first, the operator's first command is sent the moment it does, the controller's reader matches
// the bridge's writer a moment later (the order CI saw under load), then the old participant's
// reader goes (its lease ran out).
std::vector<Reply> restarts(CommandGateway& dut, const FleetKnowledge& knowledge, VictimRegistry& registry, int n,
                            Clock::time_point t0) {
  ToyDds dds;
  std::vector<Reply> out;
  auto carry = [&](const GatewayActions& actions) {
    for (const auto& a : actions) {
      if (const auto* f = std::get_if<ForwardAction>(&a)) dds.write(*f);
      if (const auto* r = std::get_if<ReplyAction>(&a)) out.push_back(r->reply);
    }
  };
  std::optional<ParticipantKey> previous;
  for (int i = 0; i < n; ++i) {
    const auto t = t0 + std::chrono::seconds(2 * i);
    const ParticipantKey controller = participant(static_cast<std::uint8_t>(10 + i));
    carry(dut.status_from("robot_2", controller));
    carry(dut.handle(mode("start-" + std::to_string(i)), 0, knowledge, registry, SimTime::from_seconds(1), t));
    dds.matched.insert(controller);
    carry(dut.reader_changed(Route::kMode, controller, true));
    if (previous) {
      dds.matched.erase(*previous);
      carry(dut.reader_changed(Route::kMode, *previous, false));
    }
    previous = controller;
    // The controller answers every command it got, at once.
    for (const auto& [p, id] : dds.delivered) {
      if (p != controller) continue;
      Reply v;
      v.command_id = id;
      v.operator_id = "op";
      v.robot_id = "robot_2";
      v.accepted = true;
      carry(dut.verdict(v, t + 10ms));
    }
    dds.delivered.clear();
    carry(dut.expire(t + 1s));
  }
  return out;
}

TEST_F(HoldingGatewayTest, TheFirstCommandAfterEachControllerStartIsAccepted) {
  const auto r = restarts(dut_, knowledge_, registry_, 5, t0_);
  ASSERT_EQ(r.size(), 5u);
  for (const auto& x : r) EXPECT_TRUE(x.accepted) << x.command_id << ": " << x.reason;
}

class WithoutHoldTest : public HoldingGatewayTest {
 protected:
  WithoutHoldTest() : HoldingGatewayTest(false) {}
};

// The control: the same sequence without the hold loses every first command.
TEST_F(WithoutHoldTest, TheFirstCommandAfterEachControllerStartIsLost) {
  const auto r = restarts(dut_, knowledge_, registry_, 5, t0_);
  ASSERT_EQ(r.size(), 5u);
  for (const auto& x : r) {
    EXPECT_FALSE(x.accepted) << x.command_id;
    EXPECT_EQ(x.reason, "robot_2 did not answer within 1 s; the command may not have been applied");
  }
}

}  // namespace
}  // namespace usar::bridge
