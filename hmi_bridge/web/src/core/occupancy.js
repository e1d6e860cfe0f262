// The operator's view of the fleet's merged occupancy grid (thesis 4.8.2,
// idl/usar_msgs/map.idl), kept in tiles of 256 x 256 cells (created where cells
// are) so the map panel redraws only what changed: applying a MapUpdate_ touches
// the listed cells and marks a dirty rectangle per tile; the panel uploads just
// those rectangles' pixels into the tiles' canvases.
//
// Cell values are -1..21: 0 < v < 20 grey, v >= 20 black (permanent), v <= 0
// hidden. An update carries each cell's value at `tick`; cells below 20 then lose
// 1 per cycle, so a grey cell of value v set at tick t disappears at tick t + v.
// The map applies that rule itself (the contract lets consumers rely on it), so
// grey cells fade on time whether or not the producer re-sends them. The rule is
// written in C++ once (common/core/occupancy_grid.h); this copy is checked
// against the same test vectors (common/tests/data/occupancy_vectors.json).

export const TILE = 256;  // cells per tile side
/** Beyond this many changed cells in a tile per frame, its dirty rectangle is uploaded whole. */
export const MAX_CELL_CHANGES = 384;

const GREY = [150, 150, 150, 255];
const BLACK = [0, 0, 0, 255];

function sameGeometry(a, b) {
  return a && b && a.resolution === b.resolution && a.width === b.width && a.height === b.height &&
    a.origin_x === b.origin_x && a.origin_y === b.origin_y;
}

/** Coarser copies of each tile for zoomed-out views: 2, 4 and 8 cells per pixel. */
export const MIP_LEVELS = 3;

// An image the renderer keeps a canvas of: what changed since the last upload
// (a few pixels, or a rectangle when many), and each pixel's shade.
class Surface {
  constructor(w, h) {
    this.w = w;
    this.h = h;
    this.dirty = null;  // {x0, y0, x1, y1} in image pixels (row 0 = the top, largest y), end exclusive
    this.changes = [];  // image pixel indices (py * w + px) changed since the last upload, while few
    this.overflow = false;  // too many: upload the dirty rectangle instead
    this.surface = null;  // the renderer's canvas
  }

  markDirty(px, py) {
    if (!this.overflow) {
      if (this.changes.length < MAX_CELL_CHANGES) this.changes.push(py * this.w + px);
      else {
        this.overflow = true;
        this.changes = [];
      }
    }
    const d = this.dirty;
    if (!d) this.dirty = { x0: px, y0: py, x1: px + 1, y1: py + 1 };
    else {
      if (px < d.x0) d.x0 = px;
      if (py < d.y0) d.y0 = py;
      if (px + 1 > d.x1) d.x1 = px + 1;
      if (py + 1 > d.y1) d.y1 = py + 1;
    }
  }

  /** Everything must be uploaded (a new canvas, a snapshot). */
  markAllDirty() {
    this.dirty = { x0: 0, y0: 0, x1: this.w, y1: this.h };
    this.overflow = true;
    this.changes = [];
  }

  /** Called by the renderer once it has uploaded the changes. */
  clean() {
    this.dirty = null;
    this.overflow = false;
    this.changes = [];
  }

  /** RGBA pixels of the image rectangle r = {x0, y0, x1, y1}, as shown now: grey, black or transparent. */
  pixels(r, shade) {
    const w = r.x1 - r.x0;
    const h = r.y1 - r.y0;
    const out = new Uint8ClampedArray(w * h * 4);
    for (let py = r.y0; py < r.y1; py++) {
      let o = (py - r.y0) * w * 4;
      for (let px = r.x0; px < r.x1; px++, o += 4) {
        const s = this.shadeAt(px, py, shade);
        if (s === 0) continue;
        const c = s === 2 ? BLACK : GREY;
        out[o] = c[0];
        out[o + 1] = c[1];
        out[o + 2] = c[2];
        out[o + 3] = c[3];
      }
    }
    return out;
  }
}

// A coarse level: pixel (x, y) shows the darkest of the 2^k x 2^k cells it
// covers (max-pooling), so walls one cell thick stay visible when zoomed out.
class Mip extends Surface {
  constructor(tileW, tileH, k) {
    super(Math.ceil(tileW / 2 ** k), Math.ceil(tileH / 2 ** k));
    this.factor = 2 ** k;
    this.shades = new Uint8Array(this.w * this.h);
  }

  shadeAt(px, py) {
    return px < this.w && py < this.h ? this.shades[py * this.w + px] : 0;
  }
}

// Per cell: its value (1 byte), the tick it was written (2 bytes, modulo 65536:
// only grey cells need it, and they live at most 19 ticks) and an "ever shown"
// bit. Pixels are made from the values when changes are uploaded, so a
// 5000 x 5000-cell map costs ~3.4 bytes a cell here (with the coarse levels)
// plus the canvases.
class Tile extends Surface {
  constructor(tx, ty, w, h) {
    super(w, h);
    this.tx = tx;
    this.ty = ty;
    this.values = new Int8Array(w * h).fill(-1);
    this.stamps = new Uint16Array(w * h);
    this.ever = new Uint8Array((w * h + 7) >> 3);
    this.visible = 0;
    this.mips = Array.from({ length: MIP_LEVELS }, (_, i) => new Mip(w, h, i + 1));
  }

