// The fleet bench's pieces that need no system: the plan and its memory guard (/proc parsing is
// bench/support's, tested there), and the condition -> alert latency bookkeeping.
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "bench/fleet/core/alert_latency.h"
#include "bench/fleet/core/fleet_plan.h"
#include "bench/fleet/core/stream_figures.h"
#include "bench/support/memory_guard.h"

namespace {

using namespace usar::bench::fleet;

TEST(FleetPlan, ArenaVictimsAndProcessesGrowWithTheFleet) {
  const FleetPlan three = plan_fleet(3);
  EXPECT_EQ(three.arena_m, 20);  // the default world
  EXPECT_EQ(three.real_victims, 10);
  EXPECT_EQ(three.negative_victims, 5);
  EXPECT_EQ(three.controller_processes, 3);
  EXPECT_EQ(three.robots_per_process, 1);
  const FleetPlan hundred = plan_fleet(100);
  EXPECT_EQ(hundred.arena_m, 60);
  EXPECT_EQ(hundred.real_victims, 90);
  EXPECT_EQ(hundred.controller_processes, 4);
  EXPECT_EQ(hundred.robots_per_process, 25);
  const FleetPlan thousand = plan_fleet(1000);
  EXPECT_EQ(thousand.arena_m, 190);
  EXPECT_EQ(thousand.robots_per_process, 250);
  const FleetPlan odd = plan_fleet(30, 7);
  EXPECT_EQ(odd.robots_per_process, 7);
  EXPECT_EQ(odd.controller_processes, 5);  // 7+7+7+7+2
}

TEST(FleetPlan, OverridesNameTheWorldAndTheLayout) {
  const auto o = plan_overrides(plan_fleet(100));
  EXPECT_NE(std::find(o.begin(), o.end(), "world.robots=100"), o.end());
  EXPECT_NE(std::find(o.begin(), o.end(), "world.generator.width_m=60"), o.end());
  EXPECT_NE(std::find(o.begin(), o.end(), "controller.robots_per_process=25"), o.end());
}

TEST(FleetPlan, MemoryGuardRefusesWhatDoesNotFitAndOnlyThat) {
  const FleetPlan p = plan_fleet(1000);
  EXPECT_EQ(p.expected_rss_bytes, kRssFixed + 4 * kRssPerControllerProcess + 1000 * kRssPerRobot);
  // MemAvailable of which the expected memory is exactly the share allowed (80 %): it fits.
  const std::uint64_t fits = p.expected_rss_bytes * 100 / usar::bench::kMemoryPercent;
  ASSERT_EQ(fits * usar::bench::kMemoryPercent, p.expected_rss_bytes * 100);  // no rounding in the test itself
  EXPECT_TRUE(memory_refusal(p, fits).empty());  // control: exactly fits
  const std::string why = memory_refusal(p, fits - 1);
  EXPECT_NE(why.find("1000 robots"), std::string::npos) << why;
  EXPECT_NE(why.find("MemAvailable"), std::string::npos) << why;
  EXPECT_FALSE(memory_refusal(plan_fleet(10000), 24ull << 30).empty());  // 10,000 robots: ~30 GiB > 24 GiB
}

TEST(AlertLatency, TimesFromTheOnsetOfTheRunToTheArrival) {
  AlertLatency dut_;
  dut_.on_condition("r1", 10, 1.0, false);
  dut_.on_condition("r1", 11, 1.1, true);  // onset
  dut_.on_condition("r1", 12, 1.2, true);
  dut_.on_alert_raised(7, "r1", 1.2, 1.35);
  ASSERT_EQ(dut_.latencies_s().size(), 1u);
  EXPECT_NEAR(dut_.latencies_s()[0], 0.25, 1e-9);
  EXPECT_NEAR(dut_.stamped_latencies_s()[0], 0.1, 1e-9);
  dut_.on_alert_raised(7, "r1", 1.2, 1.5);  // the same alert again (another state, a repeat): once
  EXPECT_EQ(dut_.latencies_s().size(), 1u);
  EXPECT_EQ(dut_.alerts_without_condition(), 0);
}

TEST(AlertLatency, CountsAlertsWithoutConditionAndRunsWithoutAlert) {
  AlertLatency dut_;
  dut_.on_alert_raised(1, "r2", 0.0, 0.1);  // never seen the condition
  EXPECT_EQ(dut_.alerts_without_condition(), 1);
  dut_.on_condition("r2", 1, 0.1, true);
  dut_.on_condition("r2", 2, 0.2, false);  // a run that ended unanswered (shorter than raise_after)
  EXPECT_EQ(dut_.runs_without_alert(), 1);
  dut_.on_condition("r2", 3, 0.3, true);   // a new run: its own onset
  dut_.on_condition("r2", 1, 0.1, false);  // older than the newest: ignored
  dut_.on_alert_raised(2, "r2", 0.4, 0.5);
  ASSERT_EQ(dut_.latencies_s().size(), 1u);
  EXPECT_NEAR(dut_.latencies_s()[0], 0.2, 1e-9);
  dut_.on_alert_raised(3, "r2", 0.6, 0.6);  // a second alert for a run already answered
  EXPECT_EQ(dut_.alerts_without_condition(), 2);
  EXPECT_EQ(dut_.runs(), 2);
}

TEST(AlertLatency, ResetKeepsOpenRunsSoAlertsAfterTheWarmupAreTimed) {
  AlertLatency dut_;
  dut_.on_condition("r3", 1, 0.1, true);
  dut_.on_alert_raised(1, "r4", 0.0, 0.0);
  dut_.reset_counts();
  EXPECT_EQ(dut_.alerts_without_condition(), 0);
  EXPECT_EQ(dut_.runs(), 1);  // r3's run is still open
  dut_.on_alert_raised(2, "r3", 0.3, 0.4);
  ASSERT_EQ(dut_.latencies_s().size(), 1u);
  EXPECT_NEAR(dut_.latencies_s()[0], 0.3, 1e-9);
}

TEST(AlertLatency, RunsInTheHoldOffAreHeldNotTimed) {
  AlertLatency dut_(60.0);
  dut_.on_condition("r5", 1, 0.1, true);
  dut_.on_alert_raised(1, "r5", 0.3, 0.3);
  dut_.on_condition("r5", 2, 0.2 + 10, false);
  dut_.on_alert_resolved("r5", 10.0);
  dut_.on_condition("r5", 3, 20.0, true);  // 10 s after it resolved: held
  dut_.on_alert_raised(2, "r5", 24.0, 24.1);  // raised because something changed
  EXPECT_EQ(dut_.latencies_s().size(), 1u);
  EXPECT_EQ(dut_.held_runs(), 1);
  EXPECT_EQ(dut_.alerts_without_condition(), 0);
  ASSERT_EQ(dut_.lags_s().size(), 2u);
  EXPECT_NEAR(dut_.lags_s()[1], 0.1, 1e-9);
  dut_.on_condition("r5", 4, 25.0, false);
  EXPECT_EQ(dut_.runs_without_alert(), 0);
  dut_.on_condition("r5", 5, 80.0, true);  // control: 70 s after it resolved, past the hold-off: timed
  dut_.on_alert_raised(3, "r5", 80.2, 80.3);
  ASSERT_EQ(dut_.latencies_s().size(), 2u);
  EXPECT_NEAR(dut_.latencies_s()[1], 0.3, 1e-9);
}

}  // namespace

