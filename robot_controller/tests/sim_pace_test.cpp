// The sim's measured pace and the stale-sensor watch on it (SimPace, StaleWatch), without DDS:
// a sim that runs slower than real time is not stale sensors; one that stops, or a robot whose
// frames stop while the others' come, is.
#include <gtest/gtest.h>

#include "robot_controller/core/frame_watch.h"
#include "robot_controller/core/sim_pace.h"

namespace usar::controller {
namespace {

using Clock = SimPace::Clock;
constexpr double kTimeout = 0.3;  // controller.sensor_timeout_s's default, sim seconds
constexpr double kTick = 0.1;     // sim.clock.tick_s

Clock::time_point at(double s) {
  return Clock::time_point{} + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

/// Frames of one tick every `wall_per_tick` wall seconds, ticks `from`..`to` (exclusive).
void run_sim(SimPace& pace, StaleWatch* robot, int from, int to, double wall_per_tick, double wall0 = 0.0) {
  for (int k = from; k < to; ++k) {
    const double wall = wall0 + (k - from) * wall_per_tick;
    pace.frame(SimTime::from_seconds(k * kTick), at(wall));
    if (robot) robot->frame(at(wall));
  }
}

TEST(SimPaceTest, TheNominalSpeedUntilAWindowIsMeasured) {
  SimPace dut_(1.0);
  EXPECT_DOUBLE_EQ(dut_.rate(), 1.0);
  run_sim(dut_, nullptr, 0, 5, 0.1);  // 0.4 s of wall time: no whole window yet
  EXPECT_DOUBLE_EQ(dut_.rate(), 1.0);
  EXPECT_DOUBLE_EQ(SimPace(4.0).rate(), 4.0);
  EXPECT_DOUBLE_EQ(SimPace(0.0).rate(), 1.0) << "no speed: real time";
}

TEST(SimPaceTest, ASimAtRealTimeMeasuresOne) {
  SimPace dut_(1.0);
  run_sim(dut_, nullptr, 0, 60, 0.1);
  EXPECT_NEAR(dut_.rate(), 1.0, 1e-9);
}

TEST(SimPaceTest, ASlowSimMeasuresItsRateAndNeverMoreThanTheNominal) {
  SimPace slow(1.0);
  run_sim(slow, nullptr, 0, 10, 1.25);  // 0.08x real time (1,000 robots on a loaded machine)
  EXPECT_NEAR(slow.rate(), 0.08, 1e-9);
  SimPace sprint(1.0);
  run_sim(sprint, nullptr, 0, 200, 0.01);  // ahead of real time (catching up): the nominal
  EXPECT_DOUBLE_EQ(sprint.rate(), 1.0);
  SimPace crawl(1.0);
  run_sim(crawl, nullptr, 0, 4, 30.0);  // 0.003x: the floor
  EXPECT_DOUBLE_EQ(crawl.rate(), SimPace::kMinFraction);
}

TEST(SimPaceTest, ANewRunStartsFromTheNominalSpeed) {
  SimPace dut_(1.0);
  run_sim(dut_, nullptr, 0, 10, 1.25);
  ASSERT_LT(dut_.rate(), 0.1);
  dut_.frame(SimTime::from_seconds(0.0), at(20.0));  // the tick went back
  EXPECT_DOUBLE_EQ(dut_.rate(), 1.0);
}

// The control case: at real time a robot silent for longer than the timeout is stale, as before.
TEST(SimPaceTest, AtRealTimeASilentRobotIsStale) {
  SimPace pace(1.0);
  StaleWatch robot;
  run_sim(pace, &robot, 0, 30, 0.1);  // last frame at 2.9 s
  const double age = robot.age(at(2.9 + 0.35), pace.rate());
  EXPECT_NEAR(age, 0.35, 1e-6);
  EXPECT_EQ(robot.check(age, kTimeout, at(3.25)), StaleWatch::Verdict::kFirstStop);
}

// A sim at 0.08x: 1.25 s of wall time between two ticks is 0.1 s of sim time, not a stale robot.
// With the nominal speed (before) every robot was stopped 0.3 s after each of its frames, until
// the next: its tick's command was overwritten by a stop before the sim's next step read it.
TEST(SimPaceTest, ASlowSimsRobotsAreNotStaleBetweenItsTicks) {
  SimPace pace(1.0);
  StaleWatch robot;
  run_sim(pace, &robot, 0, 10, 1.25);  // last frame at 11.25 s; the next would come at 12.5 s
  StaleWatch before = robot;           // the same watch, judged with the nominal speed (before)
  for (const double after : {0.35, 0.6, 1.2}) {
    const double wall = 11.25 + after;
    EXPECT_EQ(robot.check(robot.age(at(wall), pace.rate()), kTimeout, at(wall)), StaleWatch::Verdict::kFresh)
        << after << " s after the last frame";
  }
  EXPECT_EQ(before.check(before.age(at(11.6), 1.0), kTimeout, at(11.6)), StaleWatch::Verdict::kFirstStop)
      << "the control case: the nominal speed took the slow sim's robots for stale";
}

// A slow sim that stops: its robots are stopped once sensor_timeout_s of sim time has passed at
// the measured pace (0.3 / 0.08 = 3.75 s of wall time), not never.
TEST(SimPaceTest, ASlowSimThatStopsIsNoticed) {
  SimPace pace(1.0);
  StaleWatch robot;
  run_sim(pace, &robot, 0, 10, 1.25);  // last frame at 11.25 s, then nothing
  EXPECT_EQ(robot.check(robot.age(at(11.25 + 3.5), pace.rate()), kTimeout, at(14.75)), StaleWatch::Verdict::kFresh);
  EXPECT_EQ(robot.check(robot.age(at(11.25 + 3.8), pace.rate()), kTimeout, at(15.05)), StaleWatch::Verdict::kFirstStop);
}

// One robot's frames stop while the sim (the others' frames) goes on at real time: stale as before.
TEST(SimPaceTest, ARobotWhoseFramesStopWhileOthersComeIsStale) {
  SimPace pace(1.0);
  StaleWatch lost, fine;
  run_sim(pace, &lost, 0, 30, 0.1);  // both robots to 2.9 s
  run_sim(pace, &fine, 30, 60, 0.1, 3.0);  // only `fine` from then on
  EXPECT_NEAR(pace.rate(), 1.0, 0.05);
  EXPECT_EQ(fine.check(fine.age(at(5.95), pace.rate()), kTimeout, at(5.95)), StaleWatch::Verdict::kFresh);
  EXPECT_EQ(lost.check(lost.age(at(5.95), pace.rate()), kTimeout, at(5.95)), StaleWatch::Verdict::kFirstStop);
}

}  // namespace
}  // namespace usar::controller
