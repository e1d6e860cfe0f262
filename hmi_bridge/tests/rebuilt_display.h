#pragma once

// MergedMap::display() as it was before it kept images (a full rebuild from every cell the map
// holds, at every read): kept only as the baseline of hmi_bridge/bench/map_display_bench.cpp.
// Built on the map's public snapshot(), which lists the same cells the old loop visited (the
// cells above -1 at `now`) with their values. Not for use outside tests and benchmarks.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hmi_bridge/core/merged_map.h"

namespace usar::bridge::test {

inline foxglove::GridImage rebuilt_display(const MergedMap& map, Tick now, double resolution,
                                           int persist_threshold = OccupancyRule{}.persist_threshold) {
  foxglove::GridImage img;
  if (!map.geometry()) return img;
  OccupancyRule rule;
  rule.persist_threshold = persist_threshold;
  const GridGeometry& g = *map.geometry();
  const int factor = std::max(1, static_cast<int>(std::lround(resolution / g.resolution)));
  img.resolution = g.resolution * factor;
  const auto width = static_cast<std::uint32_t>(g.width);
  img.width = (width + factor - 1) / factor;
  img.height = (static_cast<std::uint32_t>(g.height) + factor - 1) / factor;
  img.origin_x = g.origin_x;
  img.origin_y = g.origin_y;
  img.classes.assign(static_cast<std::size_t>(img.width) * img.height, 0);
  static thread_local std::vector<std::uint32_t> cells;
  static thread_local std::vector<std::int8_t> values;
  map.snapshot(now, cells, values);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const CellShade s = shade(values[i], rule);
    if (s == CellShade::kHidden) continue;
    const std::uint8_t cls = s == CellShade::kBlack ? 2 : 1;
    const std::uint32_t x = (cells[i] % width) / factor, y = (cells[i] / width) / factor;
    auto& d = img.classes[static_cast<std::size_t>(y) * img.width + x];
    d = std::max(d, cls);
  }
  return img;
}

}  // namespace usar::bridge::test
