// The fault-injection checks without processes or DDS: each check with its control case.
#include "launcher/faults/core/fault_checks.h"

#include <gtest/gtest.h>

namespace usar::faults {
namespace {

SimSample sample(const std::string& robot, double t, double last_cmd, bool stopped) {
  return {robot, t, last_cmd, stopped, stopped};
}

TEST(SafeStop, AStopAtTheTimeoutThenAGoingSampleIsMet) {
  const std::vector<SimSample> s{sample("robot_2", 10.1, 10.0, false), sample("robot_1", 10.2, 10.2, false),
                                 sample("robot_2", 10.4, 10.0, true), sample("robot_2", 10.5, 10.0, true),
                                 sample("robot_2", 12.0, 12.0, false)};
  const SafeStop r = check_safe_stop(s, "robot_2", 0.3, 0.1);
  ASSERT_TRUE(r.after_s);
  EXPECT_NEAR(*r.after_s, 0.4, 1e-9);
  EXPECT_TRUE(r.resumed);
  EXPECT_EQ(r.problem, "");
}

TEST(SafeStop, TooLateTooEarlyNeverAndNotResumedAreEachNamed) {
  EXPECT_NE(check_safe_stop({sample("robot_2", 10.6, 10.0, true), sample("robot_2", 11, 11, false)}, "robot_2", 0.3, 0.1)
                .problem.find("0.600 s of sim time after its last command (allowed: 0.300 .. 0.400 s)"),
            std::string::npos);
  EXPECT_NE(check_safe_stop({sample("robot_2", 10.2, 10.0, true), sample("robot_2", 11, 11, false)}, "robot_2", 0.3, 0.1)
                .problem.find("0.200 s"),
            std::string::npos);
  EXPECT_EQ(check_safe_stop({sample("robot_1", 10.4, 10.0, true)}, "robot_2", 0.3, 0.1).problem,
            "robot_2 never safe-stopped");
  EXPECT_EQ(check_safe_stop({sample("robot_2", 10.4, 10.0, true)}, "robot_2", 0.3, 0.1).problem,
            "robot_2 safe-stopped but did not resume");
  // A stop for another reason (an operator's e-stop) is not the command-lapse stop.
  SimSample estop = sample("robot_2", 10.4, 10.0, true);
  estop.command_lapse = false;
  EXPECT_EQ(check_safe_stop({estop}, "robot_2", 0.3, 0.1).problem, "robot_2 never safe-stopped");
}

// Lockstep: the sim waits for the dead controller's commands, so sim time moved 0.1 s before the
// restarted controller's next command: no safe stop is due. The control: the same comeback after
// 0.5 s of sim time without a stop is a robot that drove on uncommanded.
TEST(SafeStop, CommandsBackBeforeTheTimeoutNeedNoStop) {
  const std::vector<SimSample> back{sample("robot_2", 10.0, 10.0, false), sample("robot_2", 10.1, 10.0, false),
                                    sample("robot_2", 10.2, 10.2, false)};
  const SafeStop r = check_safe_stop(back, "robot_2", 0.3, 0.1, true);
  EXPECT_FALSE(r.required);
  EXPECT_EQ(r.problem, "");
  EXPECT_NEAR(r.longest_lapse_s, 0.1, 1e-9);
  const SafeStop late = check_safe_stop({sample("robot_2", 10.0, 10.0, false), sample("robot_2", 10.5, 10.0, false),
                                         sample("robot_2", 10.6, 10.6, false)},
                                        "robot_2", 0.3, 0.1, true);
  EXPECT_TRUE(late.required);
  EXPECT_EQ(late.problem, "robot_2 never safe-stopped");
  // 0.3 s without commands, then the next tick's command: the stop would have come with the
  // tick after (stamped 0.4 s after the last command), so none was due.
  EXPECT_FALSE(check_safe_stop({sample("robot_2", 10.0, 10.0, false), sample("robot_2", 10.3, 10.0, false),
                                sample("robot_2", 10.4, 10.4, false)},
                               "robot_2", 0.3, 0.1, true)
                   .required);
  // No comeback yet: still waiting for the stop (the caller keeps polling).
  EXPECT_EQ(check_safe_stop({sample("robot_2", 10.1, 10.0, false)}, "robot_2", 0.3, 0.1, true).problem,
            "robot_2 never safe-stopped");
  // In real time the stop is always due, commands back or not.
  EXPECT_EQ(check_safe_stop(back, "robot_2", 0.3, 0.1).problem, "robot_2 never safe-stopped");
}

TEST(LapseStopped, NamesOnlyTheRobotsThatStoppedAndWereNotExcused) {
  const std::vector<SimSample> s{sample("robot_1", 1, 1, false), sample("robot_2", 1, 0.6, true),
                                 sample("robot_3", 1, 0.6, true)};
  EXPECT_EQ(lapse_stopped(s, {"robot_2"}), std::set<std::string>{"robot_3"});
  EXPECT_TRUE(lapse_stopped({sample("robot_1", 1, 1, false)}, {}).empty()) << "the control: nobody stopped";
}

TEST(SequenceLedger, ContiguousRepeatedAndAdvancingIsClean) {
  SequenceLedger l("alert");
  l.seen(1, "robot_1 stuck @10", 0);
  l.seen(2, "robot_2 victim @12", 0);
  l.seen(1, "robot_1 stuck @10", 2);
  l.seen(1, "robot_1 stuck @10", 2);  // republished after a restart
  EXPECT_TRUE(l.problems().empty());
  EXPECT_EQ(l.newest(), 2u);
}

TEST(SequenceLedger, AGapAReuseAndAStateGoneBackAreProblems) {
  SequenceLedger l("registry revision");
  l.seen(1, "victim 1 unknown");
  l.seen(3, "victim 2 unknown");
  ASSERT_EQ(l.gaps().size(), 1u);
  EXPECT_EQ(l.gaps()[0], "registry revision 2 missing (of 1..3)");
  l.seen(3, "victim 4 unknown");
  ASSERT_EQ(l.conflicts().size(), 1u);
  EXPECT_EQ(l.conflicts()[0], "registry revision 3 reused: first victim 2 unknown, then victim 4 unknown");
  SequenceLedger a("alert");
  a.seen(5, "x", 2);
  a.seen(5, "x", 0);
  ASSERT_EQ(a.conflicts().size(), 1u);
  EXPECT_NE(a.conflicts()[0].find("went back from stage 2 to 0"), std::string::npos);
  EXPECT_EQ(a.gaps().size(), 4u) << "1..4 never seen";
}

TEST(ReplyLedger, ExactlyOneReplyPerCommand) {
  ReplyLedger l;
  l.sent("a");
  l.sent("b");
  l.replied("a", true);
  l.replied("b", false);
  EXPECT_TRUE(l.problems().empty());
  EXPECT_EQ(l.accepted_count(), 1u);
  l.sent("c");                // lost
  l.replied("a", true);       // twice
  l.replied("zzz", true);     // never sent
  const auto p = l.problems();
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], "command a: 2 replies (one expected)");
  EXPECT_EQ(p[1], "command c: no reply (lost)");
  EXPECT_EQ(p[2], "reply to command zzz, which was never sent");
}

