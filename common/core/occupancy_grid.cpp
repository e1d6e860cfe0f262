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
  cells_ = TiledGrid<Cell>(geometry_.width, geometry_.height, Cell{static_cast<std::int8_t>(OccupancyRule::kMin), 0, 0});
  changes_.reserve(max_changes_);
}

void OccupancyGrid::materialise_all() {
  cells_.for_each([this](Cell& c) { store(c, value_of(c)); });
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
    cells_.for_each([this, old, t](Cell& c) { store(c, rule_.decayed(c.value, old, t)); });
    return;
  }
  now_ = t;
  // Rewrite enough allocated cells that each one is rewritten once per kSweepPeriod
  // cycles (tiles allocated meanwhile speed the sweep up, so a lap takes under 2 periods).
  const std::size_t allocated = cells_.tile_count() * TiledGrid<Cell>::kTileCells;
  if (allocated == 0) return;
  sweep_carry_ += static_cast<double>(allocated) * static_cast<double>(elapsed) / static_cast<double>(kSweepPeriod);
  auto n = static_cast<std::size_t>(sweep_carry_);
  sweep_carry_ -= static_cast<double>(n);
  n = std::min(n, allocated);
  for (std::size_t k = 0; k < n; ++k) {
    if (sweep_cursor_ >= allocated) sweep_cursor_ = 0;
    Cell& c = cells_.storage(sweep_cursor_++);
    store(c, value_of(c));
  }
}

void OccupancyGrid::hit_xy(int x, int y, std::uint32_t index) {
  Cell& c = cells_.at(x, y);
  const int current = value_of(c);
  const int next = rule_.hit(current);
  store(c, next);
  if (next == current || c.changed) return;
  if (changes_.size() < max_changes_) {
    c.changed = 1;
    changes_.push_back(index);
  } else {
    overflowed_ = true;
  }
}

void OccupancyGrid::assign(std::uint32_t index, int v, Tick tick) {
  begin_cycle(tick);
  const int incoming = rule_.decayed(OccupancyRule::clamp(v), tick, now_);
  const int x = column(index), y = row(index);
  if (Cell* c = cells_.find(x, y)) {
    store(*c, incoming);
  } else if (incoming > OccupancyRule::kMin) {  // a cell without a tile reads -1 already
    store(cells_.at(x, y), incoming);
  }
}

void OccupancyGrid::merge_max(std::uint32_t index, int v, Tick tick) {
  begin_cycle(tick);
  const int incoming = rule_.decayed(OccupancyRule::clamp(v), tick, now_);
  const int x = column(index), y = row(index);
  if (incoming > value(x, y)) store(cells_.at(x, y), incoming);
}

void OccupancyGrid::reset() {
  cells_.clear();
  sweep_cursor_ = 0;
  changes_.clear();
  overflowed_ = false;
}

void OccupancyGrid::clear_changes() {
  for (std::uint32_t i : changes_)
    if (Cell* c = cells_.find(column(i), row(i))) c->changed = 0;
  overflowed_ = false;  // cells changed beyond the list carry no flag: the consumer gets a snapshot
  changes_.clear();
}

void OccupancyGrid::snapshot(std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) const {
  cells.clear();
  values.clear();
  const auto width = static_cast<std::uint32_t>(geometry_.width);
  cells_.for_each_row_major([&](int x, int y, const Cell& c) {
    if (c.value <= OccupancyRule::kMin) return;  // most cells: never hit, or settled at -1
    const int v = value_of(c);
    if (v <= OccupancyRule::kMin) return;
    cells.push_back(static_cast<std::uint32_t>(y) * width + static_cast<std::uint32_t>(x));
    values.push_back(static_cast<std::int8_t>(v));
  });
}

std::size_t OccupancyGrid::count_at_least(int v) const {
  if (v <= OccupancyRule::kMin) return geometry_.cells();  // every cell, with a tile or not
  std::size_t n = 0;
  cells_.for_each_row_major([&](int, int, const Cell& c) {
    if (value_of(c) >= v) ++n;
  });
  return n;
}

}  // namespace usar
