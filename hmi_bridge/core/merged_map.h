#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "common/core/occupancy_grid.h"
#include "common/core/sim_time.h"
#include "common/core/tiled_grid.h"
#include "hmi_bridge/core/foxglove/viz.h"

namespace usar::bridge {

/// The geometry of a display image of grid `g` (MergedMap::display()): each pixel covers `factor`
/// x `factor` grid cells, from the grid's origin (the last column and row may cover fewer), so the
/// image is the grid's width and height divided by `factor`, rounded up, at `factor` times its
/// resolution. The one place that says which pixel shows which grid cell.
struct DisplayRaster {
  /// `factor` >= 1.
  DisplayRaster(const GridGeometry& g, std::uint32_t factor);
  /// The factor of a read at `resolution` (m): `resolution` in grid cells, rounded, at least 1.
  static std::uint32_t factor_for(const GridGeometry& g, double resolution);

  /// An image of this geometry (origin, resolution, size), every pixel hidden (class 0).
  foxglove::GridImage blank() const;
  /// Makes `img` blank() in place (keeps its classes' allocation).
  void reset(foxglove::GridImage& img) const;
  std::size_t pixels() const { return static_cast<std::size_t>(width) * height; }
  /// The index in the image's classes of the pixel that shows grid cell `c` (< g.cells()).
  std::size_t pixel(std::uint32_t c) const {
    return static_cast<std::size_t>((c / grid_width) / factor) * width + (c % grid_width) / factor;
  }

  std::uint32_t factor;
  std::uint32_t grid_width;  ///< g.width
  std::uint32_t width, height;
  double resolution, origin_x, origin_y;
};

/// The fleet's merged occupancy grid: the cell-wise maximum of every robot's
/// thesis map, under the one map rule (common/core/occupancy_grid.h:
/// OccupancyRule, GridGeometry).
///
/// Every robot's cells decay at the same rate, so the maximum of several
/// decaying values decays at that rate too: the merged map stores, per cell,
/// one value and the tick it held it, and decays lazily when read. An update
/// (cell, value, tick) from any robot is merged as OccupancyRule::merged (the
/// larger value at the later of the two ticks). This makes the merge
/// order-insensitive and tolerant of lost updates (a lost update only loses
/// hits), and costs O(updated cells). Unlike OccupancyGrid (one clock for the
/// whole grid), each cell keeps its own full tick, so the map can be read at
/// any tick, also one before the newest update. Storage is sparse (TiledGrid:
/// 8 bytes per cell in tiles allocated where updates arrive), so memory
/// grows with the area the fleet has seen, not with the arena.
class MergedMap {
 public:
  /// The largest tick a cell stores (48 bits: 890 million years of 10 Hz cycles).
  static constexpr Tick kMaxTick = (Tick{1} << 48) - 1;

  /// `persist_threshold`: the rule's black threshold (controller.map.black_threshold).
  explicit MergedMap(int persist_threshold = OccupancyRule{}.persist_threshold) {
    rule_.persist_threshold = persist_threshold;
  }

  /// Applies one robot's update. The first update sets the geometry; updates
  /// with a different geometry, or a tick above kMaxTick, are refused (returns false).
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
  ///
  /// Costs what changed, not what exists: the map keeps an image per resolution read (at most
  /// kDisplayImages) at the tick of the last read, and brings it to `now` from the cells applied
  /// since and the grey cells that decay has hidden by `now` (a cell's class changes with time
  /// only there: grey to hidden at OccupancyRule::hidden_at; black never decays). A read at a
  /// tick before the last one rebuilds the images from every cell (as the first read does).
  /// Not thread-safe, though const (the images are a cache).
  foxglove::GridImage display(Tick now, double resolution) const;
  /// At most this many resolutions keep an image (the bridge reads three); another one replaces the oldest.
  static constexpr std::size_t kDisplayImages = 4;

