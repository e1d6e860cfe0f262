// A controller process's map samples (robot_controller/node/controller_convert.h): a robot's
// full snapshot lists every cell it has seen, so a message that kept the buffers of its largest
// snapshot held a copy of its map; with ten robots in a process, ten. The snapshot's buffers are
// the process's scratch, lent to the message while it is written.
#include <gtest/gtest.h>

#include <vector>

#include "robot_controller/node/controller_convert.h"

namespace usar::controller {
namespace {

namespace msg = usar_msgs::msg::dds_;

OccupancyGrid seen_grid(int rows) {
  OccupancyGrid g(GridGeometry{0.05, 400, 400, 0.0, 0.0}, OccupancyRule{});
  g.begin_cycle(1);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < 400; ++x) g.hit_cell(static_cast<std::uint32_t>(y * 400 + x));
  return g;
}

std::size_t held(const msg::MapUpdate_& m) { return m.cells().capacity() * 4 + m.values().capacity(); }

// Ten robots each publish a snapshot, then an incremental update (as between snapshots): their
// messages end up holding incremental-sized buffers, the scratch one snapshot's. Control: a
// message whose buffers are not given back holds the whole snapshot.
TEST(MapUpdateBuffers, ASnapshotsBuffersStayWithTheProcessNotWithEveryRobotsMessage) {
  OccupancyGrid grid = seen_grid(100);  // 40,000 cells seen
  std::vector<std::uint32_t> scratch_cells, expect_cells;
  std::vector<std::int8_t> scratch_values, expect_values;
  grid.snapshot(expect_cells, expect_values);
  ASSERT_EQ(expect_cells.size(), 40000u);
  grid.clear_changes();
  grid.begin_cycle(2);
  for (std::uint32_t c = 0; c < 50; ++c) grid.hit_cell(200 * 400 + c);  // 50 new cells
  std::vector<msg::MapUpdate_> robots(10);
  for (std::size_t i = 0; i < robots.size(); ++i) {
    msg::MapUpdate_& m = robots[i];
    fill_map_update("robot_" + std::to_string(i + 1), grid, 1, true, scratch_cells, scratch_values, m);
    EXPECT_EQ(m.cells().size(), 40050u);  // what is written: the whole map
    return_snapshot_buffers(m, scratch_cells, scratch_values);
    fill_map_update(m.source(), grid, 2, false, scratch_cells, scratch_values, m);
    EXPECT_EQ(m.cells().size(), 50u);
    return_snapshot_buffers(m, scratch_cells, scratch_values);  // no-op: not a snapshot
    EXPECT_EQ(m.cells().size(), 50u);
    EXPECT_LT(held(m), 4096u) << m.source();
  }
  EXPECT_GE(scratch_cells.capacity(), 40050u);
  EXPECT_GE(scratch_values.capacity(), 40050u);

  msg::MapUpdate_ kept;  // control: written without giving the buffers back
  fill_map_update("robot_11", grid, 1, true, scratch_cells, scratch_values, kept);
  fill_map_update("robot_11", grid, 2, false, scratch_cells, scratch_values, kept);
  EXPECT_GE(held(kept), 40050u * 5u);
}

}  // namespace
}  // namespace usar::controller
