#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/sim_time.h"
#include "common/core/tiled_grid.h"

namespace usar {

/// Where a grid lies in the world: square cells of `resolution` metres,
/// `width` x `height` cells, the lower-left corner of cell (0, 0) at
/// (origin_x, origin_y). Cell (ix, iy) has the row-major index iy * width + ix
/// (the layout of MapUpdate_ and of ROS's OccupancyGrid).
struct GridGeometry {
  double resolution = 0.02;
  int width = 0;
  int height = 0;
  double origin_x = 0.0;
  double origin_y = 0.0;

  std::size_t cells() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  bool valid() const { return resolution > 0.0 && width > 0 && height > 0; }
  /// Index of the cell containing world point `p`, or -1 outside the grid (or for a non-finite point).
  std::int64_t index_of(const Vec2& p) const {
    const double fx = (p.x() - origin_x) / resolution;
    const double fy = (p.y() - origin_y) / resolution;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < width && fy < height)) return -1;  // NaN fails too
    return static_cast<std::int64_t>(fy) * width + static_cast<std::int64_t>(fx);
  }
  /// World position of the centre of cell `index`.
  Vec2 centre(std::uint32_t index) const {
    const auto ix = static_cast<double>(index % static_cast<std::uint32_t>(width));
    const auto iy = static_cast<double>(index / static_cast<std::uint32_t>(width));
    return {origin_x + (ix + 0.5) * resolution, origin_y + (iy + 0.5) * resolution};
  }
  /// The smallest grid of `resolution` cells whose lower-left corner is (x0, y0)
  /// and that covers [x0, x1] x [y0, y1].
  static GridGeometry covering(double x0, double y0, double x1, double y1, double resolution);

  friend bool operator==(const GridGeometry& a, const GridGeometry& b) {
    return a.resolution == b.resolution && a.width == b.width && a.height == b.height && a.origin_x == b.origin_x &&
           a.origin_y == b.origin_y;
  }
  friend bool operator!=(const GridGeometry& a, const GridGeometry& b) { return !(a == b); }
};

/// The thesis's map rule (4.8.2), written once for the robots that build maps
/// and for every consumer (the HMI bridge's merged map, consoles):
///
/// - a cell holds an integer in [-1, 21]; a new grid is all -1;
/// - one perception cycle t is: first every cell below `persist_threshold`
///   (20) loses 1, never going below -1; then each laser return of cycle t adds
///   `hit_increment` (2) to the cell it falls in, never going above 21;
/// - shades: v <= 0 hidden, 0 < v < 20 grey, v >= 20 black. (The thesis says
///   "larger than 20" is black and "less than 20" decays, which leaves 20 itself
///   undefined; we make 20 black, and since it no longer decays, black is
///   permanent: "it will persist in the map's memory".)
///
/// Decay is lazy: a cell stores its value after the cycle it was last written
/// and the value in any later cycle follows from the rule alone (decayed()).
/// Because decay is the same monotone function for every cell, the cell-wise
/// maximum of several robots' maps is itself a lazily decaying map: merging
/// an update into a merged grid is one max per cell (merge_max()).
struct OccupancyRule {
  static constexpr int kMin = -1;
  static constexpr int kMax = 21;
  int hit_increment = 2;
  int persist_threshold = 20;  ///< at or above: black, no decay

  /// The value in cycle `now` of a cell that held `v` after cycle `stamp` and
  /// was not hit since (`v` itself for now <= stamp: nothing decays before its stamp).
  int decayed(int v, Tick stamp, Tick now) const {
    if (v >= persist_threshold || now <= stamp) return v;
    const Tick age = now - stamp;
    if (age >= static_cast<Tick>(v - kMin)) return kMin;
    return v - static_cast<int>(age);
  }
  /// The value after one more laser return in the same cycle.
  int hit(int v) const { return std::min(kMax, v + hit_increment); }
  /// A received value brought into [-1, 21].
  static int clamp(int v) { return std::clamp(v, kMin, kMax); }
  /// The merge of two maps' cells (the fleet's merged map): the larger of the
  /// values that `a` (held after cycle `a_stamp`) and `b` (after `b_stamp`)
  /// have in cycle `at`, which is at or after both stamps.
  int merged(int a, Tick a_stamp, int b, Tick b_stamp, Tick at) const {
    return std::max(decayed(a, a_stamp, at), decayed(b, b_stamp, at));
  }
  /// The cycle in which a grey value `v` (0 < v < persist_threshold) held after
  /// cycle `stamp` has decayed to 0 (hidden).
  Tick hidden_at(int v, Tick stamp) const { return stamp + static_cast<Tick>(v); }
};

enum class CellShade { kHidden, kGrey, kBlack };

/// How the console draws a cell of value `v` (thesis 4.8.2).
inline CellShade shade(int v, const OccupancyRule& rule) {
  if (v >= rule.persist_threshold) return CellShade::kBlack;
  return v > 0 ? CellShade::kGrey : CellShade::kHidden;
}

