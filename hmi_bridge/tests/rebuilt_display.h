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
  if (!map.geometry()) return {};
  OccupancyRule rule;
  rule.persist_threshold = persist_threshold;
  const DisplayRaster r(*map.geometry(), DisplayRaster::factor_for(*map.geometry(), resolution));
  foxglove::GridImage img = r.blank();
  static thread_local std::vector<std::uint32_t> cells;
  static thread_local std::vector<std::int8_t> values;
  map.snapshot(now, cells, values);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const CellShade s = shade(values[i], rule);
    if (s == CellShade::kHidden) continue;
    const std::uint8_t cls = s == CellShade::kBlack ? 2 : 1;
    auto& d = img.classes[r.pixel(cells[i])];
    d = std::max(d, cls);
  }
  return img;
}

}  // namespace usar::bridge::test
