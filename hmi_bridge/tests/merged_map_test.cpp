#include "hmi_bridge/core/merged_map.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "common/core/occupancy_grid.h"
#include "common/core/rng.h"
#include "common/tests/occupancy_vectors.h"

namespace usar::bridge {
namespace {

GridGeometry geometry() { return {0.5, 10, 10, 0.0, 0.0}; }

// A reference: one robot's thesis map, cell by cell, decaying every tick.
struct ReferenceMap {
  std::vector<int> v = std::vector<int>(100, -1);
  void hit(int c) { v[c] = std::min(21, v[c] + 2); }
  void tick() {
    for (auto& x : v)
      if (x < 20 && x > -1) --x;
  }
};

TEST(MergedMap, DecaysLazilyExactlyLikeTheThesisRule) {
  MergedMap m;
  ASSERT_TRUE(m.apply(geometry(), 10, {5}, {7}));
  EXPECT_EQ(m.value(5, 10), 7);
  EXPECT_EQ(m.value(5, 13), 4);
  EXPECT_EQ(m.value(5, 17), 0);
  EXPECT_EQ(m.value(5, 18), -1);
  EXPECT_EQ(m.value(5, 1000), -1);
  ASSERT_TRUE(m.apply(geometry(), 10, {6}, {20}));
  EXPECT_EQ(m.value(6, 5000), 20) << "black cells (>= 20) never decay";
}

TEST(MergedMap, IsTheCellWiseMaximumOfTheRobotsMapsWhateverTheOrder) {
  // Two robots hit cells at random; each publishes its changed cells per tick.
  Rng rng(3);
  ReferenceMap a, b;
  MergedMap merged;
  struct Update {
    Tick tick;
    std::vector<std::uint32_t> cells;
    std::vector<std::int8_t> values;
  };
  std::vector<Update> updates;
  for (Tick t = 1; t <= 200; ++t) {
    a.tick();
    b.tick();
    Update ua{t, {}, {}}, ub{t, {}, {}};
    for (int k = 0; k < 3; ++k) {
      const int ca = static_cast<int>(rng.below(100)), cb = static_cast<int>(rng.below(100));
      a.hit(ca);
      b.hit(cb);
      ua.cells.push_back(static_cast<std::uint32_t>(ca));
      ub.cells.push_back(static_cast<std::uint32_t>(cb));
    }
    for (auto c : ua.cells) ua.values.push_back(static_cast<std::int8_t>(a.v[c]));
    for (auto c : ub.cells) ub.values.push_back(static_cast<std::int8_t>(b.v[c]));
    updates.push_back(ua);
    updates.push_back(ub);
  }
  // Deliver out of order (within a few ticks), as two DDS writers may.
  for (std::size_t i = 0; i + 3 < updates.size(); i += 4) std::swap(updates[i], updates[i + 3]);
  for (const auto& u : updates) ASSERT_TRUE(merged.apply(geometry(), u.tick, u.cells, u.values));
  for (std::uint32_t c = 0; c < 100; ++c)
    EXPECT_EQ(merged.value(c, 200), std::max(a.v[c], b.v[c])) << "cell " << c;
}

TEST(MergedMap, IncrementalChangesIncludeHitsAndCellsDecayHides) {
  MergedMap m;
  std::vector<std::uint32_t> cells;
  std::vector<std::int8_t> values;
  m.apply(geometry(), 1, {1, 2}, {3, 21});
  m.take_changes(1, cells, values);
  EXPECT_EQ(cells, (std::vector<std::uint32_t>{1, 2}));
  m.take_changes(2, cells, values);
  EXPECT_TRUE(cells.empty()) << "nothing changed class";
  m.take_changes(4, cells, values);
  ASSERT_EQ(cells, std::vector<std::uint32_t>{1}) << "cell 1 reached 0 at tick 4: hidden";
  EXPECT_EQ(values, std::vector<std::int8_t>{0});
  m.snapshot(10, cells, values);
  EXPECT_EQ(cells, std::vector<std::uint32_t>{2});
  EXPECT_EQ(m.known_cells(10), 1u);
}

TEST(MergedMap, RefusesForeignGeometryAndBadIndices) {
  MergedMap m;
  ASSERT_TRUE(m.apply(geometry(), 1, {1}, {3}));
  EXPECT_FALSE(m.apply({0.1, 10, 10, 0, 0}, 1, {1}, {3}));
  EXPECT_TRUE(m.apply(geometry(), 2, {1000000}, {5})) << "out-of-range cells are skipped";
  EXPECT_EQ(m.value(1000000, 2), -1);
  MergedMap empty;
  EXPECT_FALSE(empty.apply({0.1, 0, 10, 0, 0}, 1, {}, {}));
}

// The bridge's merged map and the robots' own grid (common/core/occupancy_grid.h)
// follow the one map rule: robots build OccupancyGrids from hits and publish
// their changed cells every cycle (now and then a snapshot), as controllers do; the
// merged map and an OccupancyGrid merging the same updates with merge_max hold
// the same cells, and both are the cell-wise maximum of the robots' maps.
TEST(MergedMap, HoldsTheSameCellsAsTheRobotGridMergingTheSameUpdates) {
  const GridGeometry geo = GridGeometry::covering(0.0, 0.0, 3.0, 2.0, 0.1);  // 30 x 20 cells
  std::vector<OccupancyGrid> robots(3, OccupancyGrid(geo, {}));
  OccupancyGrid grid(geo, {});
  MergedMap merged;
  Rng rng(5);
  std::vector<std::uint32_t> cells, grid_cells;
  std::vector<std::int8_t> values, grid_values;
  for (Tick t = 1; t <= 1500; ++t) {
    for (std::size_t r = 0; r < robots.size(); ++r) {
      OccupancyGrid& robot = robots[r];
      robot.begin_cycle(t);
      // Some cells are hit often (black), others now and then (grey, fading).
      const int n = static_cast<int>(rng.below(5));
      for (int k = 0; k < n; ++k)
        robot.hit_cell(static_cast<std::uint32_t>(rng.below(rng.uniform() < 0.3 ? 12 : geo.cells())));
      if (t % 97 == r) {  // now and then a snapshot, else the changed cells (both with values now)
        robot.snapshot(cells, values);
      } else {
        cells = robot.changes();
        values.clear();
        for (auto c : cells) values.push_back(static_cast<std::int8_t>(robot.value(c)));
      }
      robot.clear_changes();
      ASSERT_TRUE(merged.apply(geo, t, cells, values));
      for (std::size_t i = 0; i < cells.size(); ++i) grid.merge_max(cells[i], values[i], t);
    }
    grid.begin_cycle(t);
    for (std::uint32_t c = 0; c < geo.cells(); ++c)
      ASSERT_EQ(merged.value(c, t), grid.value(c)) << "cell " << c << " tick " << t;
    merged.snapshot(t, cells, values);
    grid.snapshot(grid_cells, grid_values);
    std::vector<std::pair<std::uint32_t, int>> a, b;
    for (std::size_t i = 0; i < cells.size(); ++i) a.emplace_back(cells[i], values[i]);
    for (std::size_t i = 0; i < grid_cells.size(); ++i) b.emplace_back(grid_cells[i], grid_values[i]);
    std::sort(a.begin(), a.end());
    ASSERT_EQ(a, b) << "tick " << t;
    for (std::uint32_t c = 0; c < geo.cells(); ++c) {
      int expected = OccupancyRule::kMin;
      for (const auto& robot : robots) expected = std::max(expected, robot.value(c));
      ASSERT_EQ(merged.value(c, t), expected) << "cell " << c << " tick " << t;
    }
  }
}

// The map rule's test vectors (common/tests/data/occupancy_vectors.json), which
// the robots' grid and the console's map are checked against too: one stream,
// and several sources merged in any order.
TEST(MergedMap, HoldsTheCellsTheMapRuleVectorsExpect) {
  const test::OccupancyVectors dut = test::load_occupancy_vectors();
  std::vector<test::VectorSequence> sequences = dut.streams;
  sequences.insert(sequences.end(), dut.merges.begin(), dut.merges.end());
  ASSERT_GT(sequences.size(), dut.streams.size());
  for (const auto& seq : sequences) {
    SCOPED_TRACE(seq.name);
    MergedMap m(dut.rule.persist_threshold);
    std::vector<std::uint32_t> cells;
    std::vector<std::int8_t> values;
    for (const auto& st : seq.steps) {
      if (st.kind == test::VectorStep::Kind::kUpdate) {
        ASSERT_TRUE(m.apply(dut.geometry, st.tick, st.cells, st.values));
        continue;
      }
      const std::vector<int> expected = st.expected_values(dut.geometry.cells());
      std::size_t shown = 0;
      for (std::uint32_t c = 0; c < expected.size(); ++c) {
        EXPECT_EQ(m.value(c, st.tick), expected[c]) << "cell " << c << " at tick " << st.tick;
        shown += expected[c] > 0 ? 1 : 0;
      }
      EXPECT_EQ(m.known_cells(st.tick), shown) << "at tick " << st.tick;
      m.snapshot(st.tick, cells, values);
      std::vector<std::pair<std::uint32_t, int>> listed;
      for (std::size_t i = 0; i < cells.size(); ++i) listed.emplace_back(cells[i], values[i]);
      std::sort(listed.begin(), listed.end());
      EXPECT_EQ(listed, st.expected) << "snapshot at tick " << st.tick;
    }
  }
}

TEST(MergedMap, DisplayDownsamplesToTheHighestClass) {
  MergedMap m;
  m.apply(geometry(), 1, {0, 1, 11, 55}, {3, 21, 5, 3});
  const auto img = m.display(1, 1.0);
  EXPECT_EQ(img.width, 5u);
  EXPECT_EQ(img.height, 5u);
  EXPECT_DOUBLE_EQ(img.resolution, 1.0);
  EXPECT_EQ(img.classes[0], 2) << "cells 0, 1, 11 fall into display cell 0; 1 is black";
  EXPECT_EQ(img.classes[2 * 5 + 2], 1);
}

}  // namespace
}  // namespace usar::bridge