  const std::optional<GridGeometry>& geometry() const { return geometry_; }
  std::size_t known_cells(Tick now) const;  ///< cells displayed grey or black at `now`
  /// Bytes the cells hold (allocated tiles and the tile table; metrics, tests).
  std::size_t cell_bytes() const { return cells_.bytes(); }
  /// Bytes the whole map holds: its cells (cell_bytes()) and its lists of cells (seen, changed,
  /// due to fade), what the bridge reports as its map's memory (FleetState_.map_kib).
  std::size_t bytes() const;

 private:
  /// Per cell, 8 bytes: the merged value, the tick it held it (48 bits), and the change and visibility flags.
  struct Cell {
    std::uint32_t tick_lo;
    std::uint16_t tick_hi;
    std::int8_t value;
    std::uint8_t dirty : 1;    ///< listed in dirty_
    std::uint8_t visible : 1;  ///< listed in visible_
    std::uint8_t queued : 1;   ///< listed in display_queue_
    std::uint8_t shown : 2;    ///< display class in the images at display_tick_ (0 hidden, 1 grey, 2 black)
    Tick tick() const { return (static_cast<Tick>(tick_hi) << 32) | tick_lo; }
    void set_tick(Tick t) {
      tick_lo = static_cast<std::uint32_t>(t);
      tick_hi = static_cast<std::uint16_t>(t >> 32);
    }
  };
  static_assert(sizeof(Cell) == 8, "a merged map cell is 8 bytes");
  int effective(const Cell& c, Tick now) const { return rule_.decayed(c.value, c.tick(), now); }
  const Cell& cell(std::uint32_t c) const { return cells_.get(column(c), row(c)); }
  Cell& cell_for_write(std::uint32_t c) const { return cells_.at(column(c), row(c)); }
  int column(std::uint32_t c) const { return static_cast<int>(c % static_cast<std::uint32_t>(geometry_->width)); }
  int row(std::uint32_t c) const { return static_cast<int>(c / static_cast<std::uint32_t>(geometry_->width)); }

  /// One resolution's image at display_tick_ and, when it downsamples, per display cell the number
  /// of grey and of black grid cells it covers (so a cell that leaves a class updates it in O(1)).
  struct DisplayImage {
    DisplayRaster raster;
    foxglove::GridImage image;
    std::vector<std::uint16_t> grey, black;  ///< empty for factor 1
  };
  std::uint8_t display_class(const Cell& c, Tick now) const;
  void rebuild_display(Tick now) const;                 ///< every cell's class at `now`, every image afresh
  void fill_image(DisplayImage& d) const;               ///< d's image from the cells' shown classes
  void set_shown(std::uint32_t c, Cell& e, std::uint8_t cls) const;  ///< updates every image
  void advance_display(Tick now) const;                 ///< brings the images from display_tick_ to `now`

  OccupancyRule rule_;
  std::optional<GridGeometry> geometry_;
  /// Sparse: tiles of the cells updates have reached. Mutable for display()'s cache flags (Cell::queued,
  /// Cell::shown), which it sets only in cells already listed, so in allocated tiles.
  mutable TiledGrid<Cell> cells_;
  std::vector<std::uint32_t> dirty_;
  std::map<Tick, std::vector<std::uint32_t>> expiries_;  ///< tick at which a grey cell would reach 0
  std::vector<std::uint32_t> visible_;  ///< cells that may be above -1 (for snapshots)
  // The display cache (display()): the images, the tick they show, the cells applied since, and
  // when the grey cells they show as grey would be hidden by decay.
  mutable std::vector<DisplayImage> images_;
  mutable std::optional<Tick> display_tick_;
  mutable std::vector<std::uint32_t> display_queue_;
  mutable std::map<Tick, std::vector<std::uint32_t>> display_expiries_;
};

/// World positions (m) of the centres of the cells `img` shows grey or black, row by row from
/// the lower-left corner: the obstacles a person reads off the map at the image's resolution
/// (the searched-area layer's occluders, the simulated operator's planning grid).
std::vector<Vec2> shown_cell_centres(const foxglove::GridImage& img);

/// The ROS 2 OccupancyGrid value of a display class (MergedMap::display()): -1 unknown,
/// 50 grey (seen, not yet confirmed), 100 black.
std::int8_t ros_occupancy(std::uint8_t display_class);

}  // namespace usar::bridge
