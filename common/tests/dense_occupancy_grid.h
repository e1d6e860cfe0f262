#pragma once

// The robots' occupancy grid as it was before it became tiled (dense over the
// whole extent, 4 bytes a cell): kept here only as the reference that
// common/core/occupancy_grid.h (tiled) must equal cell for cell
// (common/tests/sparse_map_test.cpp). Not for use outside tests.

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/core/occupancy_grid.h"

namespace usar::test {

class DenseOccupancyGrid {
 public:
  static constexpr Tick kSweepPeriod = 16384;

  /// `max_changes` bounds the change list; beyond it changes_overflowed() is set
  /// and a consumer needs a snapshot instead. Throws std::invalid_argument for an invalid geometry.
  DenseOccupancyGrid(GridGeometry geometry, OccupancyRule rule, std::size_t max_changes = 65536);

  const GridGeometry& geometry() const { return geometry_; }
  const OccupancyRule& rule() const { return rule_; }
  /// The current cycle.
  Tick now() const { return now_; }

  /// Starts cycle `t`: every cell below the threshold has lost (t - now) (lazily).
  /// A `t` at or before now() is ignored. Call once per cycle, before its hits.
  void begin_cycle(Tick t);

  /// One laser return at world point `p` in the current cycle. False if `p` is outside the grid.
  bool hit(const Vec2& p) {
    const double fx = (p.x() - geometry_.origin_x) * inv_resolution_;
    const double fy = (p.y() - geometry_.origin_y) * inv_resolution_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < geometry_.width && fy < geometry_.height)) return false;
    hit_cell(static_cast<std::uint32_t>(static_cast<int>(fy) * geometry_.width + static_cast<int>(fx)));
    return true;
  }
  void hit_cell(std::uint32_t index);

  /// The cell's value in the current cycle.
  int value(std::uint32_t index) const {
    const Cell& c = cells_[index];
    const int v = c.value;
    if (v >= rule_.persist_threshold) return v;
    const auto age = static_cast<std::uint16_t>(static_cast<std::uint16_t>(now_) - c.stamp);
    return v - age <= OccupancyRule::kMin ? OccupancyRule::kMin : v - age;
  }
  /// The value of the cell containing `p`; -1 outside the grid.
  int value_at(const Vec2& p) const {
    const std::int64_t i = geometry_.index_of(p);
    return i < 0 ? OccupancyRule::kMin : value(static_cast<std::uint32_t>(i));
  }

  /// Consumer side: the cell held `v` after cycle `tick` (a MapUpdate_ entry).
  /// assign() overwrites; merge_max() keeps whichever value is larger now
  /// (the fleet's merged map). A `tick` after now() advances the grid to it.
  /// Values outside [-1, 21] are clamped.
  void assign(std::uint32_t index, int v, Tick tick);
  void merge_max(std::uint32_t index, int v, Tick tick);
  /// Every cell back to -1 (a consumer about to apply a full snapshot).
  void reset();

  /// Cells whose value a hit() raised since the last clear_changes(), each listed once.
  const std::vector<std::uint32_t>& changes() const { return changes_; }
  /// More cells changed than the change list holds: send a snapshot.
  bool changes_overflowed() const { return overflowed_; }
  void clear_changes();

  /// Every cell whose current value is above -1, with that value (row-major order).
  void snapshot(std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) const;
  /// Number of cells whose current value is at least `v` (tests, metrics; scans the grid).
  std::size_t count_at_least(int v) const;

 private:
  struct Cell {
    std::int8_t value;
    std::uint8_t changed;   ///< listed in changes_
    std::uint16_t stamp;
  };
  void store(std::uint32_t index, int v) {
    cells_[index].value = static_cast<std::int8_t>(v);
    cells_[index].stamp = static_cast<std::uint16_t>(now_);
  }
  void materialise_all();

  GridGeometry geometry_;
  OccupancyRule rule_;
  double inv_resolution_;
  Tick now_ = 0;
  std::vector<Cell> cells_;
  std::vector<std::uint32_t> changes_;
  std::size_t max_changes_;
  bool overflowed_ = false;
  std::size_t sweep_cursor_ = 0;
  double sweep_carry_ = 0.0;
};

