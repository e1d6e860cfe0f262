#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "hmi_bridge/core/command_gateway.h"
#include "hmi_bridge/core/rate_limiter.h"
#include "hmi_bridge/tests/route_fixture.h"

namespace usar::bridge {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using Verdict = OperatorRateLimiter::Verdict;

RateLimitConfig limit(double rate, double burst, double report_s = 1.0) {
  RateLimitConfig c;
  c.commands_per_s = rate;
  c.burst = burst;
  c.refusal_report_s = report_s;
  return c;
}

TEST(TokenBucket, AdmitsTheBurstThenTheRate) {
  const auto t0 = Clock::now();
  TokenBucket dut(10.0, 3.0, t0);
  EXPECT_TRUE(dut.take(t0));
  EXPECT_TRUE(dut.take(t0));
  EXPECT_TRUE(dut.take(t0));
  EXPECT_FALSE(dut.take(t0)) << "the burst is spent";
  EXPECT_FALSE(dut.take(t0 + 50ms)) << "half a token after 50 ms at 10/s";
  EXPECT_TRUE(dut.take(t0 + 100ms)) << "one token after 100 ms";
  EXPECT_FALSE(dut.take(t0 + 100ms));
}

TEST(TokenBucket, NeverHoldsMoreThanItsCapacityAndIgnoresTimeGoingBack) {
  const auto t0 = Clock::now();
  TokenBucket dut(10.0, 3.0, t0);
  EXPECT_DOUBLE_EQ(dut.tokens(t0 + 1h), 3.0);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(dut.take(t0 + 1h));
  EXPECT_DOUBLE_EQ(dut.tokens(t0), 0.0) << "an earlier time point adds nothing";
}

TEST(TokenBucket, SweptOverTimeItAdmitsAtMostBurstPlusRateTimesElapsed) {
  const auto t0 = Clock::now();
  TokenBucket dut(100.0, 20.0, t0);
  int admitted = 0;
  for (int us = 0; us <= 2'000'000; us += 100) {  // 10,000 tries/s for 2 s
    if (dut.take(t0 + std::chrono::microseconds(us))) ++admitted;
    const double bound = 20.0 + 100.0 * us * 1e-6;
    ASSERT_LE(admitted, bound + 1e-9) << "at " << us << " us";
  }
  EXPECT_GE(admitted, 20 + 200 - 1) << "and it admits the whole rate";
}

// `./usar bench flood` saw 1,203 and 1,216 of a 10-s flood accepted, against 200 + 100 x 10 s =
// 1,200: the bucket counts on the bridge's clock, and the bridge's receive thread fell behind the
// flood's 10,000 samples/s, so it took the 10 s of writes over a longer span. Written at 10,000/s
// for 10 s, received with a backlog that grows to 160 ms by the end:
TEST(OperatorRateLimiter, AFloodIsLimitedOverTheSpanTheBridgeReceivedItInNotTheSpanItWasWrittenIn) {
  const RateLimitConfig c = limit(100.0, 200.0, 1.0);
  OperatorRateLimiter dut(c);
  const auto t0 = Clock::now();
  double admitted = 0;
  Clock::time_point last = t0;
  for (int i = 0; i < 100'000; ++i) {
    last = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(i * 1e-4 * 1.016));
    if (dut.admit("flood", last).verdict == Verdict::kAdmit) ++admitted;
  }
  const double span_s = std::chrono::duration<double>(last - t0).count();
  EXPECT_NEAR(span_s, 10.16, 1e-3);
  EXPECT_GT(admitted, most_admitted(c, 10.0)) << "more than the limit over the 10 s of writes";
  EXPECT_LE(admitted, most_admitted(c, span_s)) << "never more than the limit over the bridge's span";
  EXPECT_GE(admitted, most_admitted(c, span_s) - 1.0) << "and the whole of it";
  EXPECT_DOUBLE_EQ(most_admitted(c, 10.0), 1200.0);
}