  /** Shade (0 hidden, 1 grey, 2 black) of image pixel (px, py). */
  shadeAt(px, py, shade) {
    return px < this.w && py < this.h ? shade(this.values[(this.h - 1 - py) * this.w + px]) : 0;
  }

  /** The surface for level k (0 = full resolution). */
  level(k) {
    return k === 0 ? this : this.mips[k - 1];
  }

  /** After image pixel (px, py) changed shade: recompute the coarse pixels above it, as far as they change. */
  propagate(px, py, shade) {
    let x = px;
    let y = py;
    for (let k = 1; k <= MIP_LEVELS; k++) {
      const below = this.level(k - 1);
      const m = this.mips[k - 1];
      const cx = x >> 1;
      const cy = y >> 1;
      const s = Math.max(below.shadeAt(2 * cx, 2 * cy, shade), below.shadeAt(2 * cx + 1, 2 * cy, shade),
        below.shadeAt(2 * cx, 2 * cy + 1, shade), below.shadeAt(2 * cx + 1, 2 * cy + 1, shade));
      const i = cy * m.w + cx;
      if (m.shades[i] === s) return;
      m.shades[i] = s;
      m.markDirty(cx, cy);
      x = cx;
      y = cy;
    }
  }

  /** Everything hidden (a snapshot replaces the map). */
  clearAll() {
    this.values.fill(-1);
    this.visible = 0;
    this.markAllDirty();
    for (const m of this.mips) {
      m.shades.fill(0);
      m.markAllDirty();
    }
  }
}

/** Shade of a cell value: 0 hidden, 1 grey, 2 black. */
export function shadeOf(v, blackThreshold = 20) {
  if (v >= blackThreshold) return 2;
  return v > 0 ? 1 : 0;
}

export class OccupancyMap {
  constructor({ blackThreshold = 20 } = {}) {
    this.blackThreshold = blackThreshold;
    this.shade_ = (v) => shadeOf(v, blackThreshold);
    this.info = null;
    this.tiles = new Map();
    this.tilesX = 0;
    this.tilesY = 0;
    this.now = 0;
    this.lastSeq = null;
    this.synced = false;
    this.visibleCells = 0;
    this.everShownCells = 0;
    this.expiry = new Map();  // tick -> [global cell index]
    this.version = 0;  // +1 per applied change (renderers compare)
    this.stats = { updates: 0, cells: 0, snapshots: 0, gaps: 0, decayed: 0, resets: 0 };
  }

  /** Forgets everything and adopts `info` (a GridInfo_). */
  reset(info) {
    this.info = info ? { resolution: info.resolution, width: info.width, height: info.height, origin_x: info.origin_x,
      origin_y: info.origin_y } : null;
    this.tiles = new Map();
    this.tilesX = info ? Math.ceil(info.width / TILE) : 0;
    this.tilesY = info ? Math.ceil(info.height / TILE) : 0;
    this.visibleCells = 0;
    this.everShownCells = 0;
    this.expiry = new Map();
    this.synced = false;
    this.stats.resets++;
    this.version++;
  }

  /**
   * Applies one decoded MapUpdate_. Returns false (and changes nothing) for an
   * update whose geometry is unusable.
   */
  apply(u) {
    const info = u.info;
    if (!info || !(info.resolution > 0) || !(info.width > 0) || !(info.height > 0)) return false;
    if (!sameGeometry(this.info, info)) this.reset(info);
    const tick = Number(u.tick);
    const seq = Number(u.seq);
    if (this.lastSeq !== null && seq !== ((this.lastSeq + 1) >>> 0)) {
      this.synced = false;
      this.stats.gaps++;
    }
    this.lastSeq = seq;
    this.advance(tick);  // first: decay due up to `tick` happens before this tick's values
    const cells = u.cells;
    const values = u.values;
    const n = Math.min(cells.length, values.length);
    if (u.full_snapshot) {
      this.stats.snapshots++;
      if (!this.synced) {
        this.clear_();
        this.synced = true;
      } else {
        // In sync already: the snapshot can only confirm what we have. Its values
        // are still applied (cheap) so a producer-side correction shows up.
      }
    }
    const width = this.info.width;
    const total = width * this.info.height;
    for (let k = 0; k < n; k++) {
      const index = cells[k];
      if (index >= total) continue;
      this.set_(index, values[k], tick);
    }
    this.stats.updates++;
    this.stats.cells += n;
    this.version++;
    return true;
  }

  /** Moves the map's clock to `tick` (sim ticks), hiding grey cells whose time has come. */
  advance(tick) {
    tick = Number(tick);
    if (!(tick > this.now)) return;
    this.now = tick;
    if (this.expiry.size === 0) return;
    // Buckets lie within [stamp + 1, stamp + 19]: at most ~20 keys, so scanning them is cheap.
    let changed = false;
    for (const [due, list] of this.expiry) {
      if (due > tick) continue;
      this.expiry.delete(due);
      for (const index of list) changed = this.decay_(index, due) || changed;
    }
    if (changed) this.version++;
  }

