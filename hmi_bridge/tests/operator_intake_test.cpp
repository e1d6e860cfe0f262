#include "hmi_bridge/core/operator_intake.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace usar::bridge {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

WaypointCommand clear(const std::string& id, const std::string& op) {
  WaypointCommand w;
  w.h = {id, op, "robot_1"};
  w.action = WaypointAction::kClear;
  return w;
}

IntakeItem item(const std::string& id, const std::string& op) { return IntakeItem{OperatorCommand{clear(id, op)}, 0, {}}; }

OperatorIntake::Options unlimited(std::size_t queue = OperatorIntake::kQueuePerOperator) {
  OperatorIntake::Options o;
  o.rate_limit.enabled = false;
  o.queue_per_operator = queue;
  return o;
}

std::vector<std::string> ids(const std::vector<IntakeItem>& round) {
  std::vector<std::string> out;
  for (const auto& i : round) out.push_back(header(i).command_id);
  return out;
}

class OperatorIntakeTest : public ::testing::Test {
 protected:
  Clock::time_point t0_ = Clock::now();
};

TEST_F(OperatorIntakeTest, ACalmCommandIsServedInTheFirstRoundWhateverTheFloodsBacklog) {
  OperatorIntake dut(unlimited());
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(dut.push(item("f" + std::to_string(i), "flood"), t0_), OperatorIntake::Outcome::kQueued);
  dut.push(item("c1", "calm"), t0_);
  const auto first = ids(dut.round());
  EXPECT_EQ(first.size(), 2u) << "one message per operator per round";
  EXPECT_NE(std::find(first.begin(), first.end(), "c1"), first.end()) << "calm waits for one flood command, not 1000";
  EXPECT_NE(std::find(first.begin(), first.end(), "f0"), first.end()) << "the flood's oldest goes first of its own";
  EXPECT_EQ(dut.waiting(), 999u);
}

TEST_F(OperatorIntakeTest, InterleavedWithAGrowingFloodEveryCalmCommandComesOutInTheNextRound) {
  OperatorIntake dut(unlimited(100000));
  int calm_sent = 0, calm_served = 0;
  for (int tick = 0; tick < 200; ++tick) {
    for (int i = 0; i < 50; ++i) dut.push(item("f" + std::to_string(tick * 50 + i), "flood"), t0_);  // 50 per round
    const bool calm_now = tick % 10 == 0;
    if (calm_now) dut.push(item("c" + std::to_string(++calm_sent), "calm"), t0_);
    const auto round = ids(dut.round());
    const bool served = std::find(round.begin(), round.end(), "c" + std::to_string(calm_sent)) != round.end();
    EXPECT_EQ(served, calm_now) << "tick " << tick << ": calm's command is served in the round after it came, once";
    calm_served += served;
  }
  EXPECT_EQ(calm_served, calm_sent);
  EXPECT_GT(dut.waiting(), 9000u) << "control: the flood's backlog did build up (49 more per round)";
}

TEST_F(OperatorIntakeTest, EachOperatorsMessagesComeOutInOrderAndOperatorsTakeTurnsFirst) {
  OperatorIntake dut(unlimited());
  for (const char* op : {"a", "b", "c"})
    for (int i = 0; i < 3; ++i) dut.push(item(std::string(op) + std::to_string(i), op), t0_);
  EXPECT_EQ(ids(dut.round()), (std::vector<std::string>{"a0", "b0", "c0"}));
  EXPECT_EQ(ids(dut.round()), (std::vector<std::string>{"b1", "c1", "a1"})) << "the next operator starts";
  EXPECT_EQ(ids(dut.round()), (std::vector<std::string>{"c2", "a2", "b2"}));
  EXPECT_TRUE(dut.round().empty());
  EXPECT_FALSE(dut.has_work());
}

TEST_F(OperatorIntakeTest, OverTheRateLimitOnlyTheFirstRefusalOfAWindowIsHandedOnTheRestAreCounted) {
  OperatorIntake::Options o;
  o.rate_limit.commands_per_s = 10.0;
  o.rate_limit.burst = 5.0;
  OperatorIntake dut(o);
  std::size_t queued = 0, refused = 0, silent = 0;
  for (int i = 0; i < 5000; ++i) {  // 10,000 commands/s for 0.5 s
    switch (dut.push(item("f" + std::to_string(i), "flood"), t0_ + std::chrono::microseconds(100 * i))) {
      case OperatorIntake::Outcome::kQueued: ++queued; break;
      case OperatorIntake::Outcome::kRefused: ++refused; break;
      case OperatorIntake::Outcome::kRefusedSilently: ++silent; break;
    }
  }
  EXPECT_LE(queued, 10u) << "the burst and what refilled in 0.5 s";
  EXPECT_EQ(refused, 1u);
  EXPECT_EQ(dut.take_silent_refusals(), (std::map<std::string, std::uint64_t>{{"flood", 5000u - queued - 1u}}));
  EXPECT_TRUE(dut.take_silent_refusals().empty()) << "counted once";
  EXPECT_EQ(dut.push(item("c1", "calm"), t0_ + 500ms), OperatorIntake::Outcome::kQueued) << "another operator's own bucket";
  const auto round = dut.round();
  ASSERT_EQ(round.size(), 3u) << "the refusal to answer, the flood's oldest, calm's";
  ASSERT_TRUE(round[0].refusal.has_value());
  EXPECT_NE(round[0].refusal->find("rate limit: 10 commands/s for operator 'flood'"), std::string::npos) << *round[0].refusal;
  EXPECT_FALSE(round[1].refusal.has_value());
  EXPECT_FALSE(round[2].refusal.has_value());
}

TEST_F(OperatorIntakeTest, AFullQueueRefusesWithAReasonAndKeepsWhatItHolds) {
  OperatorIntake dut(unlimited(3));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(dut.push(item("a" + std::to_string(i), "a"), t0_), OperatorIntake::Outcome::kQueued) << "control";
  EXPECT_EQ(dut.push(item("a3", "a"), t0_), OperatorIntake::Outcome::kRefused);
  EXPECT_EQ(dut.push(item("b0", "b"), t0_), OperatorIntake::Outcome::kQueued) << "the bound is per operator";
  const auto round = dut.round();
  ASSERT_EQ(round.size(), 3u);
  EXPECT_EQ(header(round[0]).command_id, "a3");
  ASSERT_TRUE(round[0].refusal.has_value());
  EXPECT_NE(round[0].refusal->find("3 commands of operator 'a' waiting"), std::string::npos) << *round[0].refusal;
  EXPECT_EQ(ids(round), (std::vector<std::string>{"a3", "a0", "b0"}));
}

TEST_F(OperatorIntakeTest, LockstepIsNeverRateLimited) {
  OperatorIntake::Options o;
  o.rate_limit.commands_per_s = 1.0;
  o.rate_limit.burst = 1.0;
  o.lockstep = true;
  OperatorIntake dut(o);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(dut.push(item("l" + std::to_string(i), "trials"), t0_), OperatorIntake::Outcome::kQueued);
}

TEST_F(OperatorIntakeTest, AMalformedMessageWaitsInItsOperatorsQueue) {
  OperatorIntake dut(unlimited());
  dut.push(item("a0", "a"), t0_);
  dut.push(IntakeItem{MalformedCommand{{"a1", "a", "robot_1"}, "bad enum"}, 0, {}}, t0_);
  EXPECT_EQ(ids(dut.round()), (std::vector<std::string>{"a0"}));
  const auto second = dut.round();
  ASSERT_EQ(second.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<MalformedCommand>(second[0].message));
}

}  // namespace
}  // namespace usar::bridge
