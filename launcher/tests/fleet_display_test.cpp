// The launcher's live table without DDS: it fits the terminal at any fleet size, puts the
// robots that need the operator first, cuts long alerts, and filters the services' log lines.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "launcher/core/fleet_display.h"

namespace usar::launch {
namespace {

RobotView robot(int i, Urgency u = Urgency::kOk, std::string alert = "") {
  RobotView r;
  r.id = "robot_" + std::to_string(i);
  r.has_status = true;
  r.mode = "autonomous";
  r.behaviour = "explore";
  r.speed_mps = 0.4;
  r.urgency = u;
  r.attention = u == Urgency::kOk ? "ok" : "NEEDS ATTENTION";
  r.alert = std::move(alert);
  return r;
}

FleetView fleet(int n) {
  FleetView v;
  v.title = "USAR Teleautonomy: default";
  v.console_url = "http://127.0.0.1:8080/";
  v.clock = "sim t=12.0 s  1.0x real time";
  for (int i = 1; i <= n; ++i) v.robots.push_back(robot(i));
  return v;
}

int index_of(const std::vector<std::string>& lines, const std::string& prefix) {
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].rfind(prefix, 0) == 0) return static_cast<int>(i);
  return -1;
}

TEST(FleetDisplay, ThreeRobotsShowEveryRobotUnderTheHeader) {
  const auto lines = render_table(fleet(3), 120, 40);
  ASSERT_EQ(lines.size(), 7u);  // title, console, clock, column heads, 3 rows
  EXPECT_EQ(lines[0], "USAR Teleautonomy: default");
  EXPECT_EQ(lines[1], "operator console: http://127.0.0.1:8080/");
  EXPECT_NE(lines[2].find("3 robots: 3 ok"), std::string::npos) << lines[2];
  EXPECT_EQ(lines[3].rfind("ROBOT", 0), 0u);
  EXPECT_EQ(lines[4].rfind("robot_1 ", 0), 0u) << lines[4];
  EXPECT_NE(lines[4].find("autonomous/explore"), std::string::npos) << lines[4];
  EXPECT_NE(lines[4].find(" 0.40 "), std::string::npos) << lines[4];
  EXPECT_EQ(lines[6].rfind("robot_3 ", 0), 0u);
}

// Sweep: every fleet size and terminal size gives a frame that fits, with the header kept.
TEST(FleetDisplay, EveryFrameFitsTheTerminal) {
  for (int n : {0, 1, 3, 10, 33, 100, 500})
    for (int w : {40, 80, 120, 200})
      for (int h : {10, 24, 40}) {
        FleetView v = fleet(n);
        if (n > 5) v.robots[5] = robot(6, Urgency::kNeedsAttention, std::string(300, 'x'));
        v.services = {"hmi: bridge restarting (1st time, last exit: signal 9)", "a", "b", "c", "d"};
        const auto lines = render_table(v, w, h);
        ASSERT_LE(static_cast<int>(lines.size()), h) << n << " robots, " << w << "x" << h;
        for (const auto& l : lines) ASSERT_LE(static_cast<int>(l.size()), w) << l;
        EXPECT_EQ(lines[0], "USAR Teleautonomy: default");
        if (h >= 10) {
          EXPECT_GE(index_of(lines, "ROBOT"), 0) << n << " robots, " << w << "x" << h;
        }
        // The robots shown plus the "+N more" count add up to the fleet.
        int shown = 0, more = 0;
        for (const auto& l : lines) {
          if (l.rfind("robot_", 0) == 0) ++shown;
          if (l.rfind("+", 0) == 0 && l.find(" more: ") != std::string::npos) more = std::stoi(l.substr(1));
        }
        EXPECT_EQ(shown + more, n) << n << " robots, " << w << "x" << h;
      }
}

TEST(FleetDisplay, HundredRobotsPutThoseNeedingAttentionFirstThenCountTheRest) {
  FleetView v = fleet(100);
  v.robots[86] = robot(87, Urgency::kNeedsAttention, "stuck: no progress for 30 s near (12.0, 4.5)");
  v.robots[41] = robot(42, Urgency::kStopped, "safe stop: controller restarting");
  v.robots[41].attention = "STOPPED";
  const auto lines = render_table(v, 120, 30);
  ASSERT_EQ(lines.size(), 30u);
  const int heads = index_of(lines, "ROBOT");
  ASSERT_GE(heads, 0);
  EXPECT_EQ(lines[heads + 1].rfind("robot_42 ", 0), 0u) << "stopped first: " << lines[heads + 1];
  EXPECT_EQ(lines[heads + 2].rfind("robot_87 ", 0), 0u) << "then needs attention: " << lines[heads + 2];
  EXPECT_NE(lines[heads + 2].find("stuck: no progress for 30 s"), std::string::npos) << lines[heads + 2];
  EXPECT_EQ(lines[heads + 3].rfind("robot_1 ", 0), 0u) << "then ok robots by id: " << lines[heads + 3];
  EXPECT_EQ(lines[heads + 4].rfind("robot_2 ", 0), 0u) << "natural order, not robot_10: " << lines[heads + 4];
  const int rows = 30 - heads - 2;  // the robot rows between the column heads and the "+N more" line
  EXPECT_EQ(lines.back(), "+" + std::to_string(100 - rows) + " more: " + std::to_string(100 - rows) + " ok");
  EXPECT_NE(lines[heads - 1].find("100 robots: 1 stopped, 1 need attention, 98 ok"), std::string::npos)
      << lines[heads - 1];
}

