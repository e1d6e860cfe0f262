#include "hmi_bridge/core/merged_map.h"

#include <algorithm>
#include <cmath>

namespace usar::bridge {

namespace {
/// A larger grid is refused: the cells are sparse, but rt/map's image at full resolution is dense (1 byte a cell).
constexpr std::size_t kMaxCells = 100000000;
}  // namespace

bool MergedMap::apply(const GridGeometry& g, Tick tick, const std::vector<std::uint32_t>& cells,
                      const std::vector<std::int8_t>& values) {
  if (tick > kMaxTick) return false;
  if (!geometry_) {
    if (!g.valid() || g.cells() > kMaxCells) return false;
    geometry_ = g;
    cells_ = TiledGrid<Cell>(g.width, g.height, Cell{0, 0, static_cast<std::int8_t>(OccupancyRule::kMin), 0, 0});
  } else if (!(g == *geometry_)) {
    return false;
  }
  const std::size_t n = std::min(cells.size(), values.size());
  const std::size_t cell_count = geometry_->cells();
  // The cells of one update mostly share an expiry tick (same tick, same value): look the
  // list up once per run of equal ticks, not once per cell (std::map values do not move).
  Tick last_expiry = 0;
  std::vector<std::uint32_t>* expiring = nullptr;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = cells[i];
    if (c >= cell_count) continue;
    const Cell& old = cell(c);
    const Tick old_tick = old.tick();
    const Tick at = std::max(old_tick, tick);
    const int mine = effective(old, at);
    const int merged = rule_.merged(old.value, old_tick, OccupancyRule::clamp(values[i]), tick, at);
    if (merged == mine && at == old_tick) continue;
    const bool changed = merged != mine;
    Cell& cur = cell_for_write(c);  // allocates the cell's tile on its first update
    cur.value = static_cast<std::int8_t>(merged);
    cur.set_tick(at);
    if (merged > OccupancyRule::kMin && !cur.visible) {
      cur.visible = 1;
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
    if (changed && !cur.dirty) {
      cur.dirty = 1;
      dirty_.push_back(c);
    }
  }
  return true;
}

int MergedMap::value(std::uint32_t cell, Tick now) const {
  if (!geometry_ || cell >= geometry_->cells()) return OccupancyRule::kMin;
  return effective(this->cell(cell), now);
}

void MergedMap::take_changes(Tick now, std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) {
  cells.clear();
  values.clear();
  // Cells that decay hides by `now`.
  while (!expiries_.empty() && expiries_.begin()->first <= now) {
    for (std::uint32_t c : expiries_.begin()->second) {
      Cell& e = cell_for_write(c);  // listed when it was written: its tile exists
      if (!e.dirty && shade(effective(e, now), rule_) == CellShade::kHidden && e.value > 0) {
        e.dirty = 1;
        dirty_.push_back(c);
      }
    }
    expiries_.erase(expiries_.begin());
  }
  for (std::uint32_t c : dirty_) {
    Cell& d = cell_for_write(c);
    d.dirty = 0;
    cells.push_back(c);
    values.push_back(static_cast<std::int8_t>(effective(d, now)));
  }
  dirty_.clear();
}

void MergedMap::snapshot(Tick now, std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) const {
  cells.clear();
  values.clear();
  for (std::uint32_t c : visible_) {
    const int v = effective(cell(c), now);
    if (v > OccupancyRule::kMin) {
      cells.push_back(c);
      values.push_back(static_cast<std::int8_t>(v));
    }
  }
}

std::size_t MergedMap::bytes() const {
  // A std::map node: the value plus about four pointers' worth of links and colour.
  constexpr std::size_t kNode = sizeof(std::pair<const Tick, std::vector<std::uint32_t>>) + 4 * sizeof(void*);
  std::size_t n = cells_.bytes() + (visible_.capacity() + dirty_.capacity()) * sizeof(std::uint32_t);
  for (const auto& [tick, list] : expiries_) n += kNode + list.capacity() * sizeof(std::uint32_t);
  return n;
}

std::size_t MergedMap::known_cells(Tick now) const {
  std::size_t n = 0;
  for (std::uint32_t c : visible_)
    if (shade(effective(cell(c), now), rule_) != CellShade::kHidden) ++n;
  return n;
}

foxglove::GridImage MergedMap::display(Tick now, double resolution) const {
  foxglove::GridImage img;
  if (!geometry_) return img;
  const GridGeometry& g = *geometry_;
  const int factor = std::max(1, static_cast<int>(std::lround(resolution / g.resolution)));
  img.resolution = g.resolution * factor;
  const auto width = static_cast<std::uint32_t>(g.width);
  img.width = (width + factor - 1) / factor;
  img.height = (static_cast<std::uint32_t>(g.height) + factor - 1) / factor;
  img.origin_x = g.origin_x;
  img.origin_y = g.origin_y;
  img.classes.assign(static_cast<std::size_t>(img.width) * img.height, 0);
  for (std::uint32_t c : visible_) {
    const CellShade s = shade(effective(cell(c), now), rule_);
    if (s == CellShade::kHidden) continue;
    const std::uint8_t cls = s == CellShade::kBlack ? 2 : 1;
    const std::uint32_t x = (c % width) / factor, y = (c / width) / factor;
    auto& d = img.classes[static_cast<std::size_t>(y) * img.width + x];
    d = std::max(d, cls);
  }
  return img;
}

std::vector<Vec2> shown_cell_centres(const foxglove::GridImage& img) {
  std::vector<Vec2> out;
  for (std::uint32_t y = 0; y < img.height; ++y)
    for (std::uint32_t x = 0; x < img.width; ++x)
      if (img.classes[y * img.width + x] >= 1)
        out.push_back({img.origin_x + (x + 0.5) * img.resolution, img.origin_y + (y + 0.5) * img.resolution});
  return out;
}

std::int8_t ros_occupancy(std::uint8_t display_class) {
  return display_class == 2 ? 100 : display_class == 1 ? 50 : -1;
}

}  // namespace usar::bridge
