// The tiled occupancy grid (common/core/occupancy_grid.h, storage in
// common/core/tiled_grid.h) against the dense grid it replaced
// (common/tests/dense_occupancy_grid.h, kept only as this reference): the same
// inputs give the same value in every cell, the same snapshots, the same change
// lists and overflow flags, on the map rule's recorded vectors
// (common/tests/data/occupancy_vectors.json), on a robot's simulated scans over
// more than 65,536 cycles and on a consumer's assign/merge/reset stream. And the
// memory it holds grows with the area seen, not with the arena.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "common/core/occupancy_grid.h"
#include "common/core/rng.h"
#include "common/core/tiled_grid.h"
#include "common/tests/dense_occupancy_grid.h"
#include "common/tests/occupancy_vectors.h"

namespace usar {
namespace {

using test::DenseOccupancyGrid;

// Every cell, the snapshot, the counts, the change list and its overflow flag.
void expect_same(const OccupancyGrid& tiled, const DenseOccupancyGrid& dense, const char* where) {
  SCOPED_TRACE(where);
  ASSERT_EQ(tiled.now(), dense.now());
  const auto n = static_cast<std::uint32_t>(dense.geometry().cells());
  std::size_t differing = 0;
  for (std::uint32_t i = 0; i < n; ++i)
    if (tiled.value(i) != dense.value(i) && ++differing <= 5)
      ADD_FAILURE() << "cell " << i << ": tiled " << tiled.value(i) << ", dense " << dense.value(i) << " at cycle "
                    << dense.now();
  ASSERT_EQ(differing, 0u);
  std::vector<std::uint32_t> tc, dc;
  std::vector<std::int8_t> tv, dv;
  tiled.snapshot(tc, tv);
  dense.snapshot(dc, dv);
  EXPECT_EQ(tc, dc);
  EXPECT_EQ(tv, dv);
  for (int v : {-1, 0, 1, 10, 20, 21}) EXPECT_EQ(tiled.count_at_least(v), dense.count_at_least(v)) << v;
  EXPECT_EQ(tiled.changes(), dense.changes());
  EXPECT_EQ(tiled.changes_overflowed(), dense.changes_overflowed());
}

struct Box {
  double x0, y0, x1, y1;
};

// Range along (dx, dy) from (px, py) to the nearest box, or infinity.
double ray_range(double px, double py, double dx, double dy, const std::vector<Box>& boxes) {
  double best = std::numeric_limits<double>::infinity();
  for (const Box& b : boxes) {
    double t0 = 0.0, t1 = best;
    for (int axis = 0; axis < 2; ++axis) {
      const double p = axis == 0 ? px : py, d = axis == 0 ? dx : dy;
      const double lo = axis == 0 ? b.x0 : b.y0, hi = axis == 0 ? b.x1 : b.y1;
      if (std::abs(d) < 1e-12) {
        if (p < lo || p > hi) t0 = t1 + 1.0;
        continue;
      }
      double a = (lo - p) / d, c = (hi - p) / d;
      if (a > c) std::swap(a, c);
      t0 = std::max(t0, a);
      t1 = std::min(t1, c);
    }
    if (t0 <= t1 && t0 > 0.0) best = t0;
  }
  return best;
}

TEST(SparseMap, EqualsTheDenseMapOnTheRecordedVectors) {
  const test::OccupancyVectors vectors = test::load_occupancy_vectors();
  std::size_t sequences = 0;
  auto run = [&](const test::VectorSequence& seq, bool merge) {
    SCOPED_TRACE(seq.name);
    OccupancyGrid tiled(vectors.geometry, vectors.rule);
    DenseOccupancyGrid dense(vectors.geometry, vectors.rule);
    for (const test::VectorStep& st : seq.steps) {
      switch (st.kind) {
        case test::VectorStep::Kind::kUpdate:
          for (std::size_t i = 0; i < st.cells.size(); ++i) {
            if (merge) {
              tiled.merge_max(st.cells[i], st.values[i], st.tick);
              dense.merge_max(st.cells[i], st.values[i], st.tick);
            } else {
              tiled.assign(st.cells[i], st.values[i], st.tick);
              dense.assign(st.cells[i], st.values[i], st.tick);
            }
          }
          break;
        case test::VectorStep::Kind::kHits:
          tiled.begin_cycle(st.tick);
          dense.begin_cycle(st.tick);
          for (auto c : st.hits) {
            tiled.hit_cell(c);
            dense.hit_cell(c);
          }
          break;
        case test::VectorStep::Kind::kExpect:
          tiled.begin_cycle(st.tick);
          dense.begin_cycle(st.tick);
          expect_same(tiled, dense, "expectation step");
          break;
      }
    }
    expect_same(tiled, dense, "end of sequence");
    ++sequences;
  };
  for (const auto& seq : vectors.streams) run(seq, false);
  for (const auto& seq : vectors.streams) run(seq, true);
  for (const auto& seq : vectors.merges) run(seq, true);
  for (const auto& seq : vectors.hits) run(seq, false);
  EXPECT_GT(sequences, 3u);
}

// A robot driving through a 30 m arena of boxes with a 361-beam, 8 m laser, then
// leaving one region untouched for more than 65,536 cycles (the stamps wrap) and
// jumping 100,000 cycles at once: the tiled grid equals the dense grid throughout.
TEST(SparseMap, EqualsTheDenseMapOnARobotsScansOverMoreThan65536Cycles) {
  const GridGeometry geo = GridGeometry::covering(-1.0, -1.0, 31.0, 31.0, 0.02);  // 1600 x 1600 cells
  const OccupancyRule rule{};
  OccupancyGrid tiled(geo, rule, 500);  // a small change list, so it overflows now and then
  DenseOccupancyGrid dense(geo, rule, 500);
  Rng rng(5);
  std::vector<Box> boxes;
  for (int k = 0; k < 60; ++k) {
    const double x = rng.uniform(0.0, 29.0), y = rng.uniform(0.0, 29.0);
    boxes.push_back({x, y, x + rng.uniform(0.1, 1.0), y + rng.uniform(0.1, 1.0)});
  }
  boxes.push_back({-0.5, -0.5, 30.5, 0.0});  // the arena's walls
  boxes.push_back({-0.5, 30.0, 30.5, 30.5});
  boxes.push_back({-0.5, -0.5, 0.0, 30.5});
  boxes.push_back({30.0, -0.5, 30.5, 30.5});
  std::size_t hits = 0, overflows = 0;
  auto drive = [&](Tick from, Tick to, double cx, double cy, double radius, int beams) {
    for (Tick t = from; t < to; ++t) {
      const double a = 0.001 * static_cast<double>(t);
      const double px = cx + radius * std::cos(a), py = cy + radius * std::sin(1.3 * a);
      tiled.begin_cycle(t);
      dense.begin_cycle(t);
      for (int b = 0; b < beams; ++b) {
        const double th = 2.0 * 3.141592653589793 * b / beams + a;
        const double dx = std::cos(th), dy = std::sin(th);
        const double r = ray_range(px, py, dx, dy, boxes) + 0.01 * rng.normal();
        if (!(r < 8.0)) continue;
        const Vec2 p(px + r * dx, py + r * dy);
        EXPECT_EQ(tiled.hit(p), dense.hit(p));
        ++hits;
      }
      if (t % 10 == 0) {
        EXPECT_EQ(tiled.changes(), dense.changes()) << "cycle " << t;
        ASSERT_EQ(tiled.changes_overflowed(), dense.changes_overflowed()) << "cycle " << t;
        if (dense.changes_overflowed()) ++overflows;
        tiled.clear_changes();
        dense.clear_changes();
      }
      if (t % 4000 == 0) expect_same(tiled, dense, "while driving");
    }
  };
  drive(1, 3001, 8.0, 8.0, 5.0, 361);          // one region
  drive(3001, 75001, 22.0, 22.0, 3.0, 61);     // another, while the first one's stamps wrap
  expect_same(tiled, dense, "after 75,000 cycles");
  tiled.begin_cycle(175000);                   // a long jump
  dense.begin_cycle(175000);
  expect_same(tiled, dense, "after a jump of 100,000 cycles");
  drive(175001, 176001, 8.0, 22.0, 4.0, 361);  // and a third region
  expect_same(tiled, dense, "at the end");
  EXPECT_GT(hits, 1000000u);
  EXPECT_GT(overflows, 0u);  // the overflow path was taken
  EXPECT_GT(tiled.count_at_least(20), 1000u);
}

// The consumer side: random assign, merge_max and reset on cells spread over the
// grid, with ticks that jump about.
TEST(SparseMap, EqualsTheDenseMapOnAConsumersUpdates) {
  const GridGeometry geo = GridGeometry::covering(0.0, 0.0, 7.0, 5.0, 0.02);  // 350 x 250: partial edge tiles
  OccupancyGrid tiled(geo, {});
  DenseOccupancyGrid dense(geo, {});
  Rng rng(9);
  Tick tick = 0;
  std::size_t resets = 0;
  for (int step = 0; step < 20000; ++step) {
    tick += rng.below(4);
    const Tick at = tick >= 5 ? tick - rng.below(5) : tick;  // updates a little older than the newest
    const int burst = static_cast<int>(rng.below(40));
    const std::uint32_t base = static_cast<std::uint32_t>(rng.below(geo.cells()));
    const bool merge = rng.uniform() < 0.5;
    for (int k = 0; k < burst; ++k) {
      const auto c = static_cast<std::uint32_t>((base + rng.below(3 * static_cast<std::uint64_t>(geo.width))) % geo.cells());
      const int v = static_cast<int>(rng.below(26)) - 3;  // -3..22: some clamped
      if (merge) {
        tiled.merge_max(c, v, at);
        dense.merge_max(c, v, at);
      } else {
        tiled.assign(c, v, at);
        dense.assign(c, v, at);
      }
    }
    if (rng.uniform() < 0.001) {
      tiled.reset();
      dense.reset();
      ++resets;
    }
    if (step % 2000 == 0) expect_same(tiled, dense, "consumer");
  }
  expect_same(tiled, dense, "consumer, at the end");
  EXPECT_GT(resets, 0u);
}

// Memory: a robot's map of a 200 m arena (2 cm cells, 1 m margins: 10,100 x
// 10,100 cells, 408 MB dense) after it has seen a 10 m x 10 m area.
TEST(SparseMap, MemoryGrowsWithTheAreaSeenNotWithTheArena) {
  const GridGeometry geo = GridGeometry::covering(-1.0, -1.0, 201.0, 201.0, 0.02);
  OccupancyGrid tiled(geo, {});
  const std::size_t empty_bytes = tiled.cell_bytes();
  Rng rng(3);
  for (Tick t = 1; t <= 200; ++t) {
    tiled.begin_cycle(t);
    for (int k = 0; k < 361; ++k) tiled.hit(Vec2(rng.uniform(95.0, 105.0), rng.uniform(95.0, 105.0)));
  }
  const std::size_t dense_bytes = geo.cells() * 4;
  const std::size_t seen_bytes = tiled.cell_bytes();
  std::printf("200 m arena, 2 cm cells: dense %zu bytes; tiled: %zu bytes empty, %zu bytes after a 10 x 10 m area "
              "(%zu tiles)\n",
              dense_bytes, empty_bytes, seen_bytes, tiled.tile_count());
  EXPECT_LT(empty_bytes, 120000u);                 // the tile table: 158 x 158 entries of 4 bytes
  EXPECT_LE(tiled.tile_count(), 9u * 9u);          // 10 m = 500 cells: at most 9 tiles of 64 a side
  EXPECT_GE(tiled.tile_count(), 7u * 7u);
  EXPECT_LT(seen_bytes, dense_bytes / 200);        // 1.4 MB against 408 MB
  EXPECT_GT(tiled.count_at_least(1), 300u);  // the last cycle's returns are grey (earlier ones faded)
}

TEST(TiledGrid, ReadsEmptyUntilWrittenAndAllocatesOnlyTheTilesWritten) {
  TiledGrid<int> g(130, 70, -7);  // 3 x 2 tiles, the last column and row partial
  EXPECT_EQ(g.get(129, 69), -7);
  EXPECT_EQ(g.find(0, 0), nullptr);
  EXPECT_EQ(g.tile_count(), 0u);
  g.at(129, 69) = 5;
  EXPECT_EQ(g.tile_count(), 1u);
  EXPECT_EQ(g.get(129, 69), 5);
  EXPECT_EQ(g.get(128, 69), -7);  // same tile, another cell
  EXPECT_EQ(g.find(0, 0), nullptr);
  g.at(1, 0) = 3;
  EXPECT_EQ(g.tile_count(), 2u);
  std::vector<std::array<int, 3>> seen;
  g.for_each_row_major([&](int x, int y, int v) {
    if (v != -7) seen.push_back({x, y, v});
  });
  EXPECT_EQ(seen, (std::vector<std::array<int, 3>>{{1, 0, 3}, {129, 69, 5}}));
  std::size_t cells = 0;
  g.for_each([&](int&) { ++cells; });
  EXPECT_EQ(cells, 64u * 64u + 2u * 6u);  // a whole tile and the 2 x 6 cells of the corner tile inside the grid
  TiledGrid<int> copy = g;
  g.clear();
  EXPECT_EQ(g.tile_count(), 0u);
  EXPECT_EQ(g.get(129, 69), -7);
  EXPECT_EQ(copy.get(129, 69), 5);  // a copy is deep
}

}  // namespace
}  // namespace usar
