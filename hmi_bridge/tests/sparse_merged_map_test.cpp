// The bridge's merged map, now tiled (hmi_bridge/core/merged_map.h on
// common/core/tiled_grid.h), against the dense merged map it replaced
// (hmi_bridge/tests/dense_merged_map.h, kept only as this reference): the same
// updates give the same cells at every tick, the same incremental changes (the
// rt/usar/map/merged samples), snapshots and display images; and its memory
// grows with the area seen, not with the arena.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "common/core/rng.h"
#include "common/tests/occupancy_vectors.h"
#include "hmi_bridge/core/merged_map.h"
#include "hmi_bridge/tests/dense_merged_map.h"

namespace usar::bridge {
namespace {

void expect_same(const MergedMap& tiled, const test::DenseMergedMap& dense, Tick now) {
  SCOPED_TRACE("at tick " + std::to_string(now));
  ASSERT_EQ(tiled.geometry().has_value(), dense.geometry().has_value());
  if (!dense.geometry()) return;
  const auto n = static_cast<std::uint32_t>(dense.geometry()->cells());
  std::size_t differing = 0;
  for (std::uint32_t c = 0; c < n; ++c)
    if (tiled.value(c, now) != dense.value(c, now) && ++differing <= 5)
      ADD_FAILURE() << "cell " << c << ": tiled " << tiled.value(c, now) << ", dense " << dense.value(c, now);
  ASSERT_EQ(differing, 0u);
  EXPECT_EQ(tiled.value(n, now), dense.value(n, now));  // beyond the grid
  std::vector<std::uint32_t> tc, dc;
  std::vector<std::int8_t> tv, dv;
  tiled.snapshot(now, tc, tv);
  dense.snapshot(now, dc, dv);
  EXPECT_EQ(tc, dc);
  EXPECT_EQ(tv, dv);
  EXPECT_EQ(tiled.known_cells(now), dense.known_cells(now));
  for (double resolution : {0.1, dense.geometry()->resolution}) {
    const foxglove::GridImage a = tiled.display(now, resolution), b = dense.display(now, resolution);
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    EXPECT_EQ(a.resolution, b.resolution);
    EXPECT_EQ(a.classes, b.classes);
  }
}

// Several robots' updates (increments and snapshots, some late, some refused for
// their geometry) over a grid with partial edge tiles, read at ticks that go back
// and forth; the incremental changes are taken as the bridge does, 2 Hz or so.
TEST(SparseMergedMap, EqualsTheDenseMergedMapOnSeveralRobotsUpdates) {
  const GridGeometry geo = GridGeometry::covering(-0.5, -0.5, 9.5, 6.5, 0.02);  // 500 x 350 cells
  MergedMap tiled;
  test::DenseMergedMap dense;
  Rng rng(21);
  Tick tick = 0;
  std::size_t changes = 0, refused = 0;
  for (int step = 0; step < 6000; ++step) {
    tick += rng.below(3);
    const Tick at = tick >= 8 ? tick - rng.below(8) : tick;  // a late update now and then
    std::vector<std::uint32_t> cells;
    std::vector<std::int8_t> values;
    const auto base = static_cast<std::uint32_t>(rng.below(geo.cells()));
    const int burst = static_cast<int>(rng.below(rng.uniform() < 0.05 ? 2000 : 60));
    for (int k = 0; k < burst; ++k) {
      cells.push_back(static_cast<std::uint32_t>((base + rng.below(5 * static_cast<std::uint64_t>(geo.width))) %
                                                 (geo.cells() + 10)));  // a few beyond the grid
      values.push_back(static_cast<std::int8_t>(static_cast<int>(rng.below(26)) - 3));
    }
    GridGeometry g = geo;
    if (step > 0 && rng.uniform() < 0.01) g.width += 1;  // another geometry: refused
    const bool a = tiled.apply(g, at, cells, values), b = dense.apply(g, at, cells, values);
    ASSERT_EQ(a, b);
    if (!a) ++refused;
    if (step % 7 == 0) {
      std::vector<std::uint32_t> tc, dc;
      std::vector<std::int8_t> tv, dv;
      tiled.take_changes(tick, tc, tv);
      dense.take_changes(tick, dc, dv);
      ASSERT_EQ(tc, dc) << "step " << step;
      ASSERT_EQ(tv, dv) << "step " << step;
      changes += tc.size();
    }
    if (step % 1000 == 0) {
      expect_same(tiled, dense, tick);
      expect_same(tiled, dense, tick >= 30 ? tick - 30 : 0);  // read at an earlier tick
    }
  }
  expect_same(tiled, dense, tick);
  expect_same(tiled, dense, tick + 100);
  EXPECT_GT(changes, 10000u);
  EXPECT_GT(refused, 10u);
}

TEST(SparseMergedMap, EqualsTheDenseMergedMapOnTheRecordedMerges) {
  const usar::test::OccupancyVectors vectors = usar::test::load_occupancy_vectors();
  ASSERT_FALSE(vectors.merges.empty());
  for (const auto* list : {&vectors.streams, &vectors.merges})
    for (const auto& seq : *list) {
      SCOPED_TRACE(seq.name);
      MergedMap tiled(vectors.rule.persist_threshold);
      test::DenseMergedMap dense(vectors.rule.persist_threshold);
      for (const auto& st : seq.steps) {
        if (st.kind == usar::test::VectorStep::Kind::kUpdate) {
          ASSERT_EQ(tiled.apply(vectors.geometry, st.tick, st.cells, st.values),
                    dense.apply(vectors.geometry, st.tick, st.cells, st.values));
        } else if (st.kind == usar::test::VectorStep::Kind::kExpect) {
          expect_same(tiled, dense, st.tick);
        }
      }
    }
}

// A 199 m arena (10,000 x 10,000 cells of 2 cm with the controllers' 0.5 m
// margins, the most the merged map accepts since rt/map's full-resolution image
// is dense; 1.1 GB as dense arrays) after the fleet has seen 20 x 20 m.
TEST(SparseMergedMap, MemoryGrowsWithTheAreaSeenNotWithTheArena) {
  const GridGeometry g = GridGeometry::covering(-0.5, -0.5, 199.5, 199.5, 0.02);
  MergedMap m;
  Rng rng(4);
  for (Tick t = 1; t <= 100; ++t) {
    std::vector<std::uint32_t> cells;
    std::vector<std::int8_t> values;
    for (int k = 0; k < 3000; ++k) {
      const double x = rng.uniform(90.0, 110.0), y = rng.uniform(90.0, 110.0);
      cells.push_back(static_cast<std::uint32_t>(g.index_of({x, y})));
      values.push_back(static_cast<std::int8_t>(rng.below(22)));
    }
    ASSERT_TRUE(m.apply(g, t, cells, values));
  }
  const std::size_t dense_bytes = g.cells() * (1 + 8 + 1 + 1);
  std::printf("merged map, 199 m arena of 2 cm cells: dense %zu bytes, tiled %zu bytes after 20 x 20 m\n", dense_bytes,
              m.cell_bytes());
  EXPECT_LT(m.cell_bytes(), dense_bytes / 100);  // 9.5 MB (8 bytes a cell seen) against 1.1 GB
  EXPECT_GT(m.known_cells(100), 10000u);  // the area is really in the map
}

// A cell keeps 48 bits of tick: a later tick is refused, not wrapped (control: the largest one is applied).
TEST(SparseMergedMap, RefusesAnUpdateWhoseTickItCannotStore) {
  const GridGeometry g{0.5, 10, 10, 0.0, 0.0};
  MergedMap m;
  EXPECT_FALSE(m.apply(g, MergedMap::kMaxTick + 1, {5}, {20}));
  EXPECT_EQ(m.value(5, MergedMap::kMaxTick + 1), -1);
  ASSERT_TRUE(m.apply(g, MergedMap::kMaxTick, {5}, {7}));
  EXPECT_EQ(m.value(5, MergedMap::kMaxTick), 7);
  EXPECT_EQ(m.value(5, MergedMap::kMaxTick + 3), 4);
}

// What the bridge reports as its map's memory (FleetState_.map_kib) counts the cells and the
// lists of cells, and stays flat while the fleet keeps seeing the same area: every grey cell a
// robot sees again goes back on the list of cells due to fade, and the list must not keep those
// it has passed. Control: new area makes it grow.
TEST(SparseMergedMap, ItsMemoryStaysFlatWhileTheSameAreaIsSeenAgain) {
  const GridGeometry g = GridGeometry::covering(-0.5, -0.5, 20.5, 20.5, 0.05);
  MergedMap m;
  Rng rng(21);
  std::vector<std::uint32_t> changed_cells;
  std::vector<std::int8_t> changed_values;
  const auto look = [&](Tick t, double x0, double x1) {
    std::vector<std::uint32_t> cells;
    std::vector<std::int8_t> values;
    for (int k = 0; k < 2000; ++k) {
      cells.push_back(static_cast<std::uint32_t>(g.index_of({rng.uniform(x0, x1), rng.uniform(0.0, 5.0)})));
      values.push_back(static_cast<std::int8_t>(1 + rng.below(18)));  // grey: each is due to fade
    }
    ASSERT_TRUE(m.apply(g, t, cells, values));
    m.take_changes(t, changed_cells, changed_values);  // the bridge's publish, every tick
  };
  for (Tick t = 1; t <= 200; ++t) look(t, 0.0, 5.0);
  const std::size_t warm = m.bytes();
  EXPECT_GT(warm, m.cell_bytes());  // the lists are counted
  for (Tick t = 201; t <= 1200; ++t) look(t, 0.0, 5.0);
  EXPECT_LE(m.bytes(), warm + warm / 20) << "after 200 ticks " << warm << " bytes";
  for (Tick t = 1201; t <= 1400; ++t) look(t, 10.0, 15.0);  // control: new area
  EXPECT_GT(m.bytes(), warm + warm / 5);
}

}  // namespace
}  // namespace usar::bridge