TEST(ViewDifferences, EqualViewsAndEachKindOfDifference) {
  const std::map<std::string, std::string> bridge{{"1", "a"}, {"2", "b"}};
  EXPECT_TRUE(view_differences("victim", bridge, bridge, false).empty());
  const auto d = view_differences("victim", {{"1", "a"}, {"2", "B"}, {"3", "c"}}, {{"1", "a"}, {"2", "b"}, {"4", "d"}}, false);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0], "victim 2 differs between the console (WebSocket) and the bridge (DDS)");
  EXPECT_EQ(d[1], "victim 4 only in the bridge's view (DDS)");
  EXPECT_EQ(d[2], "victim 3 only in the console's view (WebSocket)");
  // Streams sampled at different moments: only what both have, and at least one of it.
  EXPECT_TRUE(view_differences("fleet tick", {{"7", "x"}, {"8", "y"}}, {{"8", "y"}, {"9", "z"}}, true).empty());
  EXPECT_EQ(view_differences("fleet tick", {{"7", "x"}}, {{"9", "z"}}, true),
            std::vector<std::string>{"fleet tick: no sample in both views to compare"});
}

TEST(KillPlan, TheSameSeedGivesTheSameRunAndEveryServiceIsChosen) {
  KillPlan a(7, {"robot_1", "robot_2", "hmi"}, 1.0, 3.0), b(7, {"robot_1", "robot_2", "hmi"}, 1.0, 3.0),
      c(8, {"robot_1", "robot_2", "hmi"}, 1.0, 3.0);
  std::set<std::string> chosen;
  bool differs = false;
  for (int i = 0; i < 50; ++i) {
    const auto x = a.next(), y = b.next(), z = c.next();
    EXPECT_EQ(x, y);
    differs = differs || x != z;
    EXPECT_GE(x.second, 1.0);
    EXPECT_LE(x.second, 3.0);
    chosen.insert(x.first);
  }
  EXPECT_TRUE(differs) << "another seed, another run";
  EXPECT_EQ(chosen.size(), 3u);
}

TEST(ProgressLine, ByKillsAndByTime) {
  EXPECT_EQ(progress_line(0, 20, 5, 0), "kill 0/20, 0:05 elapsed, ETA ?");
  EXPECT_EQ(progress_line(5, 20, 60, 0), "kill 5/20, 1:00 elapsed, ETA 3:00");
  EXPECT_EQ(progress_line(3, 0, 72, 300), "kill 3, 1:12 elapsed of 5:00, ETA 3:48");
}

}  // namespace
}  // namespace usar::faults
