// The occupancy grid (thesis 4.8.2): the rule, lazy decay against an eager
// reference, change lists, snapshots, and the merge of several robots' maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <vector>

#include "common/core/occupancy_grid.h"
#include "common/core/rng.h"

namespace usar {
namespace {

GridGeometry small() { return GridGeometry::covering(0.0, 0.0, 1.0, 0.5, 0.1); }  // 10 x 5 cells

// The thesis's rule applied eagerly to every cell, every cycle: the reference.
struct EagerGrid {
  std::vector<int> v;
  OccupancyRule rule;
  explicit EagerGrid(std::size_t n) : v(n, -1) {}
  void cycle(const std::vector<std::uint32_t>& hits) {
    for (int& x : v)
      if (x < rule.persist_threshold) x = std::max(-1, x - 1);
    for (auto i : hits) v[i] = std::min(21, v[i] + rule.hit_increment);
  }
};

TEST(OccupancyRule, DecaysOnePerCycleBelowTwentyAndNeverBelowMinusOne) {
  const OccupancyRule r;
  EXPECT_EQ(r.decayed(5, 10, 10), 5);
  EXPECT_EQ(r.decayed(5, 10, 13), 2);
  EXPECT_EQ(r.decayed(5, 10, 16), -1);
  EXPECT_EQ(r.decayed(5, 10, 1000), -1);
  EXPECT_EQ(r.decayed(19, 0, 1), 18);
  EXPECT_EQ(r.decayed(20, 0, 1000000), 20);  // black is permanent
  EXPECT_EQ(r.decayed(21, 0, 1000000), 21);
  EXPECT_EQ(r.decayed(-1, 0, 5), -1);
}

TEST(OccupancyRule, NothingDecaysBeforeItsStamp) {
  const OccupancyRule r;
  EXPECT_EQ(r.decayed(7, 100, 99), 7);  // a reader asked about an earlier cycle (MergedMap::value)
  EXPECT_EQ(r.decayed(7, 100, 100), 7);
}

TEST(OccupancyRule, HitsAddTheIncrementUpTo21AndReceivedValuesAreClamped) {
  const OccupancyRule r;
  EXPECT_EQ(r.hit(-1), 1);
  EXPECT_EQ(r.hit(18), 20);
  EXPECT_EQ(r.hit(20), 21);
  EXPECT_EQ(r.hit(21), 21);
  EXPECT_EQ(OccupancyRule::clamp(-5), -1);
  EXPECT_EQ(OccupancyRule::clamp(30), 21);
  EXPECT_EQ(OccupancyRule::clamp(7), 7);
}

TEST(OccupancyRule, MergeKeepsTheLargerValueAtTheLaterCycleAndGreyHidesOnTime) {
  const OccupancyRule r;
  EXPECT_EQ(r.merged(10, 20, 12, 15, 20), 10);  // 12 after cycle 15 is 7 in cycle 20
  EXPECT_EQ(r.merged(5, 50, 20, 1, 50), 20);    // black wins, whenever it was set
  EXPECT_EQ(r.merged(-1, 0, -1, 0, 9), -1);
  EXPECT_EQ(r.hidden_at(7, 10), 17u);
  EXPECT_EQ(r.decayed(7, 10, r.hidden_at(7, 10)), 0);
}

TEST(OccupancyRule, ShadesAreHiddenGreyBlack) {
  const OccupancyRule r;
  EXPECT_EQ(shade(-1, r), CellShade::kHidden);
  EXPECT_EQ(shade(0, r), CellShade::kHidden);
  EXPECT_EQ(shade(1, r), CellShade::kGrey);
  EXPECT_EQ(shade(19, r), CellShade::kGrey);
  EXPECT_EQ(shade(20, r), CellShade::kBlack);
  EXPECT_EQ(shade(21, r), CellShade::kBlack);
}

TEST(GridGeometry, IndexesRowMajorAndRejectsOutsideAndNan) {
  const GridGeometry g = small();
  EXPECT_EQ(g.width, 10);
  EXPECT_EQ(g.height, 5);
  EXPECT_EQ(g.index_of({0.05, 0.05}), 0);
  EXPECT_EQ(g.index_of({0.35, 0.25}), 2 * 10 + 3);
  EXPECT_EQ(g.index_of({-0.01, 0.2}), -1);
  EXPECT_EQ(g.index_of({1.0, 0.2}), -1);
  EXPECT_EQ(g.index_of({std::nan(""), 0.2}), -1);
  const Vec2 c = g.centre(23);
  EXPECT_NEAR(c.x(), 0.35, 1e-12);
  EXPECT_NEAR(c.y(), 0.25, 1e-12);
}

TEST(OccupancyGrid, OneHitIsGreyForOneCycleThenFades) {
  OccupancyGrid g(small(), {});
  g.begin_cycle(1);
  ASSERT_TRUE(g.hit({0.05, 0.05}));
  EXPECT_EQ(g.value(0), 1);  // -1 + 2
  EXPECT_EQ(shade(g.value(0), g.rule()), CellShade::kGrey);
  g.begin_cycle(2);
  EXPECT_EQ(g.value(0), 0);
  EXPECT_EQ(shade(g.value(0), g.rule()), CellShade::kHidden);
  g.begin_cycle(3);
  EXPECT_EQ(g.value(0), -1);
  EXPECT_FALSE(g.hit({5.0, 5.0}));  // outside
}

TEST(OccupancyGrid, HitEveryCycleTurnsBlackAfterTwentyOneCyclesAndStays) {
  OccupancyGrid g(small(), {});
  for (Tick t = 1; t <= 21; ++t) {
    g.begin_cycle(t);
    g.hit_cell(7);
    EXPECT_EQ(g.value(7), std::min(21, static_cast<int>(t)));  // decay 1, hit 2: +1 per cycle from -1
  }
  EXPECT_EQ(shade(g.value(7), g.rule()), CellShade::kBlack);
  g.begin_cycle(100000);
  EXPECT_EQ(g.value(7), 20 + 1);  // persisted (20 and above never decay)
}

TEST(OccupancyGrid, TwoHitsInOneCycleCountTwice) {
  OccupancyGrid g(small(), {});
  g.begin_cycle(1);
  g.hit_cell(3);
  g.hit_cell(3);
  EXPECT_EQ(g.value(3), 3);
}

TEST(OccupancyGrid, LazyDecayEqualsTheEagerRuleOnRandomHits) {
  const GridGeometry geo = small();
  OccupancyGrid lazy(geo, {});
  EagerGrid eager(geo.cells());
  Rng rng(7);
  for (Tick t = 1; t <= 3000; ++t) {
    std::vector<std::uint32_t> hits;
    // Clustered hits: some cells are hit often (they go black), others rarely (they fade).
    const int n = static_cast<int>(rng.below(6));
    for (int k = 0; k < n; ++k) hits.push_back(static_cast<std::uint32_t>(rng.below(rng.uniform() < 0.5 ? 5 : 50)));
    eager.cycle(hits);
    lazy.begin_cycle(t);
    for (auto i : hits) lazy.hit_cell(i);
    for (std::uint32_t i = 0; i < geo.cells(); ++i) ASSERT_EQ(lazy.value(i), eager.v[i]) << "cell " << i << " tick " << t;
  }
}

TEST(OccupancyGrid, StampsStayUnambiguousOverMoreThan65536CyclesAndLongJumps) {
  const GridGeometry geo = small();
  OccupancyGrid lazy(geo, {});
  EagerGrid eager(geo.cells());
  Rng rng(11);
  Tick t = 0;
  auto run = [&](Tick until, double hit_probability) {
    while (t < until) {
      ++t;
      std::vector<std::uint32_t> hits;
      if (rng.uniform() < hit_probability) hits.push_back(static_cast<std::uint32_t>(rng.below(geo.cells())));
      eager.cycle(hits);
      lazy.begin_cycle(t);
      for (auto i : hits) lazy.hit_cell(i);
    }
  };
  run(70000, 0.02);  // beyond the 16-bit stamp range, with cells left untouched for tens of thousands of cycles
  for (std::uint32_t i = 0; i < geo.cells(); ++i) ASSERT_EQ(lazy.value(i), eager.v[i]) << i;
  // A jump of 100000 cycles at once (a consumer that starts late).
  lazy.begin_cycle(t + 100000);
  for (int k = 0; k < 30; ++k) eager.cycle({});  // 30 cycles settle everything below 20 at -1
  for (std::uint32_t i = 0; i < geo.cells(); ++i) ASSERT_EQ(lazy.value(i), eager.v[i]) << i;
}

TEST(OccupancyGrid, ChangesListEachRaisedCellOnceUntilCleared) {
  OccupancyGrid g(small(), {}, 3);
  g.begin_cycle(1);
  g.hit_cell(4);
  g.hit_cell(4);
  g.hit_cell(9);
  EXPECT_EQ(g.changes(), (std::vector<std::uint32_t>{4, 9}));
  g.clear_changes();
  EXPECT_TRUE(g.changes().empty());
  g.begin_cycle(2);
  g.hit_cell(9);
  EXPECT_EQ(g.changes(), (std::vector<std::uint32_t>{9}));
  // Beyond the capacity: overflow (the consumer needs a snapshot), never an allocation.
  g.hit_cell(1);
  g.hit_cell(2);
  g.hit_cell(3);
  EXPECT_EQ(g.changes().size(), 3u);
  EXPECT_TRUE(g.changes_overflowed());
  g.clear_changes();
  EXPECT_FALSE(g.changes_overflowed());
}

TEST(OccupancyGrid, ACellAtTheCapIsNoChange) {
  OccupancyGrid g(small(), {});
  for (Tick t = 1; t <= 25; ++t) {
    g.begin_cycle(t);
    g.hit_cell(0);
  }
  g.clear_changes();
  g.begin_cycle(26);
  g.hit_cell(0);  // 21 stays 21
  EXPECT_TRUE(g.changes().empty());
}

TEST(OccupancyGrid, SnapshotListsEveryCellAboveMinusOneWithItsCurrentValue) {
  OccupancyGrid g(small(), {});
  g.begin_cycle(1);
  g.hit_cell(2);
  g.hit_cell(5);
  g.hit_cell(5);
  g.begin_cycle(3);  // cell 2: 1 -> -1; cell 5: 3 -> 1
  std::vector<std::uint32_t> cells;
  std::vector<std::int8_t> values;
  g.snapshot(cells, values);
  EXPECT_EQ(cells, (std::vector<std::uint32_t>{5}));
  EXPECT_EQ(values, (std::vector<std::int8_t>{1}));
}

// What the HMI bridge does: apply each robot's incremental updates (cells the
// update lists, values at the update's tick) to a merged grid with merge_max,
// and get exactly the cell-wise maximum of the robots' own maps.
TEST(OccupancyGrid, MergingUpdatesGivesTheCellWiseMaximumOfTheRobotsMaps) {
  const GridGeometry geo = small();
  std::vector<OccupancyGrid> robots(3, OccupancyGrid(geo, {}));
  std::vector<OccupancyGrid> replicas(3, OccupancyGrid(geo, {}));  // a consumer applying one robot's updates with assign
  OccupancyGrid merged(geo, {});
  Rng rng(3);
  for (Tick t = 1; t <= 2000; ++t) {
    for (std::size_t r = 0; r < robots.size(); ++r) {
      robots[r].begin_cycle(t);
      const int n = static_cast<int>(rng.below(4));
      for (int k = 0; k < n; ++k) robots[r].hit_cell(static_cast<std::uint32_t>(rng.below(r == 0 ? 8 : 40)));
      // Robots publish every 5 cycles (the changed cells, values now).
      if (t % 5 == r) {
        for (auto i : robots[r].changes()) {
          merged.merge_max(i, robots[r].value(i), t);
          replicas[r].assign(i, robots[r].value(i), t);
        }
        robots[r].clear_changes();
      }
    }
    merged.begin_cycle(t);
    if (t % 5 != 4) continue;  // compare once every robot has published its latest changes
    for (std::uint32_t i = 0; i < geo.cells(); ++i) {
      int expected = -1;
      for (std::size_t r = 0; r < robots.size(); ++r) {
        replicas[r].begin_cycle(t);
        expected = std::max(expected, replicas[r].value(i));
      }
      ASSERT_EQ(merged.value(i), expected) << "cell " << i << " tick " << t;
    }
  }
  // And each replica equals its robot's map at the publishing ticks.
  for (std::size_t r = 0; r < robots.size(); ++r) {
    robots[r].begin_cycle(2001);
    for (auto i : robots[r].changes()) replicas[r].assign(i, robots[r].value(i), 2001);
    replicas[r].begin_cycle(2001);
    for (std::uint32_t i = 0; i < geo.cells(); ++i) ASSERT_EQ(replicas[r].value(i), robots[r].value(i));
  }
}

TEST(OccupancyGrid, AssignOfAnOlderUpdateAppliesTheDecaySinceThen) {
  OccupancyGrid g(small(), {});
  g.begin_cycle(100);
  g.assign(4, 10, 95);  // held 10 after cycle 95: 5 cycles of decay since
  EXPECT_EQ(g.value(4), 5);
  g.assign(5, 20, 50);  // black: no decay
  EXPECT_EQ(g.value(5), 20);
  g.assign(6, 30, 100);  // clamped to the rule's range
  EXPECT_EQ(g.value(6), 21);
}

TEST(OccupancyGrid, RefusesAnInvalidGeometry) {
  EXPECT_THROW(OccupancyGrid(GridGeometry{}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace usar