inline DenseOccupancyGrid::DenseOccupancyGrid(GridGeometry geometry, OccupancyRule rule, std::size_t max_changes)
    : geometry_(geometry), rule_(rule), inv_resolution_(1.0 / geometry.resolution), max_changes_(max_changes) {
  if (!geometry_.valid() || geometry_.cells() > (std::size_t{1} << 31))
    throw std::invalid_argument("occupancy grid: invalid geometry (" + std::to_string(geometry_.width) + " x " +
                                std::to_string(geometry_.height) + " cells)");
  if (rule_.hit_increment < 1 || rule_.persist_threshold <= 0 || rule_.persist_threshold > OccupancyRule::kMax)
    throw std::invalid_argument("occupancy grid: invalid rule");
  cells_.assign(geometry_.cells(), Cell{static_cast<std::int8_t>(OccupancyRule::kMin), 0, 0});
  changes_.reserve(max_changes_);
}

inline void DenseOccupancyGrid::materialise_all() {
  for (std::uint32_t i = 0; i < cells_.size(); ++i) store(i, value(i));
}

inline void DenseOccupancyGrid::begin_cycle(Tick t) {
  if (t <= now_) return;
  const Tick elapsed = t - now_;
  if (elapsed > kSweepPeriod / 2) {
    // A long jump: settle every cell against the old cycle (whose stamps are all
    // unambiguous), then decay by the full jump with full-width arithmetic.
    const Tick old = now_;
    materialise_all();
    now_ = t;
    for (std::uint32_t i = 0; i < cells_.size(); ++i) store(i, rule_.decayed(cells_[i].value, old, t));
    return;
  }
  now_ = t;
  // Rewrite enough cells that each one is rewritten once per kSweepPeriod cycles.
  sweep_carry_ += static_cast<double>(cells_.size()) * static_cast<double>(elapsed) / static_cast<double>(kSweepPeriod);
  auto n = static_cast<std::size_t>(sweep_carry_);
  sweep_carry_ -= static_cast<double>(n);
  n = std::min(n, cells_.size());
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::uint32_t>(sweep_cursor_);
    store(i, value(i));
    if (++sweep_cursor_ == cells_.size()) sweep_cursor_ = 0;
  }
}

inline void DenseOccupancyGrid::hit_cell(std::uint32_t index) {
  const int current = value(index);
  const int next = rule_.hit(current);
  store(index, next);
  if (next == current || cells_[index].changed) return;
  if (changes_.size() < max_changes_) {
    cells_[index].changed = 1;
    changes_.push_back(index);
  } else {
    overflowed_ = true;
  }
}

inline void DenseOccupancyGrid::assign(std::uint32_t index, int v, Tick tick) {
  begin_cycle(tick);
  store(index, rule_.decayed(OccupancyRule::clamp(v), tick, now_));
}

inline void DenseOccupancyGrid::merge_max(std::uint32_t index, int v, Tick tick) {
  begin_cycle(tick);
  const int incoming = rule_.decayed(OccupancyRule::clamp(v), tick, now_);
  if (incoming > value(index)) store(index, incoming);
}

inline void DenseOccupancyGrid::reset() {
  std::fill(cells_.begin(), cells_.end(),
            Cell{static_cast<std::int8_t>(OccupancyRule::kMin), 0, static_cast<std::uint16_t>(now_)});
  changes_.clear();
  overflowed_ = false;
}

inline void DenseOccupancyGrid::clear_changes() {
  for (std::uint32_t i : changes_) cells_[i].changed = 0;
  overflowed_ = false;  // cells changed beyond the list carry no flag: the consumer gets a snapshot
  changes_.clear();
}

inline void DenseOccupancyGrid::snapshot(std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) const {
  cells.clear();
  values.clear();
  for (std::uint32_t i = 0; i < cells_.size(); ++i) {
    if (cells_[i].value <= OccupancyRule::kMin) continue;  // most cells: never hit, or settled at -1
    const int v = value(i);
    if (v <= OccupancyRule::kMin) continue;
    cells.push_back(i);
    values.push_back(static_cast<std::int8_t>(v));
  }
}

inline std::size_t DenseOccupancyGrid::count_at_least(int v) const {
  std::size_t n = 0;
  for (std::uint32_t i = 0; i < cells_.size(); ++i)
    if (value(i) >= v) ++n;
  return n;
}

}  // namespace usar::test
