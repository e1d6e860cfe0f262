// The simulated operator plans from the searched area the bridge publishes: on the same inputs
// (the robots' statuses and the bridge's merged map, look by look), the operator's grid
// (SimulatedOperator::grid(), fed through OperatorConsole as usar_operator feeds it) equals the
// bridge's layer (SearchedLayer) and the layer a subscriber rebuilds from its published stream.
#include <gtest/gtest.h>

#include <cmath>

#include "hmi_bridge/core/searched_layer.h"
#include "trials/config/trials_yaml.h"
#include "trials/core/operator_console.h"
#include "trials/core/operator_model.h"

namespace usar::trials {
namespace {

RobotStatus status(const std::string& id, Tick tick, const Pose2D& pose) {
  RobotStatus s;
  s.robot_id = id;
  s.tick = tick;
  s.stamp = SimTime::from_seconds(0.1 * static_cast<double>(tick));
  s.pose = pose;
  return s;
}

// The robots' map: 20 x 20 m of 5 cm cells; walls that some looks see past and some do not.
GridGeometry robot_geometry() {
  GridGeometry g;
  g.resolution = 0.05;
  g.width = 400;
  g.height = 400;
  return g;
}

void wall(const GridGeometry& g, Vec2 a, Vec2 b, std::int8_t value, std::vector<std::uint32_t>& cells,
          std::vector<std::int8_t>& values) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / 0.02));
  for (int k = 0; k <= n; ++k) {
    const auto i = g.index_of(a + (b - a) * (static_cast<double>(k) / n));
    if (i < 0) continue;
    cells.push_back(static_cast<std::uint32_t>(i));
    values.push_back(value);
  }
}

/// Where robot `r` is at look `k`: two robots sweeping the arena, turning as they go.
Pose2D pose_at(int r, int k) {
  const double t = 0.25 * k;
  if (r == 0) return {3.0 + 0.5 * t, 4.0 + 0.2 * t, 0.4 * t};
  return {15.0 - 0.4 * t, 12.0 + 0.1 * std::sin(t), kPi + 0.3 * std::sin(0.5 * t)};
}

TEST(SearchedEquality, TheOperatorsGridEqualsTheBridgesPublishedLayer) {
  const OperatorProfile profile = load_operator_profile(USAR_TRIALS_CONFIG_DIR "/operator.yaml");
  bridge::SearchedConfig sc;  // the bridge's defaults (hmi.searched)
  ASSERT_DOUBLE_EQ(profile.grid_cell_m, sc.cell_m) << "the operator's grid is the bridge's layer";
  ASSERT_DOUBLE_EQ(profile.camera_fov_deg, sc.camera_fov_deg);
  ASSERT_DOUBLE_EQ(profile.search_range_m, sc.range_m);

  const std::vector<std::string> ids{"robot_1", "robot_2"};
  bridge::MergedMap bridge_map;
  bridge::SearchedLayer layer(sc);
  layer.set_arena(20.0, 20.0);
  OperatorConsole console;  // real time: the bridge's merged map, as usar_operator reads rt/usar/merged_map
  console.on_world(20.0, 20.0, ids);
  SimulatedOperator op(profile, ids);
  SearchedArea published(20.0, 20.0, sc.cell_m);  // a subscriber's copy of rt/usar/searched_area
  const GridGeometry g = robot_geometry();
  std::uint32_t merged_seq = 0;

  for (int k = 0; k < 80; ++k) {
    const Tick tick = static_cast<Tick>(5 * k + 1);
    // The robots' map updates reach the bridge, which merges them and publishes the changes.
    std::vector<std::uint32_t> cells;
    std::vector<std::int8_t> values;
    if (k == 3) wall(g, {6.0, 2.0}, {6.0, 9.0}, 21, cells, values);     // black: permanent
    if (k == 10) wall(g, {10.0, 10.0}, {13.0, 14.0}, 8, cells, values);  // grey: decays away
    if (k == 20) wall(g, {2.0, 12.0}, {9.0, 12.5}, 21, cells, values);
    if (!cells.empty()) {
      ASSERT_TRUE(bridge_map.apply(g, tick, cells, values));
    }
    std::vector<std::uint32_t> changed;
    std::vector<std::int8_t> changed_values;
    bridge_map.take_changes(tick, changed, changed_values);
    if (bridge_map.geometry() && (!changed.empty() || k == 3))
      console.on_map("merged", ++merged_seq, false, g, tick, changed, changed_values);
    // The statuses.
    console.on_clock(SimTime::from_seconds(0.1 * static_cast<double>(tick)));
    std::vector<Pose2D> poses;
    for (int r = 0; r < 2; ++r) {
      poses.push_back(pose_at(r, k));
      console.on_status(status(ids[static_cast<std::size_t>(r)], tick, poses.back()));
    }
    // One look each: the operator at its decision, the bridge at its map publication.
    op.decide(console.view(profile.grid_cell_m, op.attended()));
    layer.look(bridge_map, tick, poses);
    std::vector<std::uint32_t> fresh;
    std::vector<std::int8_t> ones;
    layer.take_changes(fresh, ones);
    for (std::uint32_t c : fresh) published.mark_index(c);
  }

  const SearchedArea& mine = op.grid().area();
  const SearchedArea& bridge = *layer.area();
  ASSERT_EQ(mine.width(), bridge.width());
  ASSERT_EQ(mine.height(), bridge.height());
  std::size_t differ = 0, searched = 0, occluders = 0;
  for (int y = 0; y < static_cast<int>(mine.height()); ++y)
    for (int x = 0; x < static_cast<int>(mine.width()); ++x) {
      searched += mine.searched(x, y) ? 1 : 0;
      occluders += bridge.obstacle(x, y) ? 1 : 0;
      if (mine.searched(x, y) != bridge.searched(x, y) || bridge.searched(x, y) != published.searched(x, y) ||
          mine.obstacle(x, y) != bridge.obstacle(x, y))
        ++differ;
    }
  EXPECT_EQ(differ, 0u) << "cells where the operator's grid, the bridge's layer or the published copy differ";
  EXPECT_GT(searched, 500u) << "the robots searched a good part of the arena";
  EXPECT_GT(occluders, 30u) << "the walls occluded";
  EXPECT_EQ(published.searched_cells(), bridge.searched_cells());

  // Control: the same looks without the map's walls search cells the walls hid, so the comparison can fail.
  SearchedArea blind(20.0, 20.0, sc.cell_m);
  for (int k = 0; k < 80; ++k) blind.look({}, {pose_at(0, k), pose_at(1, k)}, searched_half_fov(sc.camera_fov_deg), sc.range_m);
  EXPECT_GT(blind.searched_cells(), bridge.searched_cells());
}

}  // namespace
}  // namespace usar::trials
