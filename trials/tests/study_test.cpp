#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/config/yaml_reader.h"
#include "trials/config/trials_yaml.h"
#include "trials/core/report.h"
#include "trials/core/findings.h"
#include "trials/core/study.h"

namespace usar::trials {
namespace {

TrialSample sample(double t, double coverage, int victims, std::uint64_t waypoints, double immobile) {
  TrialSample s;
  s.time_s = t;
  s.coverage = coverage;
  s.victims_correct = victims;
  s.time_immobile_s = immobile;
  s.interactions = waypoints + 1;
  s.interactions_by_kind = {{"waypoint_add", waypoints}, {"select", 1}};
  return s;
}

TrialResult trial(ControlSystem sys, double level, std::vector<TrialSample> samples) {
  TrialResult r;
  r.spec.system = sys;
  r.spec.level = level;
  r.spec.id = std::string(name(sys)) + std::to_string(level);
  r.samples = std::move(samples);
  return r;
}

StudyConfig small_study() {
  StudyConfig s;
  s.coverage_levels = {0.10};
  s.duration_s = 180;
  s.sample_period_s = 60;
  return s;
}

TEST(Study, PlansEveryWorldSystemSizeSeedAndNoiseOnce) {
  StudyConfig s;
  s.robots = {3, 6};
  s.run_seeds = {2, 3};
  std::map<double, std::vector<std::string>> worlds{{0.05, {"a", "b"}}, {0.10, {"c"}}};
  const auto plan = plan_trials(s, worlds, "w");
  EXPECT_EQ(plan.size(), 3u * 2 * 2 * 3);  // worlds x sizes x seeds x systems (levels without worlds skipped)
  std::set<std::string> ids;
  for (const auto& t : plan) ids.insert(t.id);
  EXPECT_EQ(ids.size(), plan.size());
  EXPECT_EQ(plan.front().world_file, "w/a_r3.yaml");
  // Consecutive trials mix the control systems (parallel slots run different systems).
  EXPECT_NE(plan[0].system, plan[1].system);
}

TEST(Study, StartsTheLikelyLongestTrialsFirst) {
  StudyConfig s;
  s.robots = {3, 6};
  std::map<double, std::vector<std::string>> worlds{{0.05, {"a"}}, {0.20, {"b"}}};
  const auto plan = plan_trials(s, worlds, "w");
  const auto order = execution_order(plan);
  ASSERT_EQ(order.size(), plan.size());
  EXPECT_EQ(std::set<std::size_t>(order.begin(), order.end()).size(), plan.size());  // each trial once
  for (std::size_t i = 1; i < order.size(); ++i) {
    const TrialSpec& prev = plan[order[i - 1]];
    const TrialSpec& cur = plan[order[i]];
    EXPECT_TRUE(prev.robots > cur.robots || (prev.robots == cur.robots && prev.level >= cur.level)) << i;
  }
  EXPECT_EQ(plan[order.front()].robots, 6);
  EXPECT_DOUBLE_EQ(plan[order.front()].level, 0.20);
  EXPECT_DOUBLE_EQ(plan[order.back()].level, 0.05);
  // Within one size and level the plan's order (systems interleaved) is kept.
  EXPECT_NE(plan[order[0]].system, plan[order[1]].system);
}

TEST(Study, HaltedTrialsKeepTheirFinalValuesInTheAggregate) {
  const TrialResult a = trial(ControlSystem::kBlending, 0.1, {sample(0, 0, 0, 0, 0), sample(60, 0.5, 2, 1, 1)});
  const TrialResult b = trial(ControlSystem::kBlending, 0.1,
                              {sample(0, 0, 0, 0, 0), sample(60, 0.3, 1, 3, 2), sample(120, 0.7, 4, 5, 3),
                               sample(180, 0.9, 6, 7, 4)});
  const Series s = aggregate({&a, &b}, Metric::kCoverage, 180, 60);
  ASSERT_EQ(s.mean.size(), 4u);
  EXPECT_DOUBLE_EQ(s.mean[1], 40.0);
  EXPECT_DOUBLE_EQ(s.mean[3], (50.0 + 90.0) / 2);  // a halted at 60 s with 50 %
  EXPECT_NEAR(s.sd[3], std::sqrt(2 * 20.0 * 20.0), 1e-9);
  EXPECT_EQ(s.n[3], 2);
  const Series w = aggregate({&a, &b}, Metric::kThesisInteractions, 180, 60);
  EXPECT_DOUBLE_EQ(w.mean[3], (1 + 7) / 2.0);  // selects are not in the thesis's subset
  const Series all = aggregate({&a, &b}, Metric::kInteractions, 180, 60);
  EXPECT_DOUBLE_EQ(all.mean[3], (2 + 8) / 2.0);
}

TEST(Study, FailedTrialsAreLeftOutOfTheAggregate) {
  TrialResult a = trial(ControlSystem::kBlending, 0.1, {sample(0, 0.2, 0, 0, 0)});
  TrialResult b = trial(ControlSystem::kBlending, 0.1, {sample(0, 0.9, 0, 0, 0)});
  b.failed = true;
  const Series s = aggregate({&a, &b}, Metric::kCoverage, 0, 60);
  EXPECT_EQ(s.n[0], 1);
  EXPECT_DOUBLE_EQ(s.mean[0], 20.0);
}

TEST(Study, FindingsArePairedTestsOverWorlds) {
  const StudyConfig s = small_study();
  // Five worlds, each run under the three systems. Blending beats autonomy on
  // coverage in every world (p = 1/32), on victims in 3 of 5 (not shown), and
  // is immobile less in every world; teleoperation needs more waypoints everywhere.
  std::vector<TrialResult> rs;
  for (int w = 0; w < 5; ++w) {
    const double base = 0.4 + 0.05 * w;
    auto add = [&](ControlSystem sys, double cov, int victims, std::uint64_t waypoints, double immobile) {
      TrialResult r = trial(sys, 0.1, {sample(180, cov, victims, waypoints, immobile)});
      r.spec.world = "w" + std::to_string(w);
      rs.push_back(r);
    };
    add(ControlSystem::kAutonomous, base, 3, 0, 400 + 10 * w);
    add(ControlSystem::kTeleoperated, base + 0.2, 4, 50 + w, 10);
    add(ControlSystem::kBlending, base + 0.1 + 0.01 * w, w < 3 ? 4 : 2, 4, 20 + w);
  }
  const auto f = thesis_findings(rs, s);
  ASSERT_EQ(f.size(), 18u);  // 9 claims x (one level + all worlds)
  std::map<std::string, Finding> all;
  for (const auto& x : f)
    if (x.scope == "all worlds") all[x.claim] = x;
  const Finding& cov = all.at("blending covers more of the environment than autonomy");
  EXPECT_TRUE(cov.holds);
  EXPECT_EQ(cov.pairs, 5);
  EXPECT_NEAR(cov.p, 1.0 / 32, 1e-12);
  EXPECT_DOUBLE_EQ(cov.effect, 1.0);
  EXPECT_NEAR(cov.median_difference, 10.0 + 1.0 * 2, 1e-9);  // % points: 10 + 1 * w at the median world w = 2
  EXPECT_FALSE(all.at("blending identifies more victims correctly than autonomy").holds);  // 3 of 5 worlds
  EXPECT_TRUE(all.at("blending spends less time immobile than autonomy").holds);
  EXPECT_TRUE(all.at("blending needs fewer operator interactions than teleoperation").holds);
  EXPECT_TRUE(all.at("teleoperation covers more of the environment than blending").holds);
  const Finding& stuck = all.at("teleoperation spends less time immobile than blending");
  EXPECT_TRUE(stuck.holds);
  EXPECT_GT(stuck.median_difference, 0.0);  // oriented: positive means as the thesis says

  // Equal values are not shown, not a win; nor is a claim with unpaired trials.
  std::vector<TrialResult> same{trial(ControlSystem::kAutonomous, 0.1, {sample(180, 0.85, 3, 0, 40)}),
                                trial(ControlSystem::kBlending, 0.1, {sample(180, 0.85, 3, 0, 40)})};
  for (const auto& x : thesis_findings(same, s)) {
    EXPECT_FALSE(x.holds) << x.claim;
    EXPECT_DOUBLE_EQ(x.p, 1.0) << x.claim;
  }
}

TEST(Study, ShapeChecksReportTheIssuesTargets) {
  StudyConfig s = small_study();
  s.coverage_levels = {0.05, 0.20};
  std::vector<TrialResult> rs{
      trial(ControlSystem::kAutonomous, 0.05, {sample(180, 0.8, 3, 0, 200)}),
      trial(ControlSystem::kAutonomous, 0.20, {sample(180, 0.3, 1, 0, 1200)}),
      trial(ControlSystem::kTeleoperated, 0.05, {sample(180, 0.8, 3, 20, 0)}),
      trial(ControlSystem::kTeleoperated, 0.20, {sample(180, 0.5, 3, 40, 0)}),
      trial(ControlSystem::kBlending, 0.05, {sample(180, 0.8, 3, 1, 0)}),
      trial(ControlSystem::kBlending, 0.20, {sample(180, 0.5, 3, 10, 0)}),
  };
  std::map<std::string, ShapeCheck> c;
  for (const auto& x : thesis_shape_checks(rs, s)) c[x.check] = x;
  EXPECT_TRUE(c.at("autonomous time immobile rises with obstacle coverage").met);
  EXPECT_TRUE(c.at("autonomous time immobile at 20 % >= 1,000 robot-seconds per trial").met);
  EXPECT_TRUE(c.at("autonomous time immobile at 20 % >= 4x its 5 % value").met);  // 6x
  // 1 of 20 at 5 % is 5 %: below the 10 % floor.
  EXPECT_FALSE(c.at("blending interactions between 10 % and 80 % of teleoperation's at every level").met);
}

TEST(Report, TrialCsvRoundTrips) {
  TrialResult r = trial(ControlSystem::kTeleoperated, 0.15, {sample(0, 0, 0, 0, 0), sample(60, 0.25, 2, 9, 3.5)});
  r.spec.world = "generated_s4_c15";
  r.spec.robots = 6;
  r.spec.seed = 3;
  r.halted_on_coverage = true;
  r.wall_s = 12.5;
  r.sim_s = 60;
  r.free_area_m2 = 312.25;
  r.operator_activity.load = {7, 4, 2, 1, 3.5, 9.3, 48.5, 600.0};  // the file keeps one decimal
  const TrialResult back = parse_trial_csv(trial_csv(r), "x.csv");
  EXPECT_DOUBLE_EQ(back.free_area_m2, 312.25);
  const OperatorLoadSummary& l = back.operator_activity.load;
  EXPECT_EQ(l.help_alerts, 7u);
  EXPECT_EQ(l.answered, 4u);
  EXPECT_EQ(l.cleared_first, 2u);
  EXPECT_EQ(l.open_at_end, 1u);
  EXPECT_DOUBLE_EQ(l.wait_median_s, 3.5);
  EXPECT_DOUBLE_EQ(l.wait_p90_s, 9.3);
  EXPECT_DOUBLE_EQ(l.neglect_mean_s, 48.5);
  EXPECT_DOUBLE_EQ(l.neglect_max_s, 600.0);
  EXPECT_EQ(back.spec.id, r.spec.id);
  EXPECT_EQ(back.spec.world, r.spec.world);
  EXPECT_EQ(back.spec.system, ControlSystem::kTeleoperated);
  EXPECT_DOUBLE_EQ(back.spec.level, 0.15);
  EXPECT_EQ(back.spec.robots, 6);
  EXPECT_TRUE(back.halted_on_coverage);
  ASSERT_EQ(back.samples.size(), 2u);
  EXPECT_NEAR(back.samples[1].coverage, 0.25, 1e-9);
  EXPECT_EQ(back.samples[1].thesis_interactions(), 9u);
  EXPECT_EQ(back.samples[1].interactions_by_kind.at("select"), 1u);
  EXPECT_THROW(parse_trial_csv("time_s,coverage\n1,2\n", "bad.csv"), std::runtime_error);
}

TEST(Report, TablesPlotsAndReportCarryTheNumbers) {
  const StudyConfig s = small_study();
  std::vector<TrialResult> rs{trial(ControlSystem::kAutonomous, 0.1, {sample(0, 0, 0, 0, 0), sample(180, 0.5, 3, 0, 40)}),
                              trial(ControlSystem::kBlending, 0.1, {sample(0, 0, 0, 0, 0), sample(180, 0.7, 2, 4, 20)})};
  const std::string tables = tables_markdown(rs, s);
  EXPECT_NE(tables.find("| 3 | 50.0 | 0.0 |"), std::string::npos) << tables;
  const std::string svg = plot_svg(rs, s, 0.1, Metric::kCoverage);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("blending (n=1)"), std::string::npos);
  RunInfo info;
  info.command = "usar_trials --quick";
  const std::string report = report_markdown(rs, s, info);
  // One world is one pair: a signed-rank test cannot show anything from it (p = 0.5).
  EXPECT_NE(report.find("blending covers more of the environment than autonomy | all worlds | not shown | 1 | 0.500 |"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("blending 70.0 +/- 0.0 vs autonomous 50.0"), std::string::npos) << report;
  EXPECT_NE(report.find("## The mechanism: what the operator did"), std::string::npos) << report;
  EXPECT_NE(report.find("| Environment coverage (%) | 10 % | blending | 70.0 +/- 0.0 | 80 (target, often within 15 min) |"),
            std::string::npos)
      << report;
  const std::string bars = immobile_by_level_svg(rs, s);
  EXPECT_NE(bars.find("<svg"), std::string::npos);
  EXPECT_NE(bars.find(">blending</text>"), std::string::npos);
}

TEST(Report, TheFleetTableHasCoverageAndLoadPerRobot) {
  StudyConfig s = small_study();
  s.control_systems = {ControlSystem::kBlending};
  s.robots = {3, 6};
  std::vector<TrialResult> rs;
  for (int robots : {3, 6})
    for (double cov : {0.4, 0.6}) {
      TrialResult r = trial(ControlSystem::kBlending, 0.1, {sample(0, 0, 0, 0, 0), sample(180, cov, 3, 0, 30)});
      r.spec.robots = robots;
      r.free_area_m2 = 300.0 * robots / 3;
      // 3 robots: 6 help alerts, 3 answered, 1 cleared; waits 2 and 4 s; 6 robots: twice the alerts, longer waits.
      r.operator_activity.load = {static_cast<std::uint64_t>(2 * robots), static_cast<std::uint64_t>(robots), 1, 0,
                                  robots == 3 ? 2.0 : 8.0, robots == 3 ? 4.0 : 16.0, robots == 3 ? 60.0 : 120.0, 180.0};
      rs.push_back(r);
    }
  const std::string t = fleet_table_markdown(rs, s);
  // 3 robots: 300 m^2 free, 50 % covered = 150 m^2 = 50 per robot; 2 alerts per robot, 50 % answered, 1 in 6 cleared.
  EXPECT_NE(t.find("| 3 | blending | 300 | 50.0 | 50.0 | 1.0 | 0.33 | 0.00 | 2.00 | 50 | 17 | 0.0 | 2.0 | 4.0 | 60.0 | 180 |"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("| 6 | blending | 600 | 50.0 | 50.0 | 1.0 | 0.17 | 0.00 | 2.00 | 50 | 8 | 0.0 | 8.0 | 16.0 | 120.0 | 180 |"),
            std::string::npos)
      << t;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

TEST(TrialsYaml, LoadsTheShippedStudiesAndOperator) {
  for (const char* s : {"thesis", "ours", "quick", "fleet_sweep", "robustness", "robustness_noise"}) {
    const StudyConfig c = load_study(std::string(USAR_TRIALS_CONFIG_DIR) + "/" + s + ".yaml");
    EXPECT_FALSE(c.coverage_levels.empty()) << s;
  }
  const StudyConfig thesis = load_study(std::string(USAR_TRIALS_CONFIG_DIR) + "/thesis.yaml");
  std::map<double, std::vector<std::string>> worlds;
  for (double l : thesis.coverage_levels) worlds[l] = {"a", "b", "c", "d", "e"};
  EXPECT_EQ(plan_trials(thesis, worlds, "w").size(), 60u);  // the thesis's 60 trials
  const OperatorProfile op = load_operator_profile(std::string(USAR_TRIALS_CONFIG_DIR) + "/operator.yaml");
  EXPECT_EQ(op.max_interactions_per_minute, 20);
}

TEST(TrialsYaml, RejectsUnknownKeysAndOutOfRangeValuesNamingThem) {
  const std::string bad_key = write_temp("usar_bad_study.yaml", "coverage_levels: [0.1]\nworld_per_level: 5\n");
  try {
    load_study(bad_key);
    FAIL() << "unknown key accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("world_per_level"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("usar_bad_study.yaml"), std::string::npos) << e.what();
  }
  const std::string bad_value = write_temp("usar_bad_operator.yaml", "reaction_delay_s: -1\n");
  try {
    load_operator_profile(bad_value);
    FAIL() << "negative reaction delay accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("reaction_delay_s"), std::string::npos) << e.what();
  }
  const std::string bad_system = write_temp("usar_bad_system.yaml", "control_systems: [autonomous, remote]\n");
  EXPECT_THROW(load_study(bad_system), config::ConfigError);
}

}  // namespace
}  // namespace usar::trials
