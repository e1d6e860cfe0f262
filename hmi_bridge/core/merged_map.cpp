#include "hmi_bridge/core/merged_map.h"

#include <algorithm>
#include <cmath>

namespace usar::bridge {

bool MergedMap::apply(const GridGeometry& g, Tick tick, const std::vector<std::uint32_t>& cells,
                      const std::vector<std::int8_t>& values) {
  if (!geometry_) {
    if (g.width == 0 || g.height == 0 || !(g.resolution > 0) || static_cast<std::uint64_t>(g.width) * g.height > 100000000ull)
      return false;
    geometry_ = g;
    const std::size_t n = static_cast<std::size_t>(g.width) * g.height;
    value_.assign(n, -1);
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
    const int u = std::clamp<int>(values[i], -1, 21);
    const Tick at = std::max(tick_[c], tick);
    const int mine = effective(value_[c], tick_[c], at);
    const int theirs = effective(static_cast<std::int8_t>(u), tick, at);
    const int merged = std::max(mine, theirs);
    if (merged == mine && at == tick_[c]) continue;
    const bool changed = merged != mine;
    value_[c] = static_cast<std::int8_t>(merged);
    tick_[c] = at;
    if (merged > -1 && !visible_flag_[c]) {
      visible_flag_[c] = 1;
      visible_.push_back(c);
    }
    if (merged > 0 && merged < black_) {
      const Tick expiry = at + static_cast<Tick>(merged);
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

int MergedMap::value(std::uint32_t cell, Tick now) const {
  if (cell >= value_.size()) return -1;
  return effective(value_[cell], tick_[cell], now);
}

void MergedMap::take_changes(Tick now, std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) {
  cells.clear();
  values.clear();
  // Cells that decay hides by `now`.
  while (!expiries_.empty() && expiries_.begin()->first <= now) {
    for (std::uint32_t c : expiries_.begin()->second)
      if (!dirty_flag_[c] && effective(value_[c], tick_[c], now) <= 0 && value_[c] > 0) {
        dirty_flag_[c] = 1;
        dirty_.push_back(c);
      }
    expiries_.erase(expiries_.begin());
  }
  for (std::uint32_t c : dirty_) {
    dirty_flag_[c] = 0;
    cells.push_back(c);
    values.push_back(static_cast<std::int8_t>(effective(value_[c], tick_[c], now)));
  }
  dirty_.clear();
}

void MergedMap::snapshot(Tick now, std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) const {
  cells.clear();
  values.clear();
  for (std::uint32_t c : visible_) {
    const int v = effective(value_[c], tick_[c], now);
    if (v > -1) {
      cells.push_back(c);
      values.push_back(static_cast<std::int8_t>(v));
    }
  }
}

std::size_t MergedMap::known_cells(Tick now) const {
  std::size_t n = 0;
  for (std::uint32_t c : visible_)
    if (effective(value_[c], tick_[c], now) > 0) ++n;
  return n;
}

foxglove::GridImage MergedMap::display(Tick now, double resolution) const {
  foxglove::GridImage img;
  if (!geometry_) return img;
  const GridGeometry& g = *geometry_;
  const int factor = std::max(1, static_cast<int>(std::lround(resolution / g.resolution)));
  img.resolution = g.resolution * factor;
  img.width = (g.width + factor - 1) / factor;
  img.height = (g.height + factor - 1) / factor;
  img.origin_x = g.origin_x;
  img.origin_y = g.origin_y;
  img.classes.assign(static_cast<std::size_t>(img.width) * img.height, 0);
  for (std::uint32_t c : visible_) {
    const int v = effective(value_[c], tick_[c], now);
    if (v <= 0) continue;
    const std::uint8_t cls = v >= black_ ? 2 : 1;
    const std::uint32_t x = (c % g.width) / factor, y = (c / g.width) / factor;
    auto& d = img.classes[static_cast<std::size_t>(y) * img.width + x];
    d = std::max(d, cls);
  }
  return img;
}

}  // namespace usar::bridge
