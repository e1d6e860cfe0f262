// What the node decides about a robot's sensor frames (frame order, stale frames) and the
// lockstep registry wait's budget, without DDS.
#include <gtest/gtest.h>

#include "robot_controller/core/frame_watch.h"
#include "robot_controller/core/registry_wait.h"

namespace usar::controller {
namespace {

using Clock = StaleWatch::Clock;

Clock::time_point at(double s) {
  return Clock::time_point{} + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

TEST(FrameOrderTest, TheFirstFrameAndLaterTicksRun) {
  EXPECT_EQ(frame_order(false, 0, 0), FrameOrder::kNext);
  EXPECT_EQ(frame_order(false, 7, 3), FrameOrder::kNext);  // nothing answered yet: whatever came last
  EXPECT_EQ(frame_order(true, 4, 5), FrameOrder::kNext);
  EXPECT_EQ(frame_order(true, 4, 9), FrameOrder::kNext);  // a skipped tick is still the next one
}

TEST(FrameOrderTest, TheSameTickIsARepeatAndAnEarlierOneANewRun) {
  EXPECT_EQ(frame_order(true, 0, 0), FrameOrder::kRepeat);
  EXPECT_EQ(frame_order(true, 12, 12), FrameOrder::kRepeat);
  EXPECT_EQ(frame_order(true, 12, 0), FrameOrder::kNewRun);
  EXPECT_EQ(frame_order(true, 12, 11), FrameOrder::kNewRun);
}

TEST(StaleWatchTest, AgeIsSimSecondsSinceTheLastFrame) {
  StaleWatch dut_;
  EXPECT_FALSE(dut_.frame(at(10.0)));
  EXPECT_DOUBLE_EQ(dut_.age(at(10.5), 1.0), 0.5);
  EXPECT_DOUBLE_EQ(dut_.age(at(10.5), 4.0), 2.0);
}

TEST(StaleWatchTest, YoungFramesAreFresh) {
  StaleWatch dut_;
  dut_.frame(at(0.0));
  EXPECT_EQ(dut_.check(0.49, 0.5, at(0.49)), StaleWatch::Verdict::kFresh);
}

TEST(StaleWatchTest, AStaleRobotStopsOnceThenEveryRepeatPeriodUntilFramesReturn) {
  StaleWatch dut_;
  dut_.frame(at(0.0));
  EXPECT_EQ(dut_.check(0.5, 0.5, at(0.5)), StaleWatch::Verdict::kFirstStop);  // the timeout itself is stale
  EXPECT_EQ(dut_.check(0.55, 0.5, at(0.55)), StaleWatch::Verdict::kQuiet);
  EXPECT_EQ(dut_.check(0.599, 0.5, at(0.599)), StaleWatch::Verdict::kQuiet);
  EXPECT_EQ(dut_.check(0.6, 0.5, at(0.6)), StaleWatch::Verdict::kStop);
  EXPECT_EQ(dut_.check(0.65, 0.5, at(0.65)), StaleWatch::Verdict::kQuiet);
  EXPECT_TRUE(dut_.frame(at(0.7)));  // back
  EXPECT_FALSE(dut_.frame(at(0.75)));
  EXPECT_EQ(dut_.check(0.01, 0.5, at(0.76)), StaleWatch::Verdict::kFresh);
  // Stale again: a first stop again (said once more).
  EXPECT_EQ(dut_.check(0.5, 0.5, at(1.25)), StaleWatch::Verdict::kFirstStop);
}

TEST(StaleStopTest, StopsWithAReasonThatNamesAgeTimeoutAndDeadline) {
  TickOutput last;
  last.tick = 42;
  last.command = {0.3, 0.1};
  last.blended = ActionVector::components(1.0, 0.5);
  last.notes.push_back({});
  const TickOutput stop = stale_stop(last, 1.234, 0.5, false);
  EXPECT_EQ(stop.tick, 42u);
  EXPECT_EQ(stop.command.linear, 0.0);
  EXPECT_EQ(stop.command.angular, 0.0);
  EXPECT_EQ(stop.blended.magnitude(), 0.0);
  EXPECT_TRUE(stop.notes.empty());
  EXPECT_EQ(stop.stop_reason, "sensor data stale: no frame for 1.23 s (timeout 0.50 s): stopped until frames return");
  EXPECT_EQ(stale_stop(last, 1.0, 0.5, true).stop_reason,
            "sensor data stale: no frame for 1.00 s (timeout 0.50 s, DDS deadline missed): stopped until frames "
            "return");
}

TEST(RegistryWaitBudgetTest, TheFirstTicksHaveNothingDue) {
  RegistryWaitBudget dut_;
  EXPECT_FALSE(dut_.applies(0));
  EXPECT_FALSE(dut_.applies(lockstep::kRegistryDelayTicks - 1));
  EXPECT_TRUE(dut_.applies(lockstep::kRegistryDelayTicks));
}

TEST(RegistryWaitBudgetTest, GivesUpForTheRunAfterEnoughTimeoutsAndLogsFirstEveryHundredthAndLast) {
  RegistryWaitBudget dut_;
  const Tick t = lockstep::kRegistryDelayTicks + 5;
  for (int i = 1; i <= kRegistryWaitGiveUp; ++i) {
    ASSERT_TRUE(dut_.applies(t)) << i;
    dut_.waiting();
    const RegistryWaitBudget::Timeout out = dut_.timed_out();
    EXPECT_EQ(out.give_up, i == kRegistryWaitGiveUp) << i;
    EXPECT_EQ(out.log, i == 1 || i == kRegistryWaitGiveUp) << i;
  }
  EXPECT_FALSE(dut_.applies(t));
  EXPECT_EQ(dut_.waits(), static_cast<std::uint64_t>(kRegistryWaitGiveUp));
  EXPECT_EQ(dut_.timeouts(), static_cast<std::uint64_t>(kRegistryWaitGiveUp));
  // A new run waits again; the totals go on, and every 100th timeout of them is logged.
  dut_.new_run();
  EXPECT_TRUE(dut_.applies(t));
  for (int i = kRegistryWaitGiveUp + 1; i <= 100; ++i) {
    const RegistryWaitBudget::Timeout out = dut_.timed_out();
    if (out.give_up) dut_.new_run();
    EXPECT_EQ(out.log, i == 100 || out.give_up) << i;
  }
}

}  // namespace
}  // namespace usar::controller
