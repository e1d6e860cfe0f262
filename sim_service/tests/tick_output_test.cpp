// What goes into a tick's output (sim_service/core/tick_output.h), without DDS: each robot's
// actuator state routed per robot, into the batch, or both as sim.publish.robot_states says
// (per robot in lockstep whatever it says), only when due; a deadline lapse always; the clock.
#include <gtest/gtest.h>

#include "sim_service/core/tick_output.h"

namespace usar::sim {
namespace {

constexpr StateRoute kNowhere{false, false};
constexpr StateRoute kPerRobot{true, false};
constexpr StateRoute kBatch{false, true};
constexpr StateRoute kBoth{true, true};

SimConfig config(RobotStatesStream stream, ClockMode mode = ClockMode::kRealTime, int state_every = 1,
                 bool on_change = true) {
  SimConfig c;
  c.clock.mode = mode;
  c.publish.robot_states = stream;
  c.publish.state_every_ticks = state_every;
  c.publish.state_on_change = on_change;
  return c;
}

TEST(TickOutputTest, EachModeRoutesADueStateToItsStreams) {
  const struct {
    RobotStatesStream stream;
    StateRoute route;
  } cases[] = {{RobotStatesStream::kPerRobot, kPerRobot},
               {RobotStatesStream::kBatch, kBatch},
               {RobotStatesStream::kBoth, kBoth}};
  for (const auto& c : cases) {
    TickOutput dut_(config(c.stream), 2);
    EXPECT_EQ(dut_.per_robot(), c.route.per_robot);
    EXPECT_EQ(dut_.batched(), c.route.batch);
    for (Tick t = 0; t < 3; ++t)
      for (std::size_t r = 0; r < 2; ++r) EXPECT_EQ(dut_.state(r, t, ActuatorState{}), c.route) << t << " " << r;
    EXPECT_EQ(dut_.lapse(), c.route);
  }
}

TEST(TickOutputTest, LockstepIsPerRobotWhateverTheProfileSays) {
  for (const auto stream : {RobotStatesStream::kPerRobot, RobotStatesStream::kBatch, RobotStatesStream::kBoth}) {
    TickOutput dut_(config(stream, ClockMode::kLockstep), 1);
    EXPECT_TRUE(dut_.per_robot());
    EXPECT_FALSE(dut_.batched());
    EXPECT_EQ(dut_.state(0, 0, ActuatorState{}), kPerRobot);
    EXPECT_EQ(dut_.lapse(), kPerRobot);
  }
}

TEST(TickOutputTest, AStateNotDueGoesNowhereAndAChangeIsDueAtOnce) {
  TickOutput dut_(config(RobotStatesStream::kBoth, ClockMode::kRealTime, 5), 2);
  ActuatorState a;
  EXPECT_EQ(dut_.state(0, 0, a), kBoth);  // tick 0: its period, and the first state it sees
  EXPECT_EQ(dut_.state(1, 0, a), kBoth);
  EXPECT_EQ(dut_.state(0, 1, a), kNowhere);
  EXPECT_EQ(dut_.state(0, 4, a), kNowhere);
  a.safe_stopped = true;
  a.stop_reason = "no command for 0.5 s";
  EXPECT_EQ(dut_.state(0, 4, a), kBoth) << "a safe stop is never reported late";
  EXPECT_EQ(dut_.state(1, 4, ActuatorState{}), kNowhere) << "robot 1 did not change";
  EXPECT_EQ(dut_.state(0, 5, a), kBoth);
  EXPECT_EQ(dut_.lapse(), kBoth) << "a lapse is reported whatever the period";
}

TEST(TickOutputTest, WithoutOnChangeOnlyThePeriodCounts) {
  TickOutput dut_(config(RobotStatesStream::kPerRobot, ClockMode::kRealTime, 5, false), 1);
  ActuatorState a;
  EXPECT_EQ(dut_.state(0, 0, a), kPerRobot);
  a.refused = 1;
  EXPECT_EQ(dut_.state(0, 3, a), kNowhere);
  EXPECT_EQ(dut_.state(0, 10, a), kPerRobot);
}

TEST(TickOutputTest, TheClockGoesOutByItsPeriodAndWhenTheTimeoutCountChanges) {
  SimConfig c = config(RobotStatesStream::kPerRobot);
  c.publish.clock_every_ticks = 5;
  TickOutput dut_(c, 1);
  EXPECT_TRUE(dut_.clock(0, 0));
  EXPECT_FALSE(dut_.clock(1, 0));
  EXPECT_TRUE(dut_.clock(2, 1)) << "a new lockstep timeout is news";
  EXPECT_FALSE(dut_.clock(3, 1));
  EXPECT_TRUE(dut_.clock(5, 1));
}

}  // namespace
}  // namespace usar::sim
