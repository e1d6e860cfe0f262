#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace usar {

/// A width x height array of T kept as square tiles of kTileSide x kTileSide
/// cells, each allocated (every cell `empty`) on the first write to one of its
/// cells: memory grows with the area written, not with the extent. The one
/// sparse grid of the tree (the robots' occupancy grids, the bridge's merged map).
///
/// Cells are addressed by column x and row y; callers keep 0 <= x < width and
/// 0 <= y < height. Holds a 4-byte table entry per tile of the extent (a 200 m
/// arena of 2 cm cells: 24,649 tiles, 99 kB) plus kTileCells * sizeof(T) bytes
/// per allocated tile. Reading never allocates; at() allocates a tile (and may
/// grow the tile list) the first time a cell of that tile is written.
template <class T>
class TiledGrid {
 public:
  static constexpr int kTileBits = 6;
  static constexpr int kTileSide = 1 << kTileBits;  ///< 64 cells
  static constexpr std::size_t kTileCells = std::size_t{1} << (2 * kTileBits);

  TiledGrid() = default;
  TiledGrid(int width, int height, T empty)
      : width_(width),
        height_(height),
        tiles_x_((width + kTileSide - 1) >> kTileBits),
        tiles_y_((height + kTileSide - 1) >> kTileBits),
        empty_(empty),
        table_(static_cast<std::size_t>(tiles_x_) * static_cast<std::size_t>(tiles_y_), kNone),
        row_tiles_(static_cast<std::size_t>(tiles_y_), 0) {}

  TiledGrid(const TiledGrid& o)
      : width_(o.width_),
        height_(o.height_),
        tiles_x_(o.tiles_x_),
        tiles_y_(o.tiles_y_),
        empty_(o.empty_),
        table_(o.table_),
        row_tiles_(o.row_tiles_),
        slots_(o.slots_) {
    tiles_.reserve(o.tiles_.size());
    for (const auto& t : o.tiles_) {
      tiles_.push_back(std::make_unique<T[]>(kTileCells));
      std::copy(t.get(), t.get() + kTileCells, tiles_.back().get());
    }
  }
  TiledGrid& operator=(const TiledGrid& o) {
    if (this != &o) {
      TiledGrid copy(o);
      *this = std::move(copy);
    }
    return *this;
  }
  TiledGrid(TiledGrid&&) noexcept = default;
  TiledGrid& operator=(TiledGrid&&) noexcept = default;

  int width() const { return width_; }
  int height() const { return height_; }

  /// The cell's value; `empty` in a tile never written.
  const T& get(int x, int y) const {
    const std::int32_t t = table_[slot(x, y)];
    return t == kNone ? empty_ : tiles_[static_cast<std::size_t>(t)][offset(x, y)];
  }
  /// The cell if its tile exists, else nullptr (never allocates).
  T* find(int x, int y) {
    const std::int32_t t = table_[slot(x, y)];
    return t == kNone ? nullptr : &tiles_[static_cast<std::size_t>(t)][offset(x, y)];
  }
  const T* find(int x, int y) const { return const_cast<TiledGrid*>(this)->find(x, y); }
  /// The cell, for writing: its tile is allocated (all `empty`) if it was not.
  T& at(int x, int y) {
    const std::size_t s = slot(x, y);
    if (s != last_slot_) {  // writes come in runs within a tile (a scan's returns): remember the last one
      std::int32_t t = table_[s];
      if (t == kNone) t = allocate(s);
      last_slot_ = s;
      last_tile_ = tiles_[static_cast<std::size_t>(t)].get();
    }
    return last_tile_[offset(x, y)];
  }

  /// Number of allocated tiles.
  std::size_t tile_count() const { return tiles_.size(); }
  /// Bytes held: the allocated tiles and the tile table.
  std::size_t bytes() const {
    return tiles_.size() * kTileCells * sizeof(T) + table_.size() * sizeof(std::int32_t) +
           tiles_.capacity() * sizeof(tiles_[0]) + slots_.capacity() * sizeof(std::uint32_t) +
           row_tiles_.size() * sizeof(std::int32_t);
  }
  /// Frees every tile: every cell reads `empty` again.
  void clear() {
    tiles_.clear();
    slots_.clear();
    std::fill(table_.begin(), table_.end(), kNone);
    std::fill(row_tiles_.begin(), row_tiles_.end(), 0);
    last_slot_ = kNoSlot;
    last_tile_ = nullptr;
  }

