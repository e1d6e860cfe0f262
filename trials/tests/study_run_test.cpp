// The runner's decisions, without DDS or processes: when rows are taken and a
// trial halts, how slots get their domains and trials, which processes a trial
// starts, the file names, the progress line, the summary and the exit code.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <thread>

#include "trials/core/sample_schedule.h"
#include "trials/core/study_run.h"
#include "trials/core/trial_system.h"
#include "trials/core/world_choice.h"

namespace usar::trials {
namespace {

class SampleScheduleTest : public ::testing::Test {
 protected:
  SampleScheduleTest() : dut_(SampleSchedule::Params{0.5, 10.0, 2.0, 0.8}) {}
  SampleSchedule dut_;
};

TEST_F(SampleScheduleTest, TakesARowAtEveryPeriodBoundaryAndTheLastAtTheDuration) {
  std::vector<double> rows;
  Tick k = 1;
  for (; k <= 40; ++k) {
    const auto d = dut_.close_tick(k, 0.1);
    if (d.take_sample) rows.push_back(d.sample_t_s);
    if (d.finished) {
      EXPECT_FALSE(d.halted_on_coverage);
      EXPECT_DOUBLE_EQ(d.sim_s, 10.0);
      break;
    }
  }
  EXPECT_EQ(k, 20u);  // 20 ticks of 0.5 s
  EXPECT_EQ(rows, (std::vector<double>{0.0, 2.0, 4.0, 6.0, 8.0, 10.0}));
}

TEST_F(SampleScheduleTest, HaltsOnCoverageWithARowAtTheHaltTime) {
  EXPECT_TRUE(dut_.close_tick(1, 0.1).take_sample);  // the row at 0 s
  EXPECT_FALSE(dut_.close_tick(2, 0.1).take_sample);
  const auto d = dut_.close_tick(3, 0.8);
  EXPECT_TRUE(d.take_sample);
  EXPECT_DOUBLE_EQ(d.sample_t_s, 1.5);
  EXPECT_TRUE(d.finished);
  EXPECT_TRUE(d.halted_on_coverage);
  EXPECT_DOUBLE_EQ(d.sim_s, 1.5);
}

TEST_F(SampleScheduleTest, ReachingCoverageAtTheDurationIsNotAHaltOnCoverage) {
  for (Tick k = 1; k < 20; ++k) ASSERT_FALSE(dut_.close_tick(k, 0.1).finished);
  const auto d = dut_.close_tick(20, 0.9);
  EXPECT_TRUE(d.finished);
  EXPECT_FALSE(d.halted_on_coverage);
}

TEST_F(SampleScheduleTest, ASkippedBoundaryGivesOneRowAtTheBoundaryNotOnePerPeriod) {
  EXPECT_TRUE(dut_.close_tick(1, 0.0).take_sample);  // 0 s
  const auto d = dut_.close_tick(11, 0.0);            // 5.5 s: past the 2 s and 4 s boundaries
  EXPECT_TRUE(d.take_sample);
  EXPECT_DOUBLE_EQ(d.sample_t_s, 2.0);
  const auto at6 = dut_.close_tick(12, 0.0);            // 6 s is the next boundary, not 4 s
  EXPECT_TRUE(at6.take_sample);
  EXPECT_DOUBLE_EQ(at6.sample_t_s, 6.0);
  EXPECT_FALSE(dut_.close_tick(13, 0.0).take_sample);  // 6.5 s
}

TEST(SlotPlan, TheRequestedParallelOverridesTheStudysAndExplicitDomainsCapIt) {
  EXPECT_EQ(slot_plan(2, 0, 120, {}).parallel, 2);
  EXPECT_EQ(slot_plan(2, 4, 120, {}).parallel, 4);
  EXPECT_EQ(slot_plan(4, 0, 120, {7, 9}).parallel, 2);
  EXPECT_EQ(slot_plan(1, 0, 120, {7, 9}).parallel, 1);
}

TEST(SlotPlan, EachSlotGetsItsDomain) {
  const SlotPlan base = slot_plan(3, 0, 117, {});
  EXPECT_EQ(slot_domain(base, 0), 117);
  EXPECT_EQ(slot_domain(base, 2), 119);
  const SlotPlan explicit_domains = slot_plan(2, 0, 117, {40, 50});
  EXPECT_EQ(slot_domain(explicit_domains, 0), 40);
  EXPECT_EQ(slot_domain(explicit_domains, 1), 50);
  EXPECT_EQ(slot_domain(explicit_domains, 2), 40);
}

TEST(TrialQueue, HandsOutEveryTrialOnceInOrder) {
  TrialQueue q({2, 0, 1});
  EXPECT_EQ(q.next(), std::optional<std::size_t>(2));
  EXPECT_EQ(q.next(), std::optional<std::size_t>(0));
  EXPECT_EQ(q.next(), std::optional<std::size_t>(1));
  EXPECT_FALSE(q.next());
  EXPECT_FALSE(q.next());
}

TEST(TrialQueue, ParallelSlotsShareTheTrialsWithoutRepeats) {
  std::vector<std::size_t> order(1000);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  TrialQueue q(order);
  std::vector<std::size_t> got[4];
  std::vector<std::thread> slots;
  for (auto& g : got)
    slots.emplace_back([&q, &g] {
      while (auto i = q.next()) g.push_back(*i);
    });
  for (auto& s : slots) s.join();
  std::multiset<std::size_t> all;
  for (const auto& g : got) all.insert(g.begin(), g.end());
  EXPECT_EQ(all, std::multiset<std::size_t>(order.begin(), order.end()));
}

TEST(DecisionEveryTicks, RoundsToWholeTicksAndIsAtLeastOne) {
  EXPECT_EQ(decision_every_ticks(0.5, 0.1), 5);
  EXPECT_EQ(decision_every_ticks(0.24, 0.1), 2);
  EXPECT_EQ(decision_every_ticks(0.01, 0.1), 1);
}

TEST(StudyFile, ANameIsAStudyInTheConfigDirAPathIsItself) {
  EXPECT_EQ(study_file("quick", "/cfg"), "/cfg/quick.yaml");
  EXPECT_EQ(study_file("my.yaml", "/cfg"), "my.yaml");
  EXPECT_EQ(study_file("dir/x", "/cfg"), "dir/x");
}

TEST(Failures, AFailedTrialKeepsItsSpecAndSaysWhy) {
  TrialSpec t;
  t.id = "c10_w1_blending_r3_s1_n0";
  const TrialResult r = failed_trial(t, "no world");
  EXPECT_EQ(r.spec.id, t.id);
  EXPECT_TRUE(r.failed);
  EXPECT_EQ(r.failure, "no world");
  EXPECT_TRUE(r.samples.empty());
  EXPECT_EQ(exited_failure("sim", "exited with code 1", "/l/sim.log"), "sim exited with code 1 (log: /l/sim.log)");
  EXPECT_EQ(timeout_failure(120.7), "did not finish within 120 s of wall time");
}

TEST(FileNames, TrialsPlotsAndWorlds) {
  TrialSpec t;
  t.id = "c10_w1_autonomous_r3_s1_n0";
  EXPECT_EQ(trial_csv_file(t), "trials/c10_w1_autonomous_r3_s1_n0.csv");
  EXPECT_EQ(world_file_name("w7", 5), "w7_r5.yaml");
  StudyConfig s;
  s.coverage_levels = {0.05, 0.10};
  const auto plots = study_plots(s);
  ASSERT_EQ(plots.size(), 8u);
  EXPECT_EQ(plots[0].file, "plots/coverage_c05.svg");
  EXPECT_EQ(plots[0].metric, Metric::kCoverage);
  EXPECT_EQ(plots[2].metric, Metric::kThesisInteractions);
  EXPECT_EQ(plots[3].metric, Metric::kTimeImmobile);
  EXPECT_DOUBLE_EQ(plots[4].level, 0.10);
  EXPECT_EQ(plots[4].file, "plots/coverage_c10.svg");
}

TEST(ProgressLine, BeforeAnyTrialEndsAndAfterSome) {
  ProgressFigures p;
  p.total = 3;
  EXPECT_EQ(progress_line(p, 0.0, 1), "[..............................] 0/3 trials  sim 0x real time  elapsed 0:00  left ?");
  p.done = 1;
  p.failed = 1;
  p.sim_s = 600.0;
  p.trial_wall_sum = 40.0;
  EXPECT_EQ(progress_line(p, 50.0, 2),
            "[##########....................] 1/3 trials (1 failed)  sim 12x real time  elapsed 0:50  left ~0:40");
  EXPECT_EQ(progress_bar(2.0, 4), "####");
  EXPECT_EQ(minutes_seconds(-3.0), "0:00");
  EXPECT_EQ(minutes_seconds(754.9), "12:34");
}

TEST(StudyEnd, ExitCodeWallTimeAndSummary) {
  std::vector<TrialResult> results(2);
  results[0].spec.id = "b";
  results[0].sim_s = 30.0;
  results[0].wall_s = 10.0;
  results[1].spec.id = "a";
  results[1].sim_s = 60.0;
  results[1].wall_s = 20.0;
  EXPECT_EQ(study_exit_code(results), 0);
  EXPECT_DOUBLE_EQ(total_sim_s(results), 90.0);
  EXPECT_DOUBLE_EQ(estimated_wall_s(results, 2), 15.0);
  sort_by_id(results);
  EXPECT_EQ(results[0].spec.id, "a");
  results[1].failed = true;
  EXPECT_EQ(failed_count(results), 1);
  EXPECT_EQ(study_exit_code(results), 3);
  auto finding = [](const char* claim, const char* scope, bool holds, const char* evidence) {
    Finding f;
    f.claim = claim;
    f.scope = scope;
    f.holds = holds;
    f.evidence = evidence;
    return f;
  };
  const Finding all = finding("blending covers more", "all worlds", true, "61 vs 55 %");
  const Finding one = finding("blending covers more", "10 % worlds", false, "x");
  const Finding none = finding("fewer interactions", "all worlds", false, "3 vs 3");
  EXPECT_EQ(study_summary("r/report.md", results, 12.9, {all, one, none}),
            "report: r/report.md (2 trials, 1 failed, 12 s)\n"
            "  holds:      blending covers more - 61 vs 55 %\n"
            "  not shown:  fewer interactions - 3 vs 3\n");
}

TEST(TrialSystem, AnAutonomousTrialRunsNoOperatorAndTheSimStartsLast) {
  TrialSpec t;
  t.system = ControlSystem::kAutonomous;
  const auto procs = trial_system(t, {"robot_1", "robot_2"}, {"/t/trial.yaml", "/op.yaml", "/t/stats.yaml"});
  ASSERT_EQ(procs.size(), 4u);
  EXPECT_FALSE(has_operator(t));
  EXPECT_EQ(procs[0].program, "usar_intervention");
  EXPECT_EQ(procs[1].name, "hmi");
  EXPECT_EQ(procs[2].args, (std::vector<std::string>{"--profile", "/t/trial.yaml", "--robots", "robot_1,robot_2"}));
  EXPECT_EQ(procs[3].program, "usar_sim");
  EXPECT_EQ(procs[3].args, (std::vector<std::string>{"--profile", "/t/trial.yaml"}));
}

TEST(TrialSystem, TheOperatorGetsItsPolicySeedAndStatsFile) {
  TrialSpec t;
  t.system = ControlSystem::kTeleoperated;
  t.seed = 4;
  const auto procs = trial_system(t, {"robot_1"}, {"/t/trial.yaml", "/op.yaml", "/t/stats.yaml"});
  ASSERT_EQ(procs.size(), 5u);
  EXPECT_TRUE(has_operator(t));
  EXPECT_EQ(procs[2].name, "operator");
  EXPECT_EQ(procs[2].args, (std::vector<std::string>{"--profile", "/t/trial.yaml", "--operator", "/op.yaml", "--policy",
                                                     "teleoperated", "--seed", "4", "--stats", "/t/stats.yaml"}));
  t.system = ControlSystem::kBlending;
  EXPECT_EQ(trial_system(t, {"robot_1"}, {"/t/trial.yaml", "/op.yaml", "/s"})[2].args[5], "blending");
}

TEST(WorldChoice, TheStudysGeneratorAndAFleetWorldNamedLikeItsCandidate) {
  StudyConfig s;
  s.robots = {3, 5};
  s.real_victims = 4;
  s.negative_victims = 2;
  s.candidates_per_level = 2;
  s.worlds_per_level = 1;
  const sim::GeneratorConfig base;
  const sim::GeneratorConfig g = study_generator(base, s, 7, 0.10, 5);
  EXPECT_EQ(g.seed, 7u);
  EXPECT_DOUBLE_EQ(g.obstacle_coverage, 0.10);
  EXPECT_EQ(g.robots, 5);
  EXPECT_EQ(g.real_victims, 4);
  EXPECT_EQ(g.negative_victims, 2);
  const LevelWorlds lw = choose_level_worlds(s, base, sim::DifficultyConfig{}, 0.10);
  ASSERT_EQ(lw.candidates.size(), 2u);
  ASSERT_EQ(lw.selection.chosen.size(), 1u);
  const sim::CandidateWorld& c = lw.candidates[lw.selection.chosen[0]];
  EXPECT_EQ(fleet_world(s, base, c, 0.10, 3).name, c.world.name);
  const sim::World five = fleet_world(s, base, c, 0.10, 5);
  EXPECT_EQ(five.name, c.world.name);
  EXPECT_EQ(five.robots.size(), 5u);
}

TEST(WorldChoice, AScalingArenaGivesEveryRobotAsMuchToSearchAtEverySize) {
  StudyConfig s;
  s.robots = {3, 12};
  s.real_victims = 10;
  s.negative_victims = 5;
  const sim::GeneratorConfig base;  // 20 x 20 m, 20 voids
  // The control: a fixed arena at every size.
  const sim::GeneratorConfig fixed = study_generator(base, s, 7, 0.15, 12);
  EXPECT_DOUBLE_EQ(fixed.width_m, 20.0);
  EXPECT_EQ(fixed.real_victims, 10);
  s.arena_scales_with_robots = true;
  const sim::GeneratorConfig first = study_generator(base, s, 7, 0.15, 3);
  EXPECT_DOUBLE_EQ(first.width_m, 20.0);
  EXPECT_DOUBLE_EQ(first.height_m, 20.0);
  EXPECT_EQ(first.real_victims, 10);
  const sim::GeneratorConfig four = study_generator(base, s, 7, 0.15, 12);  // 4 x the robots: 4 x the area
  EXPECT_DOUBLE_EQ(four.width_m, 40.0);
  EXPECT_DOUBLE_EQ(four.height_m, 40.0);
  EXPECT_EQ(four.real_victims, 40);
  EXPECT_EQ(four.negative_victims, 20);
  EXPECT_EQ(four.max_voids, 4 * base.max_voids);
  EXPECT_DOUBLE_EQ(four.obstacle_coverage, 0.15);
}

}  // namespace
}  // namespace usar::trials
