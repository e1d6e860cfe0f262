#include "trials/core/operator_console.h"

#include <gtest/gtest.h>

#include "trials/core/operator_pacing.h"

namespace usar::trials {
namespace {

RobotStatus status(const std::string& id, Tick tick, std::uint32_t map_seq, Pose2D pose = {}) {
  RobotStatus s;
  s.robot_id = id;
  s.tick = tick;
  s.map_seq = map_seq;
  s.pose = pose;
  return s;
}

AlertView alert(std::uint64_t id, const std::string& robot, int severity = 1) {
  AlertView a;
  a.id = id;
  a.robot_id = robot;
  a.kind = "stuck";
  a.severity = severity;
  return a;
}

GridGeometry geometry() {
  GridGeometry g;
  g.resolution = 0.2;
  g.width = 10;
  g.height = 10;
  return g;
}

TEST(OperatorConsole, ViewListsRobotsInTheWorldsOrderOpenAlertsVictimsAndTheAttendedCamera) {
  OperatorConsole dut_;
  dut_.on_world(30.0, 12.0, {"r2", "r1", "r3"});
  dut_.on_clock(SimTime::from_seconds(4.0));
  dut_.on_status(status("r1", 10, 0, Pose2D{1, 2, 0}));
  dut_.on_status(status("r2", 10, 0, Pose2D{3, 4, 0}));
  dut_.on_fleet("r2", false);
  dut_.on_fleet("r9", false);  // no status yet: not shown
  dut_.on_alert(1, alert(7, "r1"), false);
  dut_.on_alert(2, alert(8, "r2"), false);
  dut_.on_alert(3, alert(7, "r1"), true);  // resolved: leaves the view
  dut_.on_victim(1, RegistryRecord{5, Vec2{2, 2}, VictimLabel::kUnknown});
  dut_.on_victim(2, RegistryRecord{5, Vec2{2, 2}, VictimLabel::kReal});  // the same victim, relabelled
  dut_.on_frame("r1", 10, {Blob{}});
  dut_.on_frame("r2", 10, {Blob{}, Blob{}});

  const OperatorView v = dut_.view(0.2, "r2");
  EXPECT_EQ(v.now, SimTime::from_seconds(4.0));
  EXPECT_DOUBLE_EQ(v.arena_width, 30.0);
  EXPECT_DOUBLE_EQ(v.arena_height, 12.0);
  ASSERT_EQ(v.robots.size(), 2u) << "r3 has no status yet";
  EXPECT_EQ(v.robots[0].robot_id, "r2");
  EXPECT_FALSE(v.robots[0].online);
  EXPECT_EQ(v.robots[1].robot_id, "r1");
  EXPECT_TRUE(v.robots[1].online);
  ASSERT_EQ(v.open_alerts.size(), 1u);
  EXPECT_EQ(v.open_alerts[0].id, 8u);
  ASSERT_EQ(v.victims.size(), 1u);
  EXPECT_EQ(v.victims[0].label, VictimLabel::kReal);
  EXPECT_EQ(v.attended_blobs.size(), 2u);
  EXPECT_TRUE(dut_.view(0.2, "").attended_blobs.empty()) << "no robot attended, no camera";
  EXPECT_TRUE(v.obstacles.empty()) << "no map yet";
}

// The bridge judges online by its wall clock; in lockstep that made a decision depend on the
// machine's load (a robot shown offline in one run, not in the other), so a lockstep view takes
// every robot with its status of the tick as online. The control: in real time the flag counts.
TEST(OperatorConsole, InLockstepTheFleetStatesWallClockOnlineFlagIsNotPartOfTheView) {
  OperatorConsole lockstep(OperatorConsole::Lockstep{5, 2});
  OperatorConsole realtime;
  for (OperatorConsole* c : {&lockstep, &realtime}) {
    c->on_world(20.0, 20.0, {"r1", "r2"});
    c->on_status(status("r1", 5, 0));
    c->on_status(status("r2", 5, 0));
    c->on_fleet("r2", false);
  }
  const OperatorView l = lockstep.view(0.2, "");
  ASSERT_EQ(l.robots.size(), 2u);
  EXPECT_TRUE(l.robots[1].online) << "its status of the tick is here";
  const OperatorView r = realtime.view(0.2, "");
  ASSERT_EQ(r.robots.size(), 2u);
  EXPECT_FALSE(r.robots[1].online) << "real time: the bridge's fleet state says so";
}

TEST(OperatorConsole, ObstaclesAreTheCentresOfTheMapsGreyAndBlackCells) {
  OperatorConsole dut_;
  dut_.on_world(2.0, 2.0, {"r1"});
  dut_.on_map("bridge", 1, true, geometry(), 5, {0, 11}, {100, 100});
  const OperatorView v = dut_.view(0.2, "");
  ASSERT_EQ(v.obstacles.size(), 2u);
  EXPECT_NEAR(v.obstacles[0].x(), 0.1, 1e-9);
  EXPECT_NEAR(v.obstacles[0].y(), 0.1, 1e-9);
  EXPECT_NEAR(v.obstacles[1].x(), 0.3, 1e-9);
  EXPECT_NEAR(v.obstacles[1].y(), 0.3, 1e-9);
}

TEST(OperatorConsole, InRealTimeAFullSnapshotReplacesTheMapInLockstepItMerges) {
  OperatorConsole realtime;
  realtime.on_map("bridge", 1, true, geometry(), 5, {0}, {100});
  realtime.on_map("bridge", 2, true, geometry(), 6, {11}, {100});
  EXPECT_EQ(realtime.view(0.2, "").obstacles.size(), 1u) << "the bridge's second snapshot is the whole map";

  OperatorConsole lockstep(OperatorConsole::Lockstep{1, 1});
  lockstep.on_map("r1", 1, true, geometry(), 5, {0}, {100});
  lockstep.on_map("r2", 1, true, geometry(), 6, {11}, {100});
  EXPECT_EQ(lockstep.view(0.2, "").obstacles.size(), 2u) << "each robot's snapshot adds to the merged map";
}

TEST(OperatorConsole, WatchingAnotherRobotDropsTheFramesShownBefore) {
  OperatorConsole dut_;
  EXPECT_FALSE(dut_.watch("")) << "nobody watched, nobody to watch";
  EXPECT_TRUE(dut_.watch("r1"));
  dut_.on_frame("r1", 1, {Blob{}});
  EXPECT_FALSE(dut_.watch("r1"));
  EXPECT_EQ(dut_.view(0.2, "r1").attended_blobs.size(), 1u);
  EXPECT_TRUE(dut_.watch("r2"));
  EXPECT_TRUE(dut_.view(0.2, "r1").attended_blobs.empty());
}

TEST(OperatorConsole, RepliesAreCountedAndInLockstepTakenOnce) {
  OperatorConsole realtime;
  realtime.on_reply("c1", true);
  realtime.on_reply("c2", false);
  EXPECT_EQ(realtime.accepted(), 1u);
  EXPECT_EQ(realtime.rejected(), 1u);
  EXPECT_FALSE(realtime.take_reply("c1")) << "real time does not wait for replies";

  OperatorConsole lockstep(OperatorConsole::Lockstep{1, 1});
  EXPECT_FALSE(lockstep.take_reply("c1"));
  lockstep.on_reply("c1", false);
  lockstep.on_reply("c2", true);
  EXPECT_TRUE(lockstep.take_reply("c1"));
  EXPECT_FALSE(lockstep.take_reply("c1")) << "taken";
  lockstep.clear_replies();
  EXPECT_FALSE(lockstep.take_reply("c2")) << "a decision tick's replies are forgotten after it";
}

TEST(OperatorConsole, LockstepViewIsCompleteOnceEverythingOfTheTickArrived) {
  OperatorConsole dut_(OperatorConsole::Lockstep{5, 2});
  EXPECT_FALSE(OperatorConsole().view_complete(0, "")) << "real time has no complete views";
  dut_.on_world(20, 20, {"r1"});
  EXPECT_FALSE(dut_.view_complete(10, "r1"));
  dut_.on_status(status("r1", 10, 1));
  dut_.on_map("r1", 1, false, geometry(), 10, {0}, {100});
  dut_.on_frame("r1", 10, {});
  dut_.on_registry_progress({10, 2});
  dut_.on_victim(1, RegistryRecord{1, Vec2{1, 1}, VictimLabel::kUnknown});
  EXPECT_NE(dut_.view_missing(10, "r1").find("victim registry"), std::string::npos) << dut_.view_missing(10, "r1");
  dut_.on_victim_gone(2);
  EXPECT_NE(dut_.view_missing(10, "r1").find("alerts"), std::string::npos) << dut_.view_missing(10, "r1");
  dut_.on_alert_progress({10, 1});
  dut_.on_alert_gone(1);
  EXPECT_TRUE(dut_.view_complete(10, "r1")) << dut_.view_missing(10, "r1");
  EXPECT_TRUE(dut_.view_missing(10, "r1").empty());
}

TEST(DecisionTimer, FirstDecisionAtOnceThenEveryPeriodOfSimTime) {
  DecisionTimer dut_(0.5);
  EXPECT_TRUE(dut_.due(SimTime::from_seconds(3.0)));
  dut_.decided(SimTime::from_seconds(3.0));
  EXPECT_FALSE(dut_.due(SimTime::from_seconds(3.4)));
  EXPECT_TRUE(dut_.due(SimTime::from_seconds(3.5)));
}

TEST(LockstepRounds, DecisionTicksWaitsAndThrottledCounts) {
  LockstepRounds dut_(5, 2.0, 120.0);
  EXPECT_EQ(dut_.tick(), 0u);
  EXPECT_DOUBLE_EQ(dut_.view_wait_s(), 20.0) << "tick 0 waits for every service to start";
  dut_.next();
  EXPECT_EQ(dut_.tick(), 5u);
  EXPECT_DOUBLE_EQ(dut_.view_wait_s(), 120.0) << "a slow controller's status is waited for, as the sim waits for it";
  EXPECT_DOUBLE_EQ(dut_.reply_wait_s(), 120.0);
  std::vector<std::uint64_t> logged;
  for (int i = 0; i < 250; ++i)
    if (dut_.count_incomplete_view()) logged.push_back(dut_.incomplete_views());
  EXPECT_EQ(logged, (std::vector<std::uint64_t>{1, 100, 200}));
  EXPECT_TRUE(dut_.count_unanswered());
  EXPECT_FALSE(dut_.count_unanswered());
  EXPECT_EQ(dut_.unanswered(), 2u);
}

TEST(LockstepPeriod, DiffersWhenTheSimsOperatorTicksAreNotTheDecisionPeriod) {
  EXPECT_FALSE(lockstep_period_differs(10, 0.05, 0.5));
  EXPECT_TRUE(lockstep_period_differs(5, 0.05, 0.5));
}

}  // namespace
}  // namespace usar::trials