  /** The value the map holds for the cell containing world point (x, y) now, -1 outside. */
  valueAt(x, y) {
    const i = this.indexOf(x, y);
    if (i < 0) return -1;
    const t = this.tileOf_(i, false);
    if (!t) return -1;
    const v = t.tile.values[t.local];
    if (v >= this.blackThreshold) return v;
    return Math.max(-1, v - ((this.now - t.tile.stamps[t.local]) & 0xffff));
  }

  indexOf(x, y) {
    const g = this.info;
    if (!g) return -1;
    const fx = Math.floor((x - g.origin_x) / g.resolution);
    const fy = Math.floor((y - g.origin_y) / g.resolution);
    if (!(fx >= 0 && fy >= 0 && fx < g.width && fy < g.height)) return -1;
    return fy * g.width + fx;
  }

  /** Square metres of the cells shown now (grey or black). */
  visibleArea() {
    return this.info ? this.visibleCells * this.info.resolution ** 2 : 0;
  }

  /** Square metres of every cell the map has ever shown: the explored-area curve. */
  everShownArea() {
    return this.info ? this.everShownCells * this.info.resolution ** 2 : 0;
  }

  /** RGBA of the image rectangle r of a tile or of one of its coarse levels. */
  pixels(surface, r) {
    return surface.pixels(r, this.shade_);
  }

  /** Shade of image pixel (px, py) of a tile or of one of its coarse levels, now. */
  shadeAt(surface, px, py) {
    return surface.shadeAt(px, py, this.shade_);
  }

  /** World rectangle of a tile: {x, y, w, h} with (x, y) its lower-left corner. */
  tileRect(tile) {
    const g = this.info;
    return { x: g.origin_x + tile.tx * TILE * g.resolution, y: g.origin_y + tile.ty * TILE * g.resolution,
      w: tile.w * g.resolution, h: tile.h * g.resolution };
  }

  // ------------------------------------------------------------------ internals
  clear_() {
    for (const t of this.tiles.values()) {
      if (t.visible === 0) continue;
      t.clearAll();
    }
    this.visibleCells = 0;
    this.expiry = new Map();
  }

  tileOf_(index, create) {
    const g = this.info;
    const x = index % g.width;
    const y = (index - x) / g.width;
    const tx = (x / TILE) | 0;
    const ty = (y / TILE) | 0;
    const key = ty * this.tilesX + tx;
    let tile = this.tiles.get(key);
    if (!tile) {
      if (!create) return null;
      tile = new Tile(tx, ty, Math.min(TILE, g.width - tx * TILE), Math.min(TILE, g.height - ty * TILE));
      this.tiles.set(key, tile);
    }
    const lx = x - tx * TILE;
    const ly = y - ty * TILE;
    return { tile, local: ly * tile.w + lx, px: lx, py: tile.h - 1 - ly };
  }

  set_(index, v, tick) {
    if (v < -1) v = -1;
    if (v > 21) v = 21;
    const loc = this.tileOf_(index, v > 0);
    if (!loc) return;  // hiding a cell we never had
    const t = loc.tile;
    const before = shadeOf(this.effective_(t, loc.local), this.blackThreshold);
    t.values[loc.local] = v;
    t.stamps[loc.local] = tick & 0xffff;
    const after = shadeOf(v, this.blackThreshold);
    if (after === 1) {
      const due = tick + v;
      let list = this.expiry.get(due);
      if (!list) this.expiry.set(due, (list = []));
      list.push(index);
    }
    const bit = 1 << (loc.local & 7);
    if (after !== 0 && !(t.ever[loc.local >> 3] & bit)) {
      t.ever[loc.local >> 3] |= bit;
      this.everShownCells++;
    }
    if (before !== after) this.count_(t, loc, before, after);
  }

  // Value with decay applied up to the map's clock.
  effective_(t, local) {
    const v = t.values[local];
    if (v >= this.blackThreshold || v <= 0) return v;
    const age = (this.now - t.stamps[local]) & 0xffff;
    return v - age;
  }

  decay_(index, due) {
    const loc = this.tileOf_(index, false);
    if (!loc) return false;
    const t = loc.tile;
    const v = t.values[loc.local];
    // Rewritten since this entry was queued (a hit raised it, or black now)? Then a newer entry rules.
    if (v <= 0 || v >= this.blackThreshold || t.stamps[loc.local] !== ((due - v) & 0xffff)) return false;
    t.values[loc.local] = 0;
    t.stamps[loc.local] = due & 0xffff;
    this.count_(t, loc, 1, 0);
    this.stats.decayed++;
    return true;
  }

  count_(t, loc, before, after) {
    if (before === 0 && after !== 0) {
      t.visible++;
      this.visibleCells++;
    } else if (before !== 0 && after === 0) {
      t.visible--;
      this.visibleCells--;
    }
    t.markDirty(loc.px, loc.py);
    t.propagate(loc.px, loc.py, this.shade_);
  }
}