/// An occupancy grid under the thesis's rule with lazy decay, so a cycle costs
/// what its laser returns cost, not what the grid's million cells would.
///
/// Storage: sparse (TiledGrid): tiles of 64 x 64 cells allocated on the first
/// hit or stored value above -1 in them, so memory grows with the area the
/// robot has seen, not with the arena (a cell never written reads -1). 4 bytes
/// per allocated cell, in one place so a hit touches one cache line: the value,
/// a change flag and the stamp (the cycle the value was last written, modulo
/// 65536). So stamps never become ambiguous, begin_cycle() re-materialises a
/// slice of the allocated cells every cycle so each one is rewritten at least
/// once every 2 * kSweepPeriod cycles (the slice grows with the allocated
/// cells). Allocation happens in the constructor (the tile table: 4 bytes per
/// tile of the extent), when a cycle's hits reach a tile for the first time
/// (one tile, and now and then the tile list), and in snapshot() (into the
/// caller's vectors).
class OccupancyGrid {
 public:
  static constexpr Tick kSweepPeriod = 16384;

  /// `max_changes` bounds the change list; beyond it changes_overflowed() is set
  /// and a consumer needs a snapshot instead. Throws std::invalid_argument for an invalid geometry.
  OccupancyGrid(GridGeometry geometry, OccupancyRule rule, std::size_t max_changes = 65536);

  const GridGeometry& geometry() const { return geometry_; }
  const OccupancyRule& rule() const { return rule_; }
  /// The current cycle.
  Tick now() const { return now_; }

  /// Starts cycle `t`: every cell below the threshold has lost (t - now) (lazily).
  /// A `t` at or before now() is ignored. Call once per cycle, before its hits.
  void begin_cycle(Tick t);

  /// One laser return at world point `p` in the current cycle. False if `p` is outside the grid.
  /// Allocates a tile the first time a return falls in it.
  bool hit(const Vec2& p) {
    const double fx = (p.x() - geometry_.origin_x) * inv_resolution_;
    const double fy = (p.y() - geometry_.origin_y) * inv_resolution_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < geometry_.width && fy < geometry_.height)) return false;
    const int x = static_cast<int>(fx), y = static_cast<int>(fy);
    hit_xy(x, y, static_cast<std::uint32_t>(y * geometry_.width + x));
    return true;
  }
  void hit_cell(std::uint32_t index) { hit_xy(column(index), row(index), index); }

  /// The value in the current cycle of cell (x, y) (column, row; inside the grid).
  int value(int x, int y) const {
    const Cell* c = cells_.find(x, y);
    return c == nullptr ? OccupancyRule::kMin : value_of(*c);
  }
  /// The cell's value in the current cycle.
  int value(std::uint32_t index) const { return value(column(index), row(index)); }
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
  /// Every cell back to -1 (a consumer about to apply a full snapshot); frees the tiles.
  void reset();

  /// Cells whose value a hit() raised since the last clear_changes(), each listed once.
  const std::vector<std::uint32_t>& changes() const { return changes_; }
  /// More cells changed than the change list holds: send a snapshot.
  bool changes_overflowed() const { return overflowed_; }
  void clear_changes();

  /// Every cell whose current value is above -1, with that value (row-major order).
  void snapshot(std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) const;
  /// Number of cells whose current value is at least `v` (tests, metrics; scans the allocated tiles).
  std::size_t count_at_least(int v) const;
  /// Bytes the cells hold (allocated tiles and the tile table; metrics, tests).
  std::size_t cell_bytes() const { return cells_.bytes(); }
  /// Number of 64 x 64-cell tiles allocated.
  std::size_t tile_count() const { return cells_.tile_count(); }

 private:
  struct Cell {
    std::int8_t value;
    std::uint8_t changed;   ///< listed in changes_
    std::uint16_t stamp;
  };
  int column(std::uint32_t index) const { return static_cast<int>(index % static_cast<std::uint32_t>(geometry_.width)); }
  int row(std::uint32_t index) const { return static_cast<int>(index / static_cast<std::uint32_t>(geometry_.width)); }
  int value_of(const Cell& c) const {
    const int v = c.value;
    if (v >= rule_.persist_threshold) return v;
    const auto age = static_cast<std::uint16_t>(static_cast<std::uint16_t>(now_) - c.stamp);
    return v - age <= OccupancyRule::kMin ? OccupancyRule::kMin : v - age;
  }
  void store(Cell& c, int v) const {
    c.value = static_cast<std::int8_t>(v);
    c.stamp = static_cast<std::uint16_t>(now_);
  }
  void hit_xy(int x, int y, std::uint32_t index);
  void materialise_all();

  GridGeometry geometry_;
  OccupancyRule rule_;
  double inv_resolution_;
  Tick now_ = 0;
  TiledGrid<Cell> cells_;
  std::vector<std::uint32_t> changes_;
  std::size_t max_changes_;
  bool overflowed_ = false;
  std::size_t sweep_cursor_ = 0;
  double sweep_carry_ = 0.0;
};

}  // namespace usar
