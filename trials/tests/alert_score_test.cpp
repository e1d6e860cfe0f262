// Alert scoring against wedged episodes: formula tests on hand-made series.
#include <gtest/gtest.h>

#include "trials/core/alert_report.h"
#include "trials/core/alert_score.h"
#include "trials/core/random_driver.h"

#include <set>

namespace usar::trials {
namespace {

constexpr double kTick = 0.1;

// A truth series from a pattern: one character per tick, 'W' = wedged.
std::vector<TruthSample> series(const std::string& pattern) {
  std::vector<TruthSample> out;
  for (std::size_t i = 0; i < pattern.size(); ++i)
    out.push_back({i, SimTime::from_seconds(static_cast<double>(i) * kTick), pattern[i] == 'W'});
  return out;
}

AlertSpan span(std::uint64_t id, const std::string& robot, double raised, std::optional<double> resolved = {}) {
  AlertSpan a{id, robot, SimTime::from_seconds(raised), std::nullopt};
  if (resolved) a.resolved = SimTime::from_seconds(*resolved);
  return a;
}

TEST(WedgedEpisodes, MergeShortGapsAndMarkBriefContacts) {
  //                        0         1         2         3         4         5
  //                        012345678901234567890123456789012345678901234567890123
  const auto s = series("..WWWWWWWWWWWW.....WWWWW.WWWW.............WWWW.........");
  const auto e = wedged_episodes("r", s, kTick, ScoreConfig{});
  ASSERT_EQ(e.size(), 2u) << "gaps of 0.5 s and 0.1 s merge (under 1 s); the 1.3 s gap does not";
  EXPECT_NEAR(e[0].start.seconds(), 0.2, 1e-9);
  EXPECT_NEAR(e[0].end.seconds(), 2.9, 1e-9);
  EXPECT_TRUE(e[0].counted);
  EXPECT_NEAR(e[1].start.seconds(), 4.2, 1e-9);
  EXPECT_FALSE(e[1].counted) << "0.4 s is a brief contact";
}

TEST(Score, PerfectDetectionIsRecallAndPrecisionOne) {
  std::map<std::string, std::vector<TruthSample>> truth{{"r1", series("....WWWWWWWWWWWWWWWWWWWW....")}};
  const Score s = score_alerts(truth, {span(1, "r1", 1.1, 2.6)}, kTick);
  EXPECT_EQ(s.counted_episodes, 1);
  EXPECT_EQ(s.detected_episodes, 1);
  EXPECT_EQ(s.timely_episodes, 1);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
  EXPECT_NEAR(s.median_latency_s, 0.7, 1e-9);
}

TEST(Score, MissesAndFalseAlarmsCount) {
  std::map<std::string, std::vector<TruthSample>> truth{
      {"r1", series("WWWWWWWWWWWWWWW..............................WWWWWWWWWWWWWWW")},
      {"r2", series("...........................................................")}};
  // r1's first episode found; its second missed; an alert for r2 (never wedged) and
  // one for r1 far from any episode are false alarms; an alert on the wrong robot
  // does not detect r1's second episode.
  const Score s = score_alerts(truth, {span(1, "r1", 0.5, 2.0), span(2, "r2", 5.0), span(3, "r1", 3.0, 3.2)}, kTick);
  EXPECT_EQ(s.counted_episodes, 2);
  EXPECT_EQ(s.detected_episodes, 1);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  EXPECT_EQ(s.true_alerts, 1);
  EXPECT_NEAR(s.precision, 1.0 / 3.0, 1e-12);
}

TEST(Score, AnAlertAlreadyOpenDetectsWithZeroLatencyAndSlackCoversEdges) {
  std::map<std::string, std::vector<TruthSample>> truth{{"r1", series("..........WWWWWWWWWWWWWWWWWWWW")}};
  // Raised 0.8 s before the episode (within the 1 s slack) and still open.
  const Score s = score_alerts(truth, {span(7, "r1", 0.2)}, kTick);
  EXPECT_EQ(s.detected_episodes, 1);
  EXPECT_DOUBLE_EQ(s.episodes[0].latency_s, 0.0);
  EXPECT_EQ(s.true_alerts, 1);
  // Raised 1.5 s before and resolved before the episode: neither detects nor is true.
  const Score late = score_alerts(truth, {span(8, "r1", 0.0 - 0.5, 0.3)}, kTick);
  EXPECT_EQ(late.detected_episodes, 0);
  EXPECT_EQ(late.true_alerts, 0);
}

TEST(Score, AWarmUpLeavesOutEarlierEpisodesAndAlerts) {
  std::map<std::string, std::vector<TruthSample>> truth{{"r1", series("WWWWWWWWWWWWWWWWWWWW...............WWWWWWWWWWWWWWW")}};
  ScoreConfig cfg;
  cfg.from_s = 1.0;
  // The first episode (0 .. 2 s) began in the warm-up and is not counted even though the
  // alert raised for it (also in the warm-up) is dropped; the second one is missed.
  const Score s = score_alerts(truth, {span(1, "r1", 0.5, 2.0)}, kTick, cfg);
  EXPECT_EQ(s.counted_episodes, 1);
  EXPECT_EQ(s.detected_episodes, 0);
  EXPECT_TRUE(s.alerts.empty());
}

TEST(Score, NoEpisodesAndNoAlertsIsPerfectNotUndefined) {
  const Score s = score_alerts({{"r1", series("......")}}, {}, kTick);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
}

TEST(Score, CombineAddsCounts) {
  std::map<std::string, std::vector<TruthSample>> t1{{"r1", series("WWWWWWWWWWWWWWWW")}};
  std::map<std::string, std::vector<TruthSample>> t2{{"r1", series("WWWWWWWWWWWWWWWW")}};
  const Score a = score_alerts(t1, {span(1, "r1", 0.5)}, kTick);
  const Score b = score_alerts(t2, {span(2, "r2", 0.5)}, kTick);
  const Score c = combine(a, b);
  EXPECT_EQ(c.counted_episodes, 2);
  EXPECT_EQ(c.detected_episodes, 1);
  EXPECT_EQ(c.true_alerts, 1);
  EXPECT_DOUBLE_EQ(c.recall, 0.5);
  EXPECT_DOUBLE_EQ(c.precision, 0.5);
}

TEST(RandomDriver, IsDeterministicAndCoversEverySegmentKind) {
  RandomDriver a(42), b(42);
  std::set<RandomDriver::Segment> kinds;
  for (int i = 0; i < 20000; ++i) {
    const SimTime t = SimTime::from_seconds(i * kTick);
    const Velocity va = a.command(t), vb = b.command(t);
    ASSERT_EQ(va.linear, vb.linear);
    ASSERT_EQ(va.angular, vb.angular);
    ASSERT_LE(std::abs(va.linear), 0.5);
    ASSERT_LE(std::abs(va.angular), 1.75);
    kinds.insert(a.segment());
  }
  EXPECT_EQ(kinds.size(), 5u);
}

TEST(AppendTruth, DropsRepeatedAndLateTicks) {
  std::vector<TruthSample> s;
  EXPECT_TRUE(append_truth(s, {3, SimTime::from_seconds(0.3), false}));
  EXPECT_FALSE(append_truth(s, {3, SimTime::from_seconds(0.3), true}));
  EXPECT_FALSE(append_truth(s, {2, SimTime::from_seconds(0.2), true}));
  EXPECT_TRUE(append_truth(s, {4, SimTime::from_seconds(0.4), true}));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_FALSE(s[0].wedged);
  EXPECT_EQ(s[1].tick, 4u);
}

TEST(AlertsByRecogniser, KeepsOnlyTheKindInOrderAndScoresTheKindWhenNoneIsOfIt) {
  const std::vector<RaisedAlert> alerts{{"stuck", "stuck_lidar", span(1, "r1", 1.0)},
                                        {"collision", "collision", span(2, "r1", 2.0)},
                                        {"stuck", "stuck_odometry", span(3, "r2", 3.0)},
                                        {"stuck", "stuck_lidar", span(4, "r2", 4.0)}};
  const auto by = alerts_by_recogniser(alerts, "stuck");
  ASSERT_EQ(by.size(), 2u);
  ASSERT_EQ(by.at("stuck_lidar").size(), 2u);
  EXPECT_EQ(by.at("stuck_lidar")[0].id, 1u);
  EXPECT_EQ(by.at("stuck_lidar")[1].id, 4u);
  EXPECT_EQ(by.at("stuck_odometry").size(), 1u);
  const auto none = alerts_by_recogniser(alerts, "lost_comms");
  ASSERT_EQ(none.size(), 1u);
  EXPECT_TRUE(none.at("lost_comms").empty());
}

TEST(AlertReport, HeaderFiguresMissesFalseAlarmsAndTheScoreLine) {
  EXPECT_EQ(alert_report_header("stuck", SimTime::from_seconds(61.24), 3, true),
            "alert score (stuck) over 61.2 s of sim time, 3 robot(s), random driver\n");
  EXPECT_EQ(alert_report_header("stuck", SimTime::from_seconds(2.0), 1, false),
            "alert score (stuck) over 2.0 s of sim time, 1 robot(s)\n");
  std::map<std::string, std::vector<TruthSample>> truth{
      {"r1", series("WWWWWWWWWWWWWWW..............................WWWWWWWWWWWWWWW")}};
  const ScoreConfig sc;
  const Score s = score_alerts(truth, {span(1, "r1", 0.5, 2.0), span(7, "r1", 3.0, 3.2)}, kTick, sc);
  EXPECT_EQ(alert_report("stuck", s, sc),
            "stuck: wedged episodes >= 1 s: 2, detected 1 (recall 0.500; 1 within 2 s; latency median 0.5 s, "
            "max 0.5 s); alerts 2, true 1 (precision 0.500)\n"
            "  missed: r1 wedged 4.5 .. 6.0 s\n"
            "  false alarm: #7 r1 raised at 3.0 s\n"
            "SCORE recogniser=stuck episodes=2 detected=1 timely=1 alerts=2 true=1\n");
}

}  // namespace
}  // namespace usar::trials
