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

// The gateway: the flood is refused before it costs anything (no forward, no tracked id), one
// reply per window; another operator's waypoint still goes to its robot.
std::size_t forwards_in(const GatewayActions& a) {
  std::size_t n = 0;
  for (const auto& x : a) n += std::holds_alternative<ForwardAction>(x);
  return n;
}

class RateLimitedGatewayTest : public ::testing::Test {
 protected:
  RateLimitedGatewayTest() : dut_(options(false)), registry_(0.5) {
    knowledge_.robot_seen("robot_1");
    knowledge_.set_arena(20, 20);
    testing::routes_up(dut_, {"robot_1"});
  }
  static CommandGateway::Options options(bool lockstep) {
    CommandGateway::Options o;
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
  GatewayActions handle(CommandGateway& dut, const OperatorCommand& c, Clock::time_point t) {
    return dut.handle(c, 0, knowledge_, registry_, SimTime::from_seconds(1), t);
  }
  CommandGateway dut_;
  FleetKnowledge knowledge_;
  VictimRegistry registry_;
  Clock::time_point t0_ = Clock::now();
};

TEST_F(RateLimitedGatewayTest, AFloodGetsOneRefusalPerWindowAndAnotherOperatorIsStillForwarded) {
  std::size_t forwarded = 0, replies = 0;
  std::string reason;
  for (int i = 0; i < 5000; ++i) {  // 10,000 commands/s for 0.5 s
    const auto t = t0_ + std::chrono::microseconds(100 * i);
    for (const auto& a : handle(dut_, waypoint("f" + std::to_string(i), "flood"), t)) {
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
  const auto calm = handle(dut_, waypoint("c1", "calm"), t0_ + 500ms);
  ASSERT_EQ(calm.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<ForwardAction>(calm[0])) << "the other operator's waypoint goes to the robot";
}

// A replay (a re-send of an answered id, what a client does after losing a reply) draws on the
// operator's replay bucket, not its command bucket (docs/operator-api.md, "Rate limits"): replays
// do not starve the operator's next commands, and a flood of replays is bounded like any flood.
TEST_F(RateLimitedGatewayTest, AReplayTakesNoCommandTokenAndAFloodOfReplaysIsStillBounded) {
  ASSERT_EQ(forwards_in(handle(dut_, waypoint("w0", "flood"), t0_)), 1u);
  Reply v;
  v.command_id = "w0";
  v.operator_id = "flood";
  v.robot_id = "robot_1";
  v.accepted = true;
  ASSERT_EQ(dut_.verdict(v, t0_).size(), 1u);
  for (int i = 0; i < 3; ++i) {
    const auto r = handle(dut_, waypoint("w0", "flood"), t0_);
    ASSERT_EQ(r.size(), 1u);
    const auto& reply = std::get<ReplyAction>(r[0]).reply;
    EXPECT_TRUE(reply.accepted);
    EXPECT_TRUE(is_replay(reply)) << reply.reason;
  }
  // The burst (5) holds 4 more commands: the 3 replays took none of its tokens.
  for (int i = 1; i <= 4; ++i)
    EXPECT_EQ(forwards_in(handle(dut_, waypoint("w" + std::to_string(i), "flood"), t0_)), 1u) << i;
  const auto over = handle(dut_, waypoint("w5", "flood"), t0_);
  ASSERT_EQ(over.size(), 1u);
  EXPECT_NE(std::get<ReplyAction>(over[0]).reply.reason.find("rate limit: 10 commands/s for operator 'flood'"),
            std::string::npos);
  // A flood of replays: the replay bucket's burst (5, 3 used) answered, one refusal, then silence.
  std::size_t replayed = 0, refused = 0, replies = 0;
  std::string reason;
  for (int i = 0; i < 100; ++i)
    for (const auto& a : handle(dut_, waypoint("w0", "flood"), t0_))
      if (const auto* r = std::get_if<ReplyAction>(&a)) {
        ++replies;
        if (is_replay(r->reply)) {
          ++replayed;
        } else {
          ++refused;
          reason = r->reply.reason;
        }
      }
  EXPECT_EQ(replayed, 2u);
  EXPECT_EQ(refused, 1u);
  EXPECT_EQ(replies, 3u);
  EXPECT_NE(reason.find("rate limit: 10 replays/s for operator 'flood'"), std::string::npos) << reason;
  EXPECT_EQ(dut_.replay_limiter().refused(), 98u);
}

TEST_F(RateLimitedGatewayTest, MalformedCommandsAreLimitedToo) {
  std::size_t replies = 0;
  for (int i = 0; i < 100; ++i)
    replies += dut_.malformed({"m" + std::to_string(i), "flood", "robot_1"}, "bad enum", t0_).size();
  EXPECT_EQ(replies, 5u + 1u) << "the burst answered as malformed, then one rate-limit refusal";
}

TEST_F(RateLimitedGatewayTest, LockstepIsNeverRateLimited) {
  CommandGateway lockstep(options(true));
  testing::routes_up(lockstep, {"robot_1"});
  std::size_t forwarded = 0;
  for (int i = 0; i < 100; ++i)
    for (const auto& a : handle(lockstep, waypoint("l" + std::to_string(i), "trials"), t0_))
      forwarded += std::holds_alternative<ForwardAction>(a);
  EXPECT_EQ(forwarded, 100u) << "trials must not depend on the wall clock";
}

}  // namespace
}  // namespace usar::bridge
