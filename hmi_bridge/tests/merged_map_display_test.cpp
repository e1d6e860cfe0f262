// MergedMap::display() keeps an image per resolution and brings it up to date from the cells
// applied since the last read and the grey cells decay has hidden since; the full rebuild it
// replaced (test::DenseMergedMap::display, the old code) is the reference: the same random updates
// and reads give identical images and identical shown_cell_centres at every read.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/core/rng.h"
#include "hmi_bridge/core/merged_map.h"
#include "hmi_bridge/tests/dense_merged_map.h"

namespace usar::bridge {
namespace {

// Returns the number of reads at which some image differed.
int compare_reads(const MergedMap& map, const test::DenseMergedMap& ref, Tick now, const std::vector<double>& res) {
  int differing = 0;
  for (double r : res) {
    const foxglove::GridImage a = map.display(now, r), b = ref.display(now, r);
    const bool same = a.width == b.width && a.height == b.height && a.resolution == b.resolution &&
                      a.origin_x == b.origin_x && a.origin_y == b.origin_y && a.classes == b.classes;
    const auto ca = shown_cell_centres(a), cb = shown_cell_centres(b);
    bool same_centres = ca.size() == cb.size();
    for (std::size_t i = 0; same_centres && i < ca.size(); ++i)
      same_centres = ca[i] == cb[i];
    if (!same || !same_centres) ++differing;
  }
  return differing;
}

struct DisplayRun {
  int reads = 0, differing = 0, hidden_by_decay = 0;
};

// Several robots' updates (bursts of grey and black values, some late, some beyond the grid,
// some refused for another geometry), reads at the bridge's three resolutions (the viz map's
// 0.1 m, the ROS map's grid resolution, the searched layer's 0.2 m) at ticks that mostly move on,
// with long gaps (decay hides grey cells between reads) and now and then a read at an earlier tick.
DisplayRun random_run(std::uint64_t seed, int persist_threshold) {
  const GridGeometry geo = GridGeometry::covering(-0.5, -0.5, 7.5, 5.5, 0.02);  // 400 x 300 cells
  const std::vector<double> res{0.1, geo.resolution, 0.2};
  MergedMap map(persist_threshold);
  test::DenseMergedMap ref(persist_threshold);
  Rng rng(seed);
  Tick tick = 0;
  DisplayRun run;
  std::size_t shown_before = 0;
  for (int step = 0; step < 3000; ++step) {
    tick += rng.uniform() < 0.03 ? 10 + rng.below(40) : rng.below(3);  // a long gap now and then
    const Tick at = tick >= 8 && rng.uniform() < 0.2 ? tick - rng.below(8) : tick + rng.below(2);
    std::vector<std::uint32_t> cells;
    std::vector<std::int8_t> values;
    const auto base = static_cast<std::uint32_t>(rng.below(geo.cells()));
    const int burst = static_cast<int>(rng.below(rng.uniform() < 0.05 ? 1500 : 40));
    for (int k = 0; k < burst; ++k) {
      cells.push_back(static_cast<std::uint32_t>((base + rng.below(4 * static_cast<std::uint64_t>(geo.width))) %
                                                 (geo.cells() + 10)));
      values.push_back(static_cast<std::int8_t>(static_cast<int>(rng.below(26)) - 3));
    }
    GridGeometry g = geo;
    if (step > 0 && rng.uniform() < 0.01) g.height += 1;  // another geometry: refused by both
    if (map.apply(g, at, cells, values) != ref.apply(g, at, cells, values)) ++run.differing;
    if (rng.uniform() < 0.3) {
      const Tick read = tick >= 30 && rng.uniform() < 0.03 ? tick - rng.below(30) : tick;
      const std::size_t known = ref.known_cells(read);
      if (read == tick && known < shown_before) ++run.hidden_by_decay;
      if (read == tick) shown_before = known;
      ++run.reads;
      run.differing += compare_reads(map, ref, read, res);
    }
  }
  run.differing += compare_reads(map, ref, tick + 5, res);
  run.differing += compare_reads(map, ref, tick + 100, res);  // everything grey has decayed
  return run;
}

TEST(MergedMapDisplay, EqualsTheFullRebuildOnRandomUpdatesAndReads) {
  for (std::uint64_t seed : {3u, 17u, 40u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const DisplayRun run = random_run(seed, 20);
    EXPECT_EQ(run.differing, 0) << "of " << run.reads << " reads";
    EXPECT_GT(run.reads, 500);
    EXPECT_GT(run.hidden_by_decay, 20);  // decay really hid cells between reads
  }
  const DisplayRun other = random_run(5, 12);  // another black threshold (controller.map.black_threshold)
  EXPECT_EQ(other.differing, 0) << "of " << other.reads << " reads";
}

// The one geometry every display image has (MergedMap::display, the references in tests/):
// the size rounds up, the last column and row cover fewer cells, a read finer than the grid is
// the grid itself.
TEST(DisplayRaster, CoversTheGridFromItsOriginInFactorByFactorPixels) {
  const GridGeometry g{0.02, 401, 299, -0.5, 1.5};
  EXPECT_EQ(DisplayRaster::factor_for(g, 0.1), 5u);
  EXPECT_EQ(DisplayRaster::factor_for(g, 0.109), 5u) << "rounded";
  EXPECT_EQ(DisplayRaster::factor_for(g, 0.111), 6u) << "rounded";
  EXPECT_EQ(DisplayRaster::factor_for(g, 0.2), 10u);
  EXPECT_EQ(DisplayRaster::factor_for(g, 0.005), 1u) << "never finer than the grid";
  const DisplayRaster r(g, 5);
  EXPECT_EQ(r.width, 81u);
  EXPECT_EQ(r.height, 60u);
  EXPECT_EQ(r.pixels(), 81u * 60u);
  EXPECT_EQ(r.pixel(0), 0u);
  EXPECT_EQ(r.pixel(4), 0u);
  EXPECT_EQ(r.pixel(5), 1u);
  EXPECT_EQ(r.pixel(400), 80u) << "the last column: one grid cell wide";
  EXPECT_EQ(r.pixel(5 * 401), 81u) << "the sixth grid row starts the second image row";
  EXPECT_EQ(r.pixel(298 * 401 + 400), 81u * 60u - 1);
  const foxglove::GridImage img = r.blank();
  EXPECT_EQ(img.width, 81u);
  EXPECT_EQ(img.height, 60u);
  EXPECT_DOUBLE_EQ(img.resolution, 0.1);
  EXPECT_EQ(img.origin_x, -0.5);
  EXPECT_EQ(img.origin_y, 1.5);
  EXPECT_EQ(img.classes, std::vector<std::uint8_t>(81 * 60, 0));
  const DisplayRaster same(g, 1);
  EXPECT_EQ(same.pixel(298 * 401 + 400), g.cells() - 1);
  EXPECT_EQ(same.blank().resolution, 0.02);
}

// A grey cell is hidden by decay alone, exactly at OccupancyRule::hidden_at, in every image read
// before (the cache must not keep it), also when only another resolution was read in between.
TEST(MergedMapDisplay, AGreyCellFadesWithoutANewUpdate) {
  const GridGeometry g{0.02, 100, 100, 0.0, 0.0};
  MergedMap m;
  ASSERT_TRUE(m.apply(g, 10, {5, 9050}, {3, 20}));  // grey 3 at tick 10: hidden at tick 13; black
  EXPECT_EQ(m.display(10, 0.1).classes[1], 1);
  EXPECT_EQ(m.display(10, 0.02).classes[5], 1);
  EXPECT_EQ(m.display(12, 0.1).classes[1], 1);
  EXPECT_EQ(m.display(13, 0.02).classes[5], 0);
  EXPECT_EQ(m.display(13, 0.1).classes[1], 0);
  EXPECT_EQ(m.display(500, 0.02).classes[9050], 2);  // black stays
  EXPECT_EQ(m.display(500, 0.1).classes[18 * 20 + 10], 2);
  EXPECT_EQ(m.display(11, 0.1).classes[1], 1);      // an earlier read still sees it
}

}  // namespace
}  // namespace usar::bridge