  /// Storage cell `k` of the allocated tiles in allocation order, 0 <= k < tile_count() * kTileCells
  /// (incremental sweeps over every allocated cell; cells of an edge tile beyond the grid hold `empty`).
  T& storage(std::size_t k) { return tiles_[k >> (2 * kTileBits)][k & (kTileCells - 1)]; }

  /// Calls f(x, y, cell) for every grid cell of every allocated tile, in row-major order (by y, then x).
  template <class F>
  void for_each_row_major(F&& f) const {
    for (int ty = 0; ty < tiles_y_; ++ty) {
      if (row_tiles_[static_cast<std::size_t>(ty)] == 0) continue;
      const int y_end = std::min(height_, (ty + 1) << kTileBits);
      for (int y = ty << kTileBits; y < y_end; ++y)
        for (int tx = 0; tx < tiles_x_; ++tx) {
          const std::int32_t t = table_[static_cast<std::size_t>(ty) * tiles_x_ + tx];
          if (t == kNone) continue;
          const T* row = &tiles_[static_cast<std::size_t>(t)][static_cast<std::size_t>(y & (kTileSide - 1)) << kTileBits];
          const int x0 = tx << kTileBits, x_end = std::min(width_, x0 + kTileSide);
          for (int x = x0; x < x_end; ++x) f(x, y, row[x - x0]);
        }
    }
  }
  /// Calls f(cell) for every grid cell of every allocated tile, in allocation order.
  template <class F>
  void for_each(F&& f) {
    for (std::size_t k = 0; k < tiles_.size(); ++k) {
      const std::uint32_t s = slots_[k];
      const int x0 = static_cast<int>(s % static_cast<std::uint32_t>(tiles_x_)) << kTileBits;
      const int y0 = static_cast<int>(s / static_cast<std::uint32_t>(tiles_x_)) << kTileBits;
      const int w = std::min(kTileSide, width_ - x0), h = std::min(kTileSide, height_ - y0);
      T* tile = tiles_[k].get();
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) f(tile[(static_cast<std::size_t>(y) << kTileBits) + static_cast<std::size_t>(x)]);
    }
  }

 private:
  static constexpr std::int32_t kNone = -1;
  static constexpr std::size_t kNoSlot = ~std::size_t{0};

  std::size_t slot(int x, int y) const {
    return static_cast<std::size_t>(y >> kTileBits) * static_cast<std::size_t>(tiles_x_) +
           static_cast<std::size_t>(x >> kTileBits);
  }
  static std::size_t offset(int x, int y) {
    return (static_cast<std::size_t>(y & (kTileSide - 1)) << kTileBits) + static_cast<std::size_t>(x & (kTileSide - 1));
  }
  std::int32_t allocate(std::size_t s) {
    auto tile = std::make_unique<T[]>(kTileCells);
    std::fill(tile.get(), tile.get() + kTileCells, empty_);
    const auto t = static_cast<std::int32_t>(tiles_.size());
    tiles_.push_back(std::move(tile));
    slots_.push_back(static_cast<std::uint32_t>(s));
    table_[s] = t;
    ++row_tiles_[s / static_cast<std::size_t>(tiles_x_)];
    return t;
  }

  int width_ = 0;
  int height_ = 0;
  int tiles_x_ = 0;
  int tiles_y_ = 0;
  T empty_{};
  std::vector<std::int32_t> table_;      ///< per tile of the extent: its index in tiles_, or kNone
  std::vector<std::int32_t> row_tiles_;  ///< per row of tiles: how many are allocated
  std::vector<std::unique_ptr<T[]>> tiles_;
  std::vector<std::uint32_t> slots_;  ///< per allocated tile: its table slot
  std::size_t last_slot_ = kNoSlot;  ///< at()'s last tile (tiles never move: a move keeps it valid)
  T* last_tile_ = nullptr;
};

}  // namespace usar
