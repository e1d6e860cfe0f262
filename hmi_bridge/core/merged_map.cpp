#include "hmi_bridge/core/merged_map.h"

#include <algorithm>
#include <cmath>

namespace usar::bridge {

namespace {
/// A larger grid is refused: the cells are sparse, but rt/map's image at full resolution is dense (1 byte a cell).
constexpr std::size_t kMaxCells = 100000000;
}  // namespace

DisplayRaster::DisplayRaster(const GridGeometry& g, std::uint32_t f)
    : factor(f),
      grid_width(static_cast<std::uint32_t>(g.width)),
      width((static_cast<std::uint32_t>(g.width) + f - 1) / f),
      height((static_cast<std::uint32_t>(g.height) + f - 1) / f),
      resolution(g.resolution * f),
      origin_x(g.origin_x),
      origin_y(g.origin_y) {}

std::uint32_t DisplayRaster::factor_for(const GridGeometry& g, double resolution) {
  return static_cast<std::uint32_t>(std::max(1, static_cast<int>(std::lround(resolution / g.resolution))));
}

void DisplayRaster::reset(foxglove::GridImage& img) const {
  img.resolution = resolution;
  img.width = width;
  img.height = height;
  img.origin_x = origin_x;
  img.origin_y = origin_y;
  img.classes.assign(pixels(), 0);
}

foxglove::GridImage DisplayRaster::blank() const {
  foxglove::GridImage img;
  reset(img);
  return img;
}

bool MergedMap::apply(const GridGeometry& g, Tick tick, const std::vector<std::uint32_t>& cells,
                      const std::vector<std::int8_t>& values) {
  if (tick > kMaxTick) return false;
  if (!geometry_) {
    if (!g.valid() || g.cells() > kMaxCells) return false;
    geometry_ = g;
    cells_ = TiledGrid<Cell>(g.width, g.height, Cell{0, 0, static_cast<std::int8_t>(OccupancyRule::kMin), 0, 0, 0, 0});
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
    if (display_tick_ && !cur.queued) {  // display() has images to bring up to date
      cur.queued = 1;
      display_queue_.push_back(c);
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
  for (const auto& [tick, list] : display_expiries_) n += kNode + list.capacity() * sizeof(std::uint32_t);
  n += display_queue_.capacity() * sizeof(std::uint32_t);
  for (const DisplayImage& d : images_)
    n += d.image.classes.capacity() + (d.grey.capacity() + d.black.capacity()) * sizeof(std::uint16_t);
  return n;
}

std::size_t MergedMap::known_cells(Tick now) const {
  std::size_t n = 0;
  for (std::uint32_t c : visible_)
    if (shade(effective(cell(c), now), rule_) != CellShade::kHidden) ++n;
  return n;
}

std::uint8_t MergedMap::display_class(const Cell& c, Tick now) const {
  const CellShade s = shade(effective(c, now), rule_);
  return s == CellShade::kBlack ? 2 : s == CellShade::kGrey ? 1 : 0;
}

void MergedMap::fill_image(DisplayImage& d) const {
  const DisplayRaster& r = d.raster;
  r.reset(d.image);
  if (r.factor > 1) {
    d.grey.assign(r.pixels(), 0);
    d.black.assign(r.pixels(), 0);
  }
  for (std::uint32_t c : visible_) {
    const std::uint8_t cls = cell(c).shown;
    if (cls == 0) continue;
    const std::size_t p = r.pixel(c);
    if (r.factor > 1) ++(cls == 2 ? d.black : d.grey)[p];
    d.image.classes[p] = std::max(d.image.classes[p], cls);
  }
}

void MergedMap::set_shown(std::uint32_t c, Cell& e, std::uint8_t cls) const {
  const std::uint8_t old = e.shown;
  if (old == cls) return;
  e.shown = cls & 3u;
  for (DisplayImage& d : images_) {
    const std::size_t p = d.raster.pixel(c);
    if (d.raster.factor == 1) {
      d.image.classes[p] = cls;
      continue;
    }
    if (old != 0) --(old == 2 ? d.black : d.grey)[p];
    if (cls != 0) ++(cls == 2 ? d.black : d.grey)[p];
    d.image.classes[p] = d.black[p] > 0 ? 2 : d.grey[p] > 0 ? 1 : 0;
  }
}

void MergedMap::rebuild_display(Tick now) const {
  for (std::uint32_t c : display_queue_) cell_for_write(c).queued = 0;
  display_queue_.clear();
  display_expiries_.clear();
  for (std::uint32_t c : visible_) {
    Cell& e = cell_for_write(c);  // listed when it was written: its tile exists
    e.shown = display_class(e, now) & 3u;
    if (e.shown == 1) display_expiries_[rule_.hidden_at(e.value, e.tick())].push_back(c);
  }
  display_tick_ = now;
  for (DisplayImage& d : images_) fill_image(d);
}

void MergedMap::advance_display(Tick now) const {
  // Grey cells that decay hides by `now` (an entry whose cell was written since is rechecked harmlessly).
  while (!display_expiries_.empty() && display_expiries_.begin()->first <= now) {
    for (std::uint32_t c : display_expiries_.begin()->second) {
      Cell& e = cell_for_write(c);
      set_shown(c, e, display_class(e, now));
    }
    display_expiries_.erase(display_expiries_.begin());
  }
  // Cells written since the last read: their class now, and when decay would hide them if grey
  // (the list is looked up once per run of equal expiry ticks, as in apply()).
  Tick last_expiry = 0;
  std::vector<std::uint32_t>* expiring = nullptr;
  for (std::uint32_t c : display_queue_) {
    Cell& e = cell_for_write(c);
    e.queued = 0;
    const std::uint8_t cls = display_class(e, now);
    set_shown(c, e, cls);
    if (cls != 1) continue;
    const Tick expiry = rule_.hidden_at(e.value, e.tick());
    if (expiring == nullptr || expiry != last_expiry) {
      expiring = &display_expiries_[expiry];
      last_expiry = expiry;
    }
    expiring->push_back(c);
  }
  display_queue_.clear();
  display_tick_ = now;
}

foxglove::GridImage MergedMap::display(Tick now, double resolution) const {
  if (!geometry_) return {};
  const std::uint32_t factor = DisplayRaster::factor_for(*geometry_, resolution);
  if (!display_tick_ || now < *display_tick_)
    rebuild_display(now);
  else
    advance_display(now);
  auto it = std::find_if(images_.begin(), images_.end(),
                         [&](const DisplayImage& d) { return d.raster.factor == factor; });
  // A downsampled image counts up to factor^2 cells per display cell in 16 bits: a coarser one is not kept.
  if (it == images_.end() && factor <= 255) {
    if (images_.size() >= kDisplayImages) images_.erase(images_.begin());
    images_.push_back({DisplayRaster(*geometry_, factor), {}, {}, {}});
    fill_image(images_.back());
    it = images_.end() - 1;
  }
  if (it != images_.end()) return it->image;
  DisplayImage once{DisplayRaster(*geometry_, factor), {}, {}, {}};
  fill_image(once);
  return once.image;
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
