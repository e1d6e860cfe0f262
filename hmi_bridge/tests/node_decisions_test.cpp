// The decisions the bridge node makes on its periodic thread and at its WebSocket gate, tested
// without DDS or sockets (periodic_schedule.h, client_topics.h, FleetView::viz, ros_occupancy).
#include <gtest/gtest.h>

#include <chrono>

#include "hmi_bridge/core/client_topics.h"
#include "hmi_bridge/core/fleet_view.h"
#include "hmi_bridge/core/merged_map.h"
#include "hmi_bridge/core/periodic_schedule.h"

namespace usar::bridge {
namespace {

using namespace std::chrono_literals;

TEST(PeriodicWork, CadencesInIterationsOf50ms) {
  int fleet = 0, interactions = 0, scene = 0, tf = 0, time = 0, map = 0, image = 0;
  for (std::uint64_t i = 1; i <= 200; ++i) {  // 10 s
    const PeriodicWork w = periodic_work(i, 2.0);
    fleet += w.fleet;
    interactions += w.interactions;
    scene += w.scene;
    tf += w.tf;
    time += w.time;
    map += w.merged_map;
    image += w.map_image;
    EXPECT_TRUE(!w.map_image || w.merged_map) << "the map images go out with the merged map, iteration " << i;
  }
  EXPECT_EQ(fleet, 20) << "2 Hz";
  EXPECT_EQ(interactions, 20) << "2 Hz";
  EXPECT_EQ(scene, 50) << "5 Hz";
  EXPECT_EQ(tf, 100) << "10 Hz";
  EXPECT_EQ(time, 100) << "10 Hz";
  EXPECT_EQ(map, 50) << "5 Hz";
  EXPECT_EQ(image, 10) << "1 Hz";
}

TEST(PeriodicWork, FleetRateIsCappedAtEveryIteration) {
  for (double hz : {20.0, 50.0, 1000.0})
    for (std::uint64_t i = 1; i <= 10; ++i) EXPECT_TRUE(periodic_work(i, hz).fleet) << hz << " Hz, iteration " << i;
  EXPECT_TRUE(periodic_work(40, 0.5).fleet);
  EXPECT_FALSE(periodic_work(20, 0.5).fleet) << "0.5 Hz: every 40th iteration";
  EXPECT_TRUE(periodic_work(3, 6.0).fleet) << "6 Hz: every 3rd (20 / 6 rounds down)";
}

TEST(LockstepIterations, RunsEveryStepTheSimClockPassed) {
  EXPECT_EQ(lockstep_iterations(0.0, 0).to, 0u);
  const auto r = lockstep_iterations(0.5, 3);
  EXPECT_EQ(r.from, 3u);
  EXPECT_EQ(r.to, 10u);
  EXPECT_EQ(lockstep_iterations(0.15, 0).to, 3u) << "0.15 / 0.05 is 2.9999...: counted as 3";
  EXPECT_EQ(lockstep_iterations(-1.0, 0).to, 0u) << "a negative clock runs nothing";
}

TEST(LockstepIterations, CatchesUpAtMostOneSecond) {
  const auto r = lockstep_iterations(100.0, 5);
  EXPECT_EQ(r.to, 2000u);
  EXPECT_EQ(r.from, 1980u) << "20 iterations: 1 s of sim time";
}

TEST(LockstepIterations, NeverGoesBack) {
  const auto r = lockstep_iterations(0.1, 10);
  EXPECT_EQ(r.from, 10u);
  EXPECT_EQ(r.to, 10u) << "a clock behind the iterations already run runs nothing";
}

// The reply deadlines are not the pass's: the loop checks them on every pass (bridge_node.cpp;
// reply_wait_test.cpp, AControllerKilledWhileTheSimIsHeldIsAnsweredWithinTheTimeoutOfWallTime).
TEST(PeriodicPass, LockstepRunsTheIterationsSimTimeMovedAndNoneWhileTheSimIsHeld) {
  const PeriodicPass moved = periodic_pass(true, 0.5, 3);
  EXPECT_EQ(moved.iterations.from, 3u);
  EXPECT_EQ(moved.iterations.to, 10u);
  const PeriodicPass held = periodic_pass(true, 0.5, 10);
  EXPECT_EQ(held.iterations.from, held.iterations.to) << "the sim did not move: no periodic work";
}

TEST(PeriodicPass, RealTimeRunsOneIterationPerPass) {
  const PeriodicPass p = periodic_pass(false, 123.0, 7);
  EXPECT_EQ(p.iterations.from, 7u);
  EXPECT_EQ(p.iterations.to, 8u) << "the sim time is not used";
}

TEST(FullSnapshot, DueOncePeriodHasPassed) {
  EXPECT_FALSE(full_snapshot_due(4999ms, 5.0));
  EXPECT_TRUE(full_snapshot_due(5000ms, 5.0));
  EXPECT_TRUE(full_snapshot_due(0ms, 0.0)) << "period 0: every publication is a snapshot";
}

TEST(StaleReleases, ReportedFirstThenEveryHundredth) {
  EXPECT_TRUE(report_stale_release(1));
  EXPECT_FALSE(report_stale_release(2));
  EXPECT_FALSE(report_stale_release(99));
  EXPECT_TRUE(report_stale_release(100));
  EXPECT_TRUE(report_stale_release(300));
}

TEST(ClientTopics, OperatorTopicsInAnyEncoding) {
  for (const char* enc : {"json", "cdr"}) {
    const auto t = classify_client_topic("rt/usar/operator/joystick", enc);
    ASSERT_TRUE(std::holds_alternative<OperatorTopic>(t)) << enc;
    EXPECT_EQ(std::get<OperatorTopic>(t).kind, CommandKind::kJoystick);
  }
  EXPECT_EQ(operator_kind("rt/usar/operator/alert"), CommandKind::kAlert);
  EXPECT_EQ(operator_kind("rt/usar/operator/label"), CommandKind::kLabel);
  EXPECT_FALSE(operator_kind("rt/usar/operator/nothing"));
}

TEST(ClientTopics, OtherTopicsTakeJsonOnlyAndAreNotCountedOtherwise) {
  const auto t = classify_client_topic("/robot_1/cmd_vel", "cdr");
  ASSERT_TRUE(std::holds_alternative<RefusedTopic>(t));
  EXPECT_FALSE(std::get<RefusedTopic>(t).counted);
  EXPECT_EQ(std::get<RefusedTopic>(t).status, "topic '/robot_1/cmd_vel' accepts JSON only");
}

TEST(ClientTopics, TwistOnEitherNameOfARobotsCmdVel) {
  for (const char* topic : {"/robot_2/cmd_vel", "rt/robot_2/cmd_vel"}) {
    const auto t = classify_client_topic(topic, "json");
    ASSERT_TRUE(std::holds_alternative<TwistTopic>(t)) << topic;
    EXPECT_EQ(std::get<TwistTopic>(t).robot, "robot_2") << topic;
  }
  for (const char* topic : {"/a/b/cmd_vel", "rt//cmd_vel", "/cmd_vel", "rt/robot-2/cmd_vel"})
    EXPECT_FALSE(std::holds_alternative<TwistTopic>(classify_client_topic(topic, "json"))) << topic;
}

TEST(ClientTopics, GoalPoseTopics) {
  for (const char* topic : {"/goal_pose", "/move_base_simple/goal", "rt/goal_pose"})
    EXPECT_TRUE(std::holds_alternative<GoalPoseTopic>(classify_client_topic(topic, "json"))) << topic;
}

TEST(ClientTopics, AnyOtherTopicIsACountedRefusalThatSaysWhatIsAccepted) {
  const auto t = classify_client_topic("/viz/scene", "json");
  ASSERT_TRUE(std::holds_alternative<RefusedTopic>(t));
  EXPECT_TRUE(std::get<RefusedTopic>(t).counted);
  EXPECT_EQ(std::get<RefusedTopic>(t).status,
            "message on '/viz/scene' refused: topic '/viz/scene' does not accept client messages (accepted: the "
            "operator topics, /<robot>/cmd_vel, /goal_pose)");
}

TEST(ClientTopics, OversizedMessagesNameTheirSizeAndTheLimit) {
  EXPECT_FALSE(oversized_message("t", 100, 100));
  EXPECT_EQ(oversized_message("t", 101, 100), "message on 't' is 101 bytes; at most 100 allowed");
}

TEST(FleetViewViz, RobotsWithAStatusMarkedControlledAndOffline) {
  FleetView f;
  const auto t0 = std::chrono::steady_clock::now();
  RobotStatus a;
  a.robot_id = "robot_1";
  RobotStatus b;
  b.robot_id = "robot_2";
  f.update_status(a, t0);
  f.update_status(b, t0 + 3s);
  f.update_attention("robot_3", Attention::kNeedsAttention, "no status yet", 1);
  f.update_attention("robot_2", Attention::kNeedsAttention, "stuck", 1);
  const auto v = f.viz(t0 + 3s, "robot_1");
  ASSERT_EQ(v.size(), 2u) << "robot_3 has no status";
  EXPECT_EQ(v[0].robot_id, "robot_1");
  EXPECT_TRUE(v[0].controlled);
  EXPECT_TRUE(v[0].offline) << "its status is older than kStatusTimeout";
  EXPECT_FALSE(v[0].needs_attention);
  EXPECT_FALSE(v[1].controlled);
  EXPECT_FALSE(v[1].offline);
  EXPECT_TRUE(v[1].needs_attention);
  f.update_attention("robot_2", Attention::kOffline, "", 0);
  EXPECT_TRUE(f.viz(t0 + 3s, "")[1].offline) << "offline by attention";
}

TEST(RosOccupancy, DisplayClassesAsRos2Values) {
  EXPECT_EQ(ros_occupancy(0), -1);
  EXPECT_EQ(ros_occupancy(1), 50);
  EXPECT_EQ(ros_occupancy(2), 100);
}

}  // namespace
}  // namespace usar::bridge
