// The launcher's restart policy without processes: the backoff schedule, the
// budget per sliding window, and which services end the run past the budget.
#include "launcher/core/restart_policy.h"

#include <gtest/gtest.h>

namespace usar::launch {
namespace {

ExitCause killed(int sig) { return {false, 0, sig}; }
ExitCause exit_code(int code) { return {true, code, 0}; }

RestartConfig config(int max_restarts, double window_s) {
  RestartConfig c;
  c.initial_backoff_s = 0.5;
  c.backoff_factor = 2.0;
  c.max_backoff_s = 3.0;
  c.max_restarts = max_restarts;
  c.window_s = window_s;
  return c;
}

// A peer that announces an identity and never answers its handshake (an outsider can) makes a
// secure service exit with code 75 every handshake_timeout_s: that must never spend the crash
// budget nor end the run; past max_handshake_restarts with that peer the service runs on with
// that peer's stalls ignored.
TEST(RestartPolicy, StalledHandshakesNeverEndTheRunAndPastTheirBudgetThePeerIsIgnored) {
  RestartConfig c = config(2, 300);
  c.max_handshake_restarts = 3;
  RestartPolicy dut_(c);
  const StalledPeer outsider{"db.1a.00.01", "hostile_operator_alice"};
  double t = 0;
  for (int n = 1; n <= 10; ++n) {
    const Decision d = dut_.on_death("hmi", ServiceRole::kBridge, exit_code(kHandshakeRestartCode), t += 1, outsider);
    ASSERT_EQ(d.verdict, Verdict::kRestart) << n << ": " << d.reason;
    EXPECT_EQ(d.ignore_peer, n > 3 ? outsider.key : "") << n;
    EXPECT_FALSE(d.handshake_watch_off) << n;
    EXPECT_DOUBLE_EQ(d.delay_s, 0.5) << n;
    EXPECT_NE(d.reason.find("stalled DDS Security handshake"), std::string::npos) << d.reason;
    EXPECT_NE(d.reason.find("'hostile_operator_alice' (db.1a.00.01)"), std::string::npos) << d.reason;
    // Said once, when the bound is passed.
    EXPECT_EQ(d.reason.find("that peer's stalls ignored from now on") != std::string::npos, n == 4) << d.reason;
  }
  // The crash budget is untouched: two crashes are still restarted, the third ends the run.
  EXPECT_EQ(dut_.on_death("hmi", ServiceRole::kBridge, killed(9), t += 1).verdict, Verdict::kRestart);
  EXPECT_EQ(dut_.on_death("hmi", ServiceRole::kBridge, killed(9), t += 1).verdict, Verdict::kRestart);
  EXPECT_EQ(dut_.on_death("hmi", ServiceRole::kBridge, killed(9), t += 1).verdict, Verdict::kStopAll);
}

// The bound is per peer (issue 18, stop 26's open defect): an outsider that used up its budget
// with robot_1 does not spend the budget of robot_1's stalls with the sim, nor another service's.
TEST(RestartPolicy, TheHandshakeBoundIsPerPeerAndPerService) {
  RestartConfig c = config(2, 300);
  c.max_handshake_restarts = 3;
  RestartPolicy dut_(c);
  const StalledPeer outsider{"db.1a.00.01", "hostile_operator_alice"}, sim{"8c.4e.00.02", "usar_sim"};
  double t = 0;
  for (int n = 1; n <= 4; ++n)
    dut_.on_death("robot_1", ServiceRole::kController, exit_code(kHandshakeRestartCode), t += 1, outsider);
  for (int n = 1; n <= 4; ++n) {
    const Decision d =
        dut_.on_death("robot_1", ServiceRole::kController, exit_code(kHandshakeRestartCode), t += 1, sim);
    ASSERT_EQ(d.verdict, Verdict::kRestart) << d.reason;
    EXPECT_EQ(d.ignore_peer, n > 3 ? sim.key : "") << n << ": " << d.reason;
    EXPECT_EQ(d.restart, 4 + n);
  }
  const Decision other = dut_.on_death("hmi", ServiceRole::kBridge, exit_code(kHandshakeRestartCode), t += 1, outsider);
  EXPECT_TRUE(other.ignore_peer.empty()) << other.reason;
  EXPECT_NE(other.reason.find("1st handshake restart"), std::string::npos) << other.reason;
}

// A stall the service did not report (no report file: nothing to key by) is bounded all the same:
// past the bound that service runs without the watch.
TEST(RestartPolicy, AnUnreportedStallPastTheBoundTurnsTheWatchOff) {
  RestartConfig c = config(2, 300);
  c.max_handshake_restarts = 3;
  RestartPolicy dut_(c);
  double t = 0;
  for (int n = 1; n <= 5; ++n) {
    const Decision d = dut_.on_death("hmi", ServiceRole::kBridge, exit_code(kHandshakeRestartCode), t += 1);
    EXPECT_EQ(d.handshake_watch_off, n > 3) << n;
    EXPECT_TRUE(d.ignore_peer.empty());
    EXPECT_NE(d.reason.find("a peer it did not name"), std::string::npos) << d.reason;
  }
}

// Control: any other exit code is a crash, counted in the budget: the bridge's third ends the run.
TEST(RestartPolicy, AnotherExitCodeIsACrashThatSpendsTheBudget) {
  RestartPolicy dut_(config(2, 300));
  double t = 0;
  EXPECT_EQ(dut_.on_death("hmi", ServiceRole::kBridge, exit_code(kHandshakeRestartCode + 1), t += 1).verdict,
            Verdict::kRestart);
  const Decision crash = dut_.on_death("hmi", ServiceRole::kBridge, exit_code(1), t += 1);
  EXPECT_FALSE(crash.handshake_watch_off);
  EXPECT_TRUE(crash.ignore_peer.empty());
  EXPECT_EQ(dut_.on_death("hmi", ServiceRole::kBridge, exit_code(kHandshakeRestartCode + 1), t += 1).verdict,
            Verdict::kStopAll);
}

TEST(RestartPolicy, BackoffDoublesFromTheInitialWaitAndIsCapped) {
  const RestartPolicy dut_(config(10, 300));
  EXPECT_DOUBLE_EQ(dut_.backoff_s(1), 0.5);
  EXPECT_DOUBLE_EQ(dut_.backoff_s(2), 1.0);
  EXPECT_DOUBLE_EQ(dut_.backoff_s(3), 2.0);
  EXPECT_DOUBLE_EQ(dut_.backoff_s(4), 3.0);  // capped at max_backoff_s
  EXPECT_DOUBLE_EQ(dut_.backoff_s(9), 3.0);
}

TEST(RestartPolicy, BackoffNeverDecreasesAndStaysWithinItsBounds) {
  const RestartPolicy dut_(config(100, 300));
  double last = 0.0;
  for (int n = 1; n <= 60; ++n) {
    const double b = dut_.backoff_s(n);
    EXPECT_GE(b, last) << n;
    EXPECT_GE(b, 0.5) << n;
    EXPECT_LE(b, 3.0) << n;
    last = b;
  }
}

TEST(RestartPolicy, AControllerIsRestartedWithGrowingBackoffUntilItsBudgetThenStaysDown) {
  RestartPolicy dut_(config(3, 300));
  double t = 0;
  for (int n = 1; n <= 3; ++n) {
    const Decision d = dut_.on_death("robot_2", ServiceRole::kController, killed(9), t += 1);
    ASSERT_EQ(d.verdict, Verdict::kRestart) << n;
    EXPECT_EQ(d.restart, n);
    EXPECT_EQ(d.in_window, n);
    EXPECT_DOUBLE_EQ(d.delay_s, dut_.backoff_s(n));
  }
  const Decision past = dut_.on_death("robot_2", ServiceRole::kController, killed(9), t += 1);
  EXPECT_EQ(past.verdict, Verdict::kGiveUp);
  EXPECT_EQ(past.in_window, 3);
  EXPECT_NE(past.reason.find("launch.restart.max_restarts: 3"), std::string::npos) << past.reason;
  EXPECT_NE(past.reason.find("the other services keep running"), std::string::npos) << past.reason;
}

TEST(RestartPolicy, TheInterventionServiceGivesUpAloneButTheBridgeStopsTheRunPastTheBudget) {
  RestartPolicy dut_(config(1, 300));
  EXPECT_EQ(dut_.on_death("intervention", ServiceRole::kIntervention, exit_code(1), 1).verdict, Verdict::kRestart);
  EXPECT_EQ(dut_.on_death("intervention", ServiceRole::kIntervention, exit_code(1), 2).verdict, Verdict::kGiveUp);
  EXPECT_EQ(dut_.on_death("hmi", ServiceRole::kBridge, killed(9), 3).verdict, Verdict::kRestart);
  const Decision d = dut_.on_death("hmi", ServiceRole::kBridge, killed(9), 4);
  EXPECT_EQ(d.verdict, Verdict::kStopAll);
  EXPECT_NE(d.reason.find("without the bridge"), std::string::npos) << d.reason;
}

TEST(RestartPolicy, TheSimIsNeverRestartedItsDeathEndsTheMission) {
  RestartPolicy dut_(config(5, 300));
  const Decision d = dut_.on_death("sim", ServiceRole::kSim, killed(9), 1);
  EXPECT_EQ(d.verdict, Verdict::kMissionOver);
  EXPECT_NE(d.reason.find("the mission is over"), std::string::npos) << d.reason;
}

TEST(RestartPolicy, TheBudgetIsPerServiceAndSlidesWithTheWindow) {
  RestartPolicy dut_(config(2, 10));
  EXPECT_EQ(dut_.on_death("robot_1", ServiceRole::kController, killed(9), 0).verdict, Verdict::kRestart);
  EXPECT_EQ(dut_.on_death("robot_1", ServiceRole::kController, killed(9), 5).verdict, Verdict::kRestart);
  // Another service's deaths do not spend robot_1's budget.
  EXPECT_EQ(dut_.on_death("robot_2", ServiceRole::kController, killed(9), 6).verdict, Verdict::kRestart);
  EXPECT_EQ(dut_.on_death("robot_1", ServiceRole::kController, killed(9), 9.9).verdict, Verdict::kGiveUp);
  // At t = 10 the restart of t = 0 leaves the window: one is available again, backoff back to the second step.
  const Decision d = dut_.on_death("robot_1", ServiceRole::kController, killed(9), 10);
  EXPECT_EQ(d.verdict, Verdict::kRestart);
  EXPECT_EQ(d.in_window, 2);
  EXPECT_EQ(d.restart, 3);
  EXPECT_DOUBLE_EQ(d.delay_s, 1.0);
}

TEST(RestartPolicy, ZeroRestartsGivesUpAtTheFirstDeath) {
  RestartPolicy dut_(config(0, 300));
  EXPECT_EQ(dut_.on_death("robot_1", ServiceRole::kController, killed(9), 0).verdict, Verdict::kGiveUp);
  EXPECT_EQ(dut_.on_death("hmi", ServiceRole::kBridge, killed(9), 0).verdict, Verdict::kStopAll);
}

TEST(RestartPolicy, RestartsOffStopsEverythingAtAnyDeath) {
  RestartConfig c = config(5, 300);
  c.enabled = false;
  RestartPolicy dut_(c);
  EXPECT_EQ(dut_.on_death("robot_1", ServiceRole::kController, killed(9), 0).verdict, Verdict::kStopAll);
}

TEST(ServiceStateText, NamesTheRestartCountAndTheLastExit) {
  ServiceState s{"robot_2", ServiceRole::kController, {"robot_2"}, ServiceStateKind::kRestarting, 2, "signal 9"};
  EXPECT_EQ(describe(s), "controller restarting (2nd time, last exit: signal 9)");
  s.state = ServiceStateKind::kRunning;
  EXPECT_EQ(describe(s), "controller running (restarted 2 times, last exit: signal 9)");
  s.state = ServiceStateKind::kDown;
  s.last_exit = "code 1";
  EXPECT_EQ(describe(s), "controller down (restart budget spent, last exit: code 1)");
  EXPECT_EQ(describe(ServiceState{"sim", ServiceRole::kSim, {}, ServiceStateKind::kRunning, 0, ""}), "");
}

TEST(ServiceStateText, Ordinals) {
  EXPECT_EQ(ordinal(1), "1st");
  EXPECT_EQ(ordinal(2), "2nd");
  EXPECT_EQ(ordinal(3), "3rd");
  EXPECT_EQ(ordinal(4), "4th");
  EXPECT_EQ(ordinal(11), "11th");
  EXPECT_EQ(ordinal(12), "12th");
  EXPECT_EQ(ordinal(13), "13th");
  EXPECT_EQ(ordinal(21), "21st");
  EXPECT_EQ(ordinal(112), "112th");
}

TEST(ServiceStateText, ExitCauses) {
  EXPECT_EQ(killed(9).text(), "signal 9");
  EXPECT_EQ(exit_code(3).text(), "code 3");
}

}  // namespace
}  // namespace usar::launch
