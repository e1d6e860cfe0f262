#include <gtest/gtest.h>

#include "trials/core/operator_load.h"
#include "trials/core/sample_stats.h"

namespace usar::trials {
namespace {

using bridge::CommandHeader;

SimTime at(double s) { return SimTime::from_seconds(s); }
CommandHeader to(const std::string& robot) { return CommandHeader{"c", "op", robot}; }
template <class C>
C command_to(const std::string& robot) {
  C c;
  c.h = to(robot);
  return c;
}

class OperatorLoadTest : public ::testing::Test {
 protected:
  OperatorLoad dut_{OperatorLoad::Params{}, {"r1", "r2"}};
};

TEST_F(OperatorLoadTest, AlertsWaitUntilACommandToTheirRobotOrUntilTheyClear) {
  // r1 stuck (raised 9.5 s), r2 confused (raised 20 s), r2 victim_spotted (not a help alert).
  dut_.on_look(at(10), {{1, "r1", "stuck", at(9.5)}});
  dut_.on_command(at(11), bridge::SelectCommand{to("r1")});  // attention is not a command to the robot
  dut_.on_command(at(11), bridge::LabelCommand{to("r1"), 3, VictimLabel::kReal});
  dut_.on_command(at(12), bridge::JoystickCommand{to("r1"), -0.5, 0.0, false});  // answers alert 1: 2.5 s
  dut_.on_command(at(12.5), bridge::JoystickCommand{to("r1"), -0.5, 0.0, false});  // the same gesture held
  dut_.on_look(at(20.5), {{1, "r1", "stuck", at(9.5)}, {2, "r2", "confused", at(20)}, {3, "r2", "victim_spotted", at(20)}});
  dut_.on_command(at(25), command_to<bridge::WaypointCommand>("r1"));  // r1 is not r2: alert 2 keeps waiting
  dut_.on_look(at(30), {{3, "r2", "victim_spotted", at(20)}});  // alert 2 cleared: 10 s
  dut_.on_look(at(40), {{4, "r2", "stuck", at(40)}});          // still waiting at the end
  dut_.on_command(at(100), command_to<bridge::ModeCommand>("r1"));
  const OperatorLoadSummary s = dut_.summary(at(120));
  EXPECT_EQ(s.help_alerts, 3u);
  EXPECT_EQ(s.answered, 1u);
  EXPECT_EQ(s.cleared_first, 1u);
  EXPECT_EQ(s.open_at_end, 1u);
  EXPECT_DOUBLE_EQ(s.wait_median_s, 6.25);           // of 2.5 and 10
  EXPECT_NEAR(s.wait_p90_s, 2.5 + 0.9 * 7.5, 1e-9);  // interpolated
  // r1: 0 -> 12, (12.5) -> 25, 25 -> 100, 100 -> 120; r2: never commanded, 0 -> 120.
  EXPECT_NEAR(s.neglect_mean_s, (12.0 + 12.5 + 75.0 + 20.0 + 120.0) / 5.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.neglect_max_s, 120.0);
}

TEST_F(OperatorLoadTest, ACommandAnswersEveryWaitingAlertOfItsRobotOnly) {
  dut_.on_look(at(5), {{1, "r1", "stuck", at(4)}, {2, "r1", "confused", at(5)}, {3, "r2", "stuck", at(5)}});
  dut_.on_command(at(7), command_to<bridge::BehaviourCommand>("r1"));
  const OperatorLoadSummary s = dut_.summary(at(10));
  EXPECT_EQ(s.answered, 2u);
  EXPECT_EQ(s.open_at_end, 1u) << "r2's alert was not answered by a command to r1";
  EXPECT_DOUBLE_EQ(s.wait_median_s, 2.5);  // 3 and 2
}

TEST_F(OperatorLoadTest, WithoutCommandsEveryRobotIsNeglectedForTheWholeTrial) {
  dut_.on_look(at(1), {});
  const OperatorLoadSummary s = dut_.summary(at(600));
  EXPECT_EQ(s.help_alerts, 0u);
  EXPECT_DOUBLE_EQ(s.wait_median_s, 0.0);
  EXPECT_DOUBLE_EQ(s.neglect_mean_s, 600.0);
  EXPECT_DOUBLE_EQ(s.neglect_max_s, 600.0);
}

// The operator looks on for a tick or two after the trial's end until it is stopped: what it saw
// or sent then does not count, however many ticks it got (the control: the same events with the
// end after them do count).
TEST_F(OperatorLoadTest, LooksAndCommandsAfterTheEndDoNotCount) {
  auto feed = [](OperatorLoad& d) {
    d.on_look(at(10), {{1, "r1", "stuck", at(9)}, {2, "r2", "confused", at(10)}});
    d.on_command(at(20), command_to<bridge::WaypointCommand>("r1"));  // answers alert 1 at 20 s
    d.on_command(at(60.1), command_to<bridge::WaypointCommand>("r2"));  // after the end: answers nothing
    d.on_look(at(60.2), {});                                           // after the end: clears nothing
    d.on_command(at(60.3), command_to<bridge::JoystickCommand>("r1"));  // after the end: closes no stretch
  };
  feed(dut_);
  const OperatorLoadSummary s = dut_.summary(at(60));
  EXPECT_EQ(s.help_alerts, 2u);
  EXPECT_EQ(s.answered, 1u);
  EXPECT_EQ(s.cleared_first, 0u);
  EXPECT_EQ(s.open_at_end, 1u) << "alert 2 was open at the end";
  EXPECT_DOUBLE_EQ(s.wait_median_s, 11.0);
  // r1: 0 -> 20, 20 -> 60; r2: 0 -> 60.
  EXPECT_NEAR(s.neglect_mean_s, (20.0 + 40.0 + 60.0) / 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.neglect_max_s, 60.0);

  OperatorLoad later{OperatorLoad::Params{}, {"r1", "r2"}};
  feed(later);
  const OperatorLoadSummary c = later.summary(at(61));
  EXPECT_EQ(c.answered, 2u) << "the control: with the end after them, the same events count";
  EXPECT_EQ(c.open_at_end, 0u);
}

TEST(SampleStats, QuantileInterpolatesBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile({}, 0.9), 0.0);
  EXPECT_DOUBLE_EQ(quantile({4.0}, 0.9), 4.0);
  EXPECT_DOUBLE_EQ(quantile({3.0, 1.0, 2.0}, 0.5), median({3.0, 1.0, 2.0}));
  EXPECT_DOUBLE_EQ(quantile({10.0, 0.0, 5.0, 20.0, 15.0}, 0.9), 18.0);  // position 3.6 of 0..4
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0}, 1.0), 2.0);
}

}  // namespace
}  // namespace usar::trials