TEST(FleetDisplay, LongAlertsAreCutToTheWidth) {
  FleetView v = fleet(1);
  v.robots[0] = robot(1, Urgency::kNeedsAttention, "stuck: " + std::string(200, 'y'));
  const auto lines = render_table(v, 100, 24);
  ASSERT_EQ(lines.back().size(), 100u);
  EXPECT_EQ(lines.back().substr(97), "...");
  // Control: the same alert on a wide terminal is shown whole.
  const auto wide = render_table(v, 400, 24);
  EXPECT_NE(wide.back().find("stuck: " + std::string(200, 'y')), std::string::npos);
}

TEST(FleetDisplay, AlertDropsTheRobotIdItsRowAlreadyShows) {
  FleetView v = fleet(1);
  v.robots[0] = robot(1, Urgency::kNeedsAttention, "robot_1 has spotted an object");
  EXPECT_NE(render_table(v, 120, 24).back().find("NEEDS ATTENTION  has spotted an object"), std::string::npos)
      << render_table(v, 120, 24).back();
  // Control: another robot's id, or an id that is only a prefix, stays.
  v.robots[0].alert = "robot_12 is near robot_1";
  EXPECT_NE(render_table(v, 120, 24).back().find("robot_12 is near robot_1"), std::string::npos);
}

TEST(FleetDisplay, RobotWithoutStatusShowsDashes) {
  FleetView v = fleet(0);
  RobotView r;
  r.id = "robot_7";
  r.urgency = Urgency::kServiceDown;
  r.attention = "RESTARTING";
  r.alert = "controller restarting (1st time, last exit: signal 9)";
  v.robots.push_back(r);
  const auto lines = render_table(v, 120, 24);
  EXPECT_NE(lines.back().find("RESTARTING"), std::string::npos) << lines.back();
  EXPECT_NE(lines.back().find("controller restarting (1st time"), std::string::npos) << lines.back();
  EXPECT_NE(lines.back().find("    -"), std::string::npos) << lines.back();
  EXPECT_NE(summary_line(v).find("1 robots: 1 service down"), std::string::npos) << summary_line(v);
}

TEST(FleetDisplay, SummaryLineCountsStatesAndNamesServicesNotRunning) {
  FleetView v = fleet(3);
  v.robots[1] = robot(2, Urgency::kNeedsAttention, "stuck");
  v.services = {"intervention: intervention restarting (1st time, last exit: signal 9)"};
  EXPECT_EQ(summary_line(v),
            "summary     | sim t=12.0 s  1.0x real time | 3 robots: 1 need attention, 2 ok | intervention: "
            "intervention restarting (1st time, last exit: signal 9)");
}

TEST(FleetDisplay, OnlyWarningsErrorsAndUnformattedLinesShowOnATerminal) {
  EXPECT_FALSE(show_on_tty("INFO  hmi: robot_1 (1.0, 2.0) ..."));
  EXPECT_FALSE(show_on_tty("DEBUG sim: tick 4"));
  EXPECT_TRUE(show_on_tty("WARN  hmi: rejected waypoint"));
  EXPECT_TRUE(show_on_tty("ERROR controller: cannot open map"));
  EXPECT_TRUE(show_on_tty("terminate called after throwing an instance of 'std::runtime_error'"));
  EXPECT_TRUE(show_on_tty("INFORMATION from a library"));  // not the log format: shown
}

TEST(FleetDisplay, ModeFollowsTheTerminal) {
  EXPECT_EQ(display_mode(false, true, "xterm-256color"), DisplayMode::kTable);
  EXPECT_EQ(display_mode(false, true, "dumb"), DisplayMode::kSummary);
  EXPECT_EQ(display_mode(false, true, nullptr), DisplayMode::kSummary);
  EXPECT_EQ(display_mode(false, true, ""), DisplayMode::kSummary);
  EXPECT_EQ(display_mode(false, false, "xterm"), DisplayMode::kSummary);
  EXPECT_EQ(display_mode(true, true, "xterm"), DisplayMode::kVerbose);
  EXPECT_EQ(display_mode(true, false, nullptr), DisplayMode::kVerbose);
}

TEST(FleetDisplay, NaturalOrder) {
  EXPECT_TRUE(natural_less("robot_2", "robot_10"));
  EXPECT_FALSE(natural_less("robot_10", "robot_2"));
  EXPECT_TRUE(natural_less("ctl_1-4", "ctl_5-8"));
  EXPECT_FALSE(natural_less("robot_1", "robot_1"));
  EXPECT_TRUE(natural_less("robot", "robot_1"));
}

TEST(FleetDisplay, Shorten) {
  EXPECT_EQ(shorten("abcdef", 6), "abcdef");
  EXPECT_EQ(shorten("abcdefg", 6), "abc...");
  EXPECT_EQ(shorten("abcdefg", 2), "ab");
}

}  // namespace
}  // namespace usar::launch
