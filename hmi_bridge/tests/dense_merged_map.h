#pragma once

// The bridge's merged map as it was before it became tiled (dense arrays over
// the whole extent, 11 bytes a cell): kept here only as the reference that
// hmi_bridge/core/merged_map.h (tiled) must equal (hmi_bridge/tests/
// sparse_merged_map_test.cpp). Not for use outside tests.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "common/core/occupancy_grid.h"
#include "common/core/sim_time.h"
#include "hmi_bridge/core/foxglove/viz.h"
#include "hmi_bridge/core/merged_map.h"  // DisplayRaster

namespace usar::bridge::test {

inline constexpr std::size_t kMaxCells = 100000000;  // as in merged_map.cpp

class DenseMergedMap {
 public:
  /// `persist_threshold`: the rule's black threshold (controller.map.black_threshold).
  explicit DenseMergedMap(int persist_threshold = OccupancyRule{}.persist_threshold) {
    rule_.persist_threshold = persist_threshold;
  }

  /// Applies one robot's update. The first update sets the geometry; updates
  /// with a different geometry are refused (returns false).
  bool apply(const GridGeometry& g, Tick tick, const std::vector<std::uint32_t>& cells,
             const std::vector<std::int8_t>& values);

  /// Value of a cell at `now` (-1 if unknown).
  int value(std::uint32_t cell, Tick now) const;

  /// Cells whose merged value changed since the last call, plus cells that
  /// decay has hidden since (value <= 0 now, > 0 before): the merged map's
  /// incremental update at `now`, values as of `now`.
  void take_changes(Tick now, std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values);

  /// Every cell above -1 at `now` (a full snapshot).
  void snapshot(Tick now, std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) const;

  /// Display classes (0 hidden, 1 grey, 2 black) downsampled to `resolution`
  /// (each display cell takes the highest class of the grid cells it covers).
  foxglove::GridImage display(Tick now, double resolution) const;

  const std::optional<GridGeometry>& geometry() const { return geometry_; }
  std::size_t known_cells(Tick now) const;  ///< cells displayed grey or black at `now`

 private:
  int effective(std::uint32_t c, Tick now) const { return rule_.decayed(value_[c], tick_[c], now); }
  OccupancyRule rule_;
  std::optional<GridGeometry> geometry_;
  std::vector<std::int8_t> value_;
  std::vector<Tick> tick_;
  std::vector<std::uint8_t> dirty_flag_;
  std::vector<std::uint32_t> dirty_;
  std::map<Tick, std::vector<std::uint32_t>> expiries_;  ///< tick at which a grey cell would reach 0
  std::vector<std::uint32_t> visible_;  ///< cells that may be above -1 (for snapshots)
  std::vector<std::uint8_t> visible_flag_;
};

inline bool DenseMergedMap::apply(const GridGeometry& g, Tick tick, const std::vector<std::uint32_t>& cells,
                      const std::vector<std::int8_t>& values) {
  if (!geometry_) {
    if (!g.valid() || g.cells() > kMaxCells) return false;
    geometry_ = g;
    const std::size_t n = g.cells();
    value_.assign(n, static_cast<std::int8_t>(OccupancyRule::kMin));
    tick_.assign(n, 0);
    dirty_flag_.assign(n, 0);
    visible_flag_.assign(n, 0);
  } else if (!(g == *geometry_)) {
    return false;
  }
  const std::size_t n = std::min(cells.size(), values.size());
  // The cells of one update mostly share an expiry tick (same tick, same value): look the
  // list up once per run of equal ticks, not once per cell (std::map values do not move).
  Tick last_expiry = 0;
  std::vector<std::uint32_t>* expiring = nullptr;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = cells[i];
    if (c >= value_.size()) continue;
    const Tick at = std::max(tick_[c], tick);
    const int mine = effective(c, at);
    const int merged = rule_.merged(value_[c], tick_[c], OccupancyRule::clamp(values[i]), tick, at);
    if (merged == mine && at == tick_[c]) continue;
    const bool changed = merged != mine;
    value_[c] = static_cast<std::int8_t>(merged);
    tick_[c] = at;
    if (merged > OccupancyRule::kMin && !visible_flag_[c]) {
      visible_flag_[c] = 1;
      visible_.push_back(c);
    }
    if (shade(merged, rule_) == CellShade::kGrey) {
      const Tick expiry = rule_.hidden_at(merged, at);
      if (expiring == nullptr || expiry != last_expiry) {
        expiring = &expiries_[expiry];
        last_expiry = expiry;
      }
      expiring->push_back(c);
    }
    if (changed && !dirty_flag_[c]) {
      dirty_flag_[c] = 1;
      dirty_.push_back(c);
    }
  }
  return true;
}

inline int DenseMergedMap::value(std::uint32_t cell, Tick now) const {
  if (cell >= value_.size()) return OccupancyRule::kMin;
  return effective(cell, now);
}

inline void DenseMergedMap::take_changes(Tick now, std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) {
  cells.clear();
  values.clear();
  // Cells that decay hides by `now`.
  while (!expiries_.empty() && expiries_.begin()->first <= now) {
    for (std::uint32_t c : expiries_.begin()->second)
      if (!dirty_flag_[c] && shade(effective(c, now), rule_) == CellShade::kHidden && value_[c] > 0) {
        dirty_flag_[c] = 1;
        dirty_.push_back(c);
      }
    expiries_.erase(expiries_.begin());
  }
  for (std::uint32_t c : dirty_) {
    dirty_flag_[c] = 0;
    cells.push_back(c);
    values.push_back(static_cast<std::int8_t>(effective(c, now)));
  }
  dirty_.clear();
}

inline void DenseMergedMap::snapshot(Tick now, std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) const {
  cells.clear();
  values.clear();
  for (std::uint32_t c : visible_) {
    const int v = effective(c, now);
    if (v > OccupancyRule::kMin) {
      cells.push_back(c);
      values.push_back(static_cast<std::int8_t>(v));
    }
  }
}

inline std::size_t DenseMergedMap::known_cells(Tick now) const {
  std::size_t n = 0;
  for (std::uint32_t c : visible_)
    if (shade(effective(c, now), rule_) != CellShade::kHidden) ++n;
  return n;
}

inline foxglove::GridImage DenseMergedMap::display(Tick now, double resolution) const {
  if (!geometry_) return {};
  const DisplayRaster r(*geometry_, DisplayRaster::factor_for(*geometry_, resolution));
  foxglove::GridImage img = r.blank();
  for (std::uint32_t c : visible_) {
    const CellShade s = shade(effective(c, now), rule_);
    if (s == CellShade::kHidden) continue;
    const std::uint8_t cls = s == CellShade::kBlack ? 2 : 1;
    auto& d = img.classes[r.pixel(c)];
    d = std::max(d, cls);
  }
  return img;
}

}  // namespace usar::bridge::test
