// The robots' occupancy grid (common/core/occupancy_grid.h) against the map
// rule's test vectors (common/tests/data/occupancy_vectors.json), which the
// HMI bridge's merged map (hmi_bridge/tests/merged_map_test.cpp) and the
// console's map (tests/js/console_units_test.cjs) are checked against too.
#include <gtest/gtest.h>

#include "common/core/occupancy_grid.h"
#include "common/tests/occupancy_vectors.h"

namespace usar {
namespace {

using test::VectorStep;

class OccupancyVectorsTest : public ::testing::Test {
 protected:
  // Runs a sequence on a fresh grid: updates with `apply` (assign or merge_max),
  // hits cycle by cycle; every expectation compared cell by cell and as a snapshot.
  template <class Apply>
  void run(const test::VectorSequence& seq, Apply apply) {
    SCOPED_TRACE(seq.name);
    OccupancyGrid grid(dut_.geometry, dut_.rule);
    std::vector<std::uint32_t> cells;
    std::vector<std::int8_t> values;
    for (const VectorStep& st : seq.steps) {
      switch (st.kind) {
        case VectorStep::Kind::kUpdate:
          for (std::size_t i = 0; i < st.cells.size(); ++i) apply(grid, st.cells[i], st.values[i], st.tick);
          break;
        case VectorStep::Kind::kHits:
          grid.begin_cycle(st.tick);
          for (auto c : st.hits) grid.hit_cell(c);
          break;
        case VectorStep::Kind::kExpect: {
          grid.begin_cycle(st.tick);
          const std::vector<int> expected = st.expected_values(dut_.geometry.cells());
          for (std::uint32_t c = 0; c < expected.size(); ++c)
            EXPECT_EQ(grid.value(c), expected[c]) << "cell " << c << " at tick " << st.tick;
          grid.snapshot(cells, values);
          std::vector<std::pair<std::uint32_t, int>> listed;
          for (std::size_t i = 0; i < cells.size(); ++i) listed.emplace_back(cells[i], values[i]);
          EXPECT_EQ(listed, st.expected) << "snapshot at tick " << st.tick;
          break;
        }
      }
    }
  }

  const test::OccupancyVectors dut_ = test::load_occupancy_vectors();
};

TEST_F(OccupancyVectorsTest, TheRuleDecaysAndShadesAsTheVectorsSay) {
  ASSERT_FALSE(dut_.decay.empty());
  for (const auto& [v, stamp, now, expected] : dut_.decay)
    EXPECT_EQ(dut_.rule.decayed(static_cast<int>(v), static_cast<Tick>(stamp), static_cast<Tick>(now)), expected)
        << v << " after " << stamp << ", at " << now;
  for (const auto& [v, expected] : dut_.shade) EXPECT_EQ(static_cast<int>(shade(v, dut_.rule)), expected) << v;
}

TEST_F(OccupancyVectorsTest, GridGeometryIndexesAndCentresAsTheVectorsSay) {
  for (const auto& [p, expected] : dut_.index) EXPECT_EQ(dut_.geometry.index_of(p), expected) << p.transpose();
  for (const auto& [cell, expected] : dut_.centre) {
    EXPECT_NEAR(dut_.geometry.centre(cell).x(), expected.x(), 1e-12) << cell;
    EXPECT_NEAR(dut_.geometry.centre(cell).y(), expected.y(), 1e-12) << cell;
  }
}

TEST_F(OccupancyVectorsTest, AConsumerAssigningOneStreamHoldsTheExpectedCells) {
  ASSERT_FALSE(dut_.streams.empty());
  for (const auto& seq : dut_.streams)
    run(seq, [](OccupancyGrid& g, std::uint32_t c, int v, Tick t) { g.assign(c, v, t); });
}

TEST_F(OccupancyVectorsTest, MergingOneStreamHoldsTheSameCells) {
  for (const auto& seq : dut_.streams)
    run(seq, [](OccupancyGrid& g, std::uint32_t c, int v, Tick t) { g.merge_max(c, v, t); });
}

TEST_F(OccupancyVectorsTest, MergingSeveralSourcesGivesTheExpectedMaximum) {
  ASSERT_FALSE(dut_.merges.empty());
  for (const auto& seq : dut_.merges)
    run(seq, [](OccupancyGrid& g, std::uint32_t c, int v, Tick t) { g.merge_max(c, v, t); });
}

TEST_F(OccupancyVectorsTest, ARobotsHitsGiveTheExpectedCells) {
  ASSERT_FALSE(dut_.hits.empty());
  for (const auto& seq : dut_.hits) run(seq, [](OccupancyGrid&, std::uint32_t, int, Tick) {});
}

}  // namespace
}  // namespace usar