TEST(OperatorRateLimiter, RefusesAFloodWithOneReplyPerWindowThatNamesTheLimitAndTheSilentCount) {
  const auto t0 = Clock::now();
  OperatorRateLimiter dut(limit(10.0, 5.0, 1.0));
  for (int i = 0; i < 5; ++i) EXPECT_EQ(dut.admit("flood", t0).verdict, Verdict::kAdmit);
  const auto first = dut.admit("flood", t0);
  EXPECT_EQ(first.verdict, Verdict::kRefuseWithReply);
  EXPECT_NE(first.reason.find("rate limit: 10 commands/s for operator 'flood'"), std::string::npos) << first.reason;
  EXPECT_NE(first.reason.find("0 refused without a reply"), std::string::npos) << first.reason;
  // 10,000 commands/s for the rest of the window: none answered (bar the ~10 tokens that refill).
  int with_reply = 0, silent = 0, admitted = 0;
  for (int us = 100; us < 1'000'000; us += 100) {
    const auto v = dut.admit("flood", t0 + std::chrono::microseconds(us)).verdict;
    with_reply += v == Verdict::kRefuseWithReply;
    silent += v == Verdict::kRefuseSilently;
    admitted += v == Verdict::kAdmit;
  }
  EXPECT_EQ(with_reply, 0) << "one refusal reply per window";
  EXPECT_LE(admitted, 10);
  EXPECT_GT(silent, 9'900);
  // The next window's first refusal reports how many went unanswered.
  const auto t1 = t0 + 1s;
  while (dut.admit("flood", t1).verdict == Verdict::kAdmit) {
  }
  const auto report = dut.admit("flood", t1 + 1ms);
  EXPECT_EQ(report.verdict, Verdict::kRefuseSilently) << "the window's report was the refusal just before";
  EXPECT_EQ(dut.refused(), static_cast<std::uint64_t>(1 + silent + 1 + 1));
}

TEST(OperatorRateLimiter, TheNextWindowsReportCountsTheSilentRefusals) {
  const auto t0 = Clock::now();
  OperatorRateLimiter dut(limit(1.0, 1.0, 1.0));
  EXPECT_EQ(dut.admit("op", t0).verdict, Verdict::kAdmit);
  EXPECT_EQ(dut.admit("op", t0).verdict, Verdict::kRefuseWithReply);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(dut.admit("op", t0 + 10ms).verdict, Verdict::kRefuseSilently);
  // At 1.5 s one token has refilled: admitted; the one after is the new window's report.
  EXPECT_EQ(dut.admit("op", t0 + 1500ms).verdict, Verdict::kAdmit);
  const auto report = dut.admit("op", t0 + 1500ms);
  ASSERT_EQ(report.verdict, Verdict::kRefuseWithReply);
  EXPECT_NE(report.reason.find("7 refused without a reply since the last report"), std::string::npos)
      << report.reason;
}

TEST(OperatorRateLimiter, OneOperatorsFloodLeavesAnotherOperatorsBucketAlone) {
  const auto t0 = Clock::now();
  OperatorRateLimiter dut(limit(20.0, 10.0));
  for (int us = 0; us < 1'000'000; us += 100) dut.admit("flood", t0 + std::chrono::microseconds(us));
  for (int i = 0; i < 10; ++i) EXPECT_EQ(dut.admit("calm", t0 + 1s).verdict, Verdict::kAdmit);
  EXPECT_EQ(dut.admit("calm", t0 + 1s).verdict, Verdict::kRefuseWithReply) << "control: calm has a limit too";
}

TEST(OperatorRateLimiter, ForgetsOperatorsWhoseBucketIsFullAgain) {
  const auto t0 = Clock::now();
  OperatorRateLimiter dut(limit(10.0, 2.0));
  for (int i = 0; i < 100; ++i) dut.admit("op_" + std::to_string(i), t0 + 2s);
  EXPECT_EQ(dut.tracked(), 100u);
  dut.admit("later", t0 + 10s);  // every bucket refilled long ago
  EXPECT_EQ(dut.tracked(), 1u);
}

TEST(OperatorRateLimiter, DisabledAdmitsEverything) {
  auto c = limit(1.0, 1.0);
  c.enabled = false;
  OperatorRateLimiter dut(c);
  const auto t0 = Clock::now();
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(dut.admit("op", t0).verdict, Verdict::kAdmit);
}

// The intake in front of the gateway: the flood is refused before it costs anything (no
// forward, no tracked id), one reply per window; another operator's waypoint still goes to its robot.
class RateLimitedGatewayTest : public ::testing::Test {
 protected:
  RateLimitedGatewayTest() : dut_(CommandGateway::Options{}), intake_(options(false)), registry_(0.5) {
    knowledge_.robot_seen("robot_1");
    knowledge_.set_arena(20, 20);
    testing::routes_up(dut_, {"robot_1"});
  }
  static OperatorIntake::Options options(bool lockstep) {
    OperatorIntake::Options o;
    o.lockstep = lockstep;
    o.rate_limit = limit(10.0, 5.0, 1.0);
    return o;
  }
  static WaypointCommand waypoint(const std::string& id, const std::string& op) {
    WaypointCommand w;
    w.h = {id, op, "robot_1"};
    w.action = WaypointAction::kAdd;
    w.points = {Vec2(3, 3)};
    return w;
  }
  // One message through the intake, then what it hands the gateway at once.
  GatewayActions feed(CommandGateway& dut, OperatorIntake& intake, IntakeItem item, Clock::time_point t) {
    intake.push(std::move(item), t);
    GatewayActions out;
    for (const IntakeItem& i : intake.round())
      for (auto& a : dut.handle(i, knowledge_, registry_, SimTime::from_seconds(1), t)) out.push_back(std::move(a));
    dut.refused_silently(intake.take_silent_refusals());
    return out;
  }
  GatewayActions handle(CommandGateway& dut, OperatorIntake& intake, const OperatorCommand& c, Clock::time_point t) {
    return feed(dut, intake, IntakeItem{c, 0, {}}, t);
  }
  GatewayActions handle(const OperatorCommand& c, Clock::time_point t) { return handle(dut_, intake_, c, t); }
  CommandGateway dut_;
  OperatorIntake intake_;
  FleetKnowledge knowledge_;
  VictimRegistry registry_;
  Clock::time_point t0_ = Clock::now();
};

TEST_F(RateLimitedGatewayTest, AFloodGetsOneRefusalPerWindowAndAnotherOperatorIsStillForwarded) {
  std::size_t forwarded = 0, replies = 0;
  std::string reason;
  for (int i = 0; i < 5000; ++i) {  // 10,000 commands/s for 0.5 s
    const auto t = t0_ + std::chrono::microseconds(100 * i);
    for (const auto& a : handle(waypoint("f" + std::to_string(i), "flood"), t)) {
      forwarded += std::holds_alternative<ForwardAction>(a);
      if (const auto* r = std::get_if<ReplyAction>(&a)) {
        ++replies;
        EXPECT_FALSE(r->reply.accepted);
        reason = r->reply.reason;
      }
    }
  }
  EXPECT_EQ(replies, 1u) << "one refusal reply in the window";
  EXPECT_NE(reason.find("rate limit: 10 commands/s for operator 'flood'"), std::string::npos) << reason;
  EXPECT_LE(forwarded, 5u + 5u) << "the burst and what refilled in 0.5 s";
  EXPECT_LE(dut_.pending(), 10u) << "refused commands leave no state behind";
  std::uint64_t rejected = 0;
  for (const auto& snap : dut_.counter().snapshot())
    if (snap.operator_id == "flood") rejected = snap.rejected;
  EXPECT_EQ(rejected, 5000u - forwarded) << "every refusal is counted, answered or not";
  const auto calm = handle(waypoint("c1", "calm"), t0_ + 500ms);
  ASSERT_EQ(calm.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<ForwardAction>(calm[0])) << "the other operator's waypoint goes to the robot";
}

TEST_F(RateLimitedGatewayTest, MalformedCommandsAreLimitedToo) {
  std::size_t replies = 0;
  for (int i = 0; i < 100; ++i)
    replies +=
        feed(dut_, intake_, IntakeItem{MalformedCommand{{"m" + std::to_string(i), "flood", "robot_1"}, "bad enum"}, 0, {}}, t0_)
            .size();
  EXPECT_EQ(replies, 5u + 1u) << "the burst answered as malformed, then one rate-limit refusal";
}

TEST_F(RateLimitedGatewayTest, LockstepIsNeverRateLimited) {
  OperatorIntake lockstep(options(true));
  std::size_t forwarded = 0;
  for (int i = 0; i < 100; ++i)
    for (const auto& a : handle(dut_, lockstep, waypoint("l" + std::to_string(i), "trials"), t0_))
      forwarded += std::holds_alternative<ForwardAction>(a);
  EXPECT_EQ(forwarded, 100u) << "trials must not depend on the wall clock";
}

}  // namespace
}  // namespace usar::bridge