namespace {

TEST(StreamFigures, DeliveriesCountEveryUnfilteredReaderAndOneFilteredOne) {
  // 100 robots' frames at 10 Hz for 2 s: 2,000 samples of 1,500 B; read by the intervention service
  // and the bridge, and by 4 key-filtered controllers.
  const StreamFigures f = stream_figures(2000, 3'000'000, 2.0, 0.1, StreamEndpoints{1, 2, 4});
  EXPECT_DOUBLE_EQ(f.samples_per_s, 1000.0);
  EXPECT_DOUBLE_EQ(f.bytes_per_sample, 1500.0);
  EXPECT_DOUBLE_EQ(f.samples_per_tick, 100.0);
  EXPECT_DOUBLE_EQ(f.deliveries_per_tick, 300.0);
  EXPECT_DOUBLE_EQ(f.delivered_bytes_per_s, 4'500'000.0);
  // Without filtered readers each sample reaches the unfiltered ones only.
  EXPECT_DOUBLE_EQ(stream_figures(2000, 3'000'000, 2.0, 0.1, StreamEndpoints{4, 3, 0}).deliveries_per_tick, 300.0);
}

TEST(StreamFigures, NoSamplesOrNoTimeGiveZeroesNotNaN) {
  const StreamFigures none = stream_figures(0, 0, 2.0, 0.1, StreamEndpoints{1, 2, 0});
  EXPECT_EQ(none.bytes_per_sample, 0.0);
  EXPECT_EQ(none.deliveries_per_tick, 0.0);
  EXPECT_EQ(stream_figures(10, 100, 0.0, 0.1, StreamEndpoints{1, 1, 0}).samples_per_s, 0.0);
}

}  // namespace
