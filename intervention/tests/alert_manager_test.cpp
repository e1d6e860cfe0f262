// The alert lifecycle: hysteresis, no duplicates, acknowledge / resolve, retention, restore.
#include <gtest/gtest.h>

#include "intervention/core/alert_manager.h"
#include "intervention/tests/recording.h"

namespace usar::intervention {
namespace {

const Verdict kOn = test::verdict(true, "robot_1 is stuck", {{"moved_m", 0.001}});
const Verdict kOff = test::verdict(false);

class AlertManagerTest : public ::testing::Test {
 protected:
  AlertManagerTest() {
    rc_.name = "stuck";
    rc_.type = "stuck";
    rc_.raise_after_cycles = 3;
    rc_.clear_after_cycles = 2;
  }
  // Feeds a pattern of verdicts ('1' = condition holds), one per tick from `from`.
  void feed(const std::string& pattern, const std::string& robot = "robot_1", Tick from = 0) {
    for (std::size_t i = 0; i < pattern.size(); ++i) {
      const Tick t = from + i;
      dut_.update(robot, rc_, RecogniserEffect::kRaise, pattern[i] == '1' ? kOn : kOff, t,
                  SimTime::from_seconds(0.1 * static_cast<double>(t)), events_);
    }
  }
  // Raises an alert for a robot of its own (so earlier operator resolutions do not suppress it).
  std::uint64_t raise_one() {
    feed("111", "robot_" + std::to_string(++robots_), next_tick_);
    next_tick_ += 3;
    return events_.back().alert.id;
  }
  AlertManager dut_{3};
  RecogniserConfig rc_;
  std::vector<AlertEvent> events_;
  Tick next_tick_ = 0;
  int robots_ = 0;
};

TEST_F(AlertManagerTest, RaisesAfterKConsecutiveCyclesOnceAndClearsAfterMAbsent) {
  feed("1101110111111100111");
  ASSERT_EQ(events_.size(), 3u);
  EXPECT_EQ(events_[0].kind, AlertEventKind::kRaised);
  EXPECT_EQ(events_[0].alert.raised_tick, 5u) << "the first run of three ends at tick 5";
  EXPECT_EQ(events_[0].alert.id, 1u);
  EXPECT_EQ(events_[0].alert.message, "robot_1 is stuck");
  EXPECT_EQ(events_[0].alert.evidence.size(), 1u);
  EXPECT_EQ(events_[1].kind, AlertEventKind::kResolved) << "one absent cycle (tick 6) is not enough; two (14, 15) are";
  EXPECT_NEAR(events_[1].at.seconds(), 1.5, 1e-9);
  EXPECT_EQ(events_[1].alert.resolved_by, "auto");
  EXPECT_EQ(events_[2].kind, AlertEventKind::kRaised);
  EXPECT_EQ(events_[2].alert.id, 2u) << "a new condition, a new alert";
}

TEST_F(AlertManagerTest, NoDuplicatesForTheSameOpenConditionButOnePerRobotAndRecogniser) {
  feed("1111111111");
  feed("1111111111", "robot_2");
  RecogniserConfig strict = rc_;
  strict.name = "stuck_strict";
  for (Tick t = 0; t < 5; ++t) dut_.update("robot_1", strict, RecogniserEffect::kRaise, kOn, t, SimTime{}, events_);
  ASSERT_EQ(events_.size(), 3u);
  EXPECT_EQ(dut_.open_alerts("robot_1").size(), 2u);
  EXPECT_EQ(dut_.open_alerts("robot_2").size(), 1u);
}

TEST_F(AlertManagerTest, AVerdictForTheSameCycleReplacesTheFirstAndOlderCyclesAreIgnored) {
  feed("11");
  // Tick 1 again (an out-of-cycle re-evaluation): not a third cycle.
  dut_.update("robot_1", rc_, RecogniserEffect::kRaise, kOn, 1, SimTime{}, events_);
  EXPECT_TRUE(events_.empty());
  dut_.update("robot_1", rc_, RecogniserEffect::kRaise, kOn, 0, SimTime{}, events_);
  EXPECT_TRUE(events_.empty()) << "older tick";
  dut_.update("robot_1", rc_, RecogniserEffect::kRaise, kOn, 2, SimTime{}, events_);
  EXPECT_EQ(events_.size(), 1u);
}

TEST_F(AlertManagerTest, AnUndeterminedVerdictCountsNeitherWayAndKeepsAnOpenAlertOpen) {
  Verdict unknown = test::verdict(false);
  unknown.undetermined = true;
  feed("11");
  dut_.update("robot_1", rc_, RecogniserEffect::kRaise, unknown, 2, SimTime{}, events_);
  EXPECT_TRUE(events_.empty());
  feed("1", "robot_1", 3);
  ASSERT_EQ(events_.size(), 1u) << "the unknown cycle did not break the run of three";
  for (Tick t = 4; t < 40; ++t) dut_.update("robot_1", rc_, RecogniserEffect::kRaise, unknown, t, SimTime{}, events_);
  EXPECT_EQ(events_.size(), 1u) << "no evidence that it cleared";
  feed("00", "robot_1", 40);
  EXPECT_EQ(events_.back().kind, AlertEventKind::kResolved);
}

TEST_F(AlertManagerTest, AcknowledgeThenResolveByAnOperator) {
  const auto id = raise_one();
  const SimTime t = SimTime::from_seconds(3);
  auto o = dut_.acknowledge(id, "alice", "on it", t, events_);
  EXPECT_TRUE(o.accepted) << o.reason;
  EXPECT_EQ(o.robot_id, "robot_1");
  EXPECT_EQ(dut_.find(id)->state, AlertState::kAcknowledged);
  EXPECT_EQ(dut_.find(id)->acknowledged_by, "alice");
  EXPECT_EQ(events_.back().note, "on it");
  o = dut_.acknowledge(id, "bob", "", t, events_);
  EXPECT_FALSE(o.accepted);
  EXPECT_NE(o.reason.find("already acknowledged by alice"), std::string::npos) << o.reason;
  o = dut_.resolve(id, "bob", "freed it", SimTime::from_seconds(4), events_);
  EXPECT_TRUE(o.accepted) << o.reason;
  EXPECT_EQ(dut_.find(id)->resolved_by, "bob");
  EXPECT_FALSE(dut_.find(id)->open());
  o = dut_.resolve(id, "bob", "", t, events_);
  EXPECT_FALSE(o.accepted);
  EXPECT_NE(o.reason.find("already resolved (by bob at 4 s)"), std::string::npos) << o.reason;
  o = dut_.acknowledge(id, "bob", "", t, events_);
  EXPECT_FALSE(o.accepted);
  EXPECT_NE(o.reason.find("already resolved"), std::string::npos) << o.reason;
}

TEST_F(AlertManagerTest, CommandsOnUnknownAlertsOrWithoutAnOperatorAreRefusedWithReasons) {
  const auto id = raise_one();
  auto o = dut_.acknowledge(99, "alice", "", SimTime{}, events_);
  EXPECT_FALSE(o.accepted);
  EXPECT_NE(o.reason.find("there is no alert #99"), std::string::npos) << o.reason;
  EXPECT_TRUE(o.robot_id.empty());
  o = dut_.resolve(id, "", "", SimTime{}, events_);
  EXPECT_FALSE(o.accepted);
  EXPECT_NE(o.reason.find("operator_id is empty"), std::string::npos) << o.reason;
  EXPECT_TRUE(dut_.find(id)->open());
}

TEST_F(AlertManagerTest, ResolvedByAnOperatorWhileTheConditionHoldsItIsNotRaisedAgainUntilItClears) {
  feed("111");
  const auto id = events_.back().alert.id;
  ASSERT_TRUE(dut_.resolve(id, "alice", "", SimTime{}, events_).accepted);
  events_.clear();
  feed("11111111", "robot_1", 3);
  EXPECT_TRUE(events_.empty()) << "the operator dismissed it; the same condition does not nag";
  feed("00111", "robot_1", 11);
  ASSERT_EQ(events_.size(), 1u) << "it cleared (2 absent cycles) and came back: a new alert";
  EXPECT_EQ(events_[0].kind, AlertEventKind::kRaised);
  EXPECT_GT(events_[0].alert.id, id);
}

TEST_F(AlertManagerTest, KeepsTheNewestResolvedAlertsAndRetiresOlderOnes) {
  std::vector<std::uint64_t> ids;
  for (int i = 0; i < 5; ++i) {
    const auto id = raise_one();
    ids.push_back(id);
    ASSERT_TRUE(dut_.resolve(id, "alice", "", SimTime::from_seconds(i), events_).accepted);
  }
  const auto open_id = raise_one();
  EXPECT_EQ(dut_.take_retired(), (std::vector<std::uint64_t>{ids[0], ids[1]})) << "resolved_history = 3";
  EXPECT_TRUE(dut_.take_retired().empty());
  EXPECT_EQ(dut_.find(ids[0]), nullptr);
  EXPECT_NE(dut_.find(ids[4]), nullptr);
  EXPECT_NE(dut_.find(open_id), nullptr) << "open alerts are never retired";
  EXPECT_EQ(dut_.alerts().size(), 4u);
}

TEST_F(AlertManagerTest, RestoredAlertsKeepIdsAndTimesAndOwnTheirCondition) {
  Alert open;
  open.id = 41;
  open.robot_id = "robot_1";
  open.recogniser = "stuck";
  open.kind = "stuck";
  open.raised_tick = 120;
  open.raised_at = SimTime::from_seconds(12);
  open.state = AlertState::kAcknowledged;
  open.acknowledged_by = "alice";
  Alert done = open;
  done.id = 40;
  done.state = AlertState::kResolved;
  done.resolved_by = "auto";
  dut_.restore({done, open});
  ASSERT_NE(dut_.find(41), nullptr);
  EXPECT_EQ(dut_.find(41)->raised_at, SimTime::from_seconds(12));
  EXPECT_EQ(dut_.next_id(), 42u);
  feed("1111111", "robot_1", 200);
  EXPECT_TRUE(events_.empty()) << "the restored alert owns the ongoing condition: no duplicate";
  feed("00", "robot_1", 207);
  ASSERT_EQ(events_.size(), 1u);
  EXPECT_EQ(events_[0].alert.id, 41u);
  EXPECT_EQ(events_[0].kind, AlertEventKind::kResolved);
  EXPECT_EQ(events_[0].alert.acknowledged_by, "alice");
  feed("111", "robot_1", 209);
  EXPECT_EQ(events_.back().alert.id, 42u) << "ids are never reused";
}

TEST_F(AlertManagerTest, AConditionAnOperatorResolvedStaysQuietAfterARestartUntilItClears) {
  Alert a;
  a.id = 3;
  a.robot_id = "robot_1";
  a.recogniser = "stuck";
  a.state = AlertState::kResolved;
  a.resolved_by = "alice";
  Alert b = a;
  b.id = 4;
  b.robot_id = "robot_2";
  b.resolved_by = "auto";
  dut_.restore({a, b});
  feed("11111");
  feed("111", "robot_2");
  ASSERT_EQ(events_.size(), 1u) << "robot_2's condition cleared by itself before: it may raise again";
  EXPECT_EQ(events_[0].alert.robot_id, "robot_2");
  feed("00111", "robot_1", 5);
  ASSERT_EQ(events_.size(), 2u) << "robot_1's cleared and came back";
  EXPECT_EQ(events_[1].alert.robot_id, "robot_1");
}

TEST_F(AlertManagerTest, RestoreKeepsOnlyTheNewestResolvedHistory) {
  std::vector<Alert> restored;
  for (std::uint64_t i = 1; i <= 6; ++i) {
    Alert a;
    a.id = i;
    a.robot_id = "robot_1";
    a.recogniser = "stuck";
    a.state = AlertState::kResolved;
    a.resolved_at = SimTime::from_seconds(10.0 - static_cast<double>(i));  // id 6 resolved first
    restored.push_back(a);
  }
  dut_.restore(restored);
  EXPECT_EQ(dut_.alerts().size(), 3u);
  EXPECT_NE(dut_.find(1), nullptr) << "resolved last";
  EXPECT_EQ(dut_.find(6), nullptr);
  EXPECT_TRUE(dut_.take_retired().empty()) << "never published by this process: nothing to unregister";
  EXPECT_EQ(dut_.next_id(), 7u);
}

}  // namespace
}  // namespace usar::intervention
