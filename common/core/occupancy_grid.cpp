#include "common/core/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace usar {

GridGeometry GridGeometry::covering(double x0, double y0, double x1, double y1, double resolution) {
  GridGeometry g;
  g.resolution = resolution;
  g.origin_x = x0;
  g.origin_y = y0;
  g.width = static_cast<int>(std::ceil((x1 - x0) / resolution - 1e-9));
  g.height = static_cast<int>(std::ceil((y1 - y0) / resolution - 1e-9));
  return g;
}

OccupancyGrid::OccupancyGrid(GridGeometry geometry, OccupancyRule rule, std::size_t max_changes)
    : geometry_(geometry), rule_(rule), inv_resolution_(1.0 / geometry.resolution), max_changes_(max_changes) {
  if (!geometry_.valid() || geometry_.cells() > (std::size_t{1} << 31))
    throw std::invalid_argument("occupancy grid: invalid geometry (" + std::to_string(geometry_.width) + " x " +
                                std::to_string(geometry_.height) + " cells)");
  if (rule_.hit_increment < 1 || rule_.persist_threshold <= 0 || rule_.persist_threshold > OccupancyRule::kMax)
    throw std::invalid_argument("occupancy grid: invalid rule");
  cells_.assign(geometry_.cells(), Cell{static_cast<std::int8_t>(OccupancyRule::kMin), 0, 0});
  changes_.reserve(max_changes_);
}

void OccupancyGrid::materialise_all() {
  for (std::uint32_t i = 0; i < cells_.size(); ++i) store(i, value(i));
}

void OccupancyGrid::begin_cycle(Tick t) {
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

void OccupancyGrid::hit_cell(std::uint32_t index) {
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

void OccupancyGrid::assign(std::uint32_t index, int v, Tick tick) {
  begin_cycle(tick);
  store(index, rule_.decayed(OccupancyRule::clamp(v), tick, now_));
}

void OccupancyGrid::merge_max(std::uint32_t index, int v, Tick tick) {
  begin_cycle(tick);
  const int incoming = rule_.decayed(OccupancyRule::clamp(v), tick, now_);
  if (incoming > value(index)) store(index, incoming);
}

void OccupancyGrid::reset() {
  std::fill(cells_.begin(), cells_.end(),
            Cell{static_cast<std::int8_t>(OccupancyRule::kMin), 0, static_cast<std::uint16_t>(now_)});
  changes_.clear();
  overflowed_ = false;
}

void OccupancyGrid::clear_changes() {
  for (std::uint32_t i : changes_) cells_[i].changed = 0;
  overflowed_ = false;  // cells changed beyond the list carry no flag: the consumer gets a snapshot
  changes_.clear();
}

void OccupancyGrid::snapshot(std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) const {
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

std::size_t OccupancyGrid::count_at_least(int v) const {
  std::size_t n = 0;
  for (std::uint32_t i = 0; i < cells_.size(); ++i)
    if (value(i) >= v) ++n;
  return n;
}

}  // namespace usar
