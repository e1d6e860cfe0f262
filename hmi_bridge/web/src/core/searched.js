// The fleet's searched area (rt/usar/searched_area, a MapUpdate_ from the bridge
// with source "searched"): the cells the robots' cameras have swept, merged across
// robots and never forgotten (common/core/searched_area.h). The bridge sends the
// cells searched since its last sample, and every hmi.map_snapshot_period_s all
// of them; the layer only grows, so a lost sample heals at the next snapshot.
// One byte per cell; the map panel uploads only the cells that changed.

function sameGeometry(a, b) {
  return a && b && a.resolution === b.resolution && a.width === b.width && a.height === b.height &&
    a.origin_x === b.origin_x && a.origin_y === b.origin_y;
}

export class SearchedArea {
  constructor() {
    this.info = null;  // GridInfo_ of the layer
    this.cells = null;  // Uint8Array, row-major from the lower-left corner: 1 = searched
    this.count = 0;  // searched cells
    this.pending = [];  // cells searched since the last upload
    this.resetPending = false;  // the renderer must start its image afresh
    this.lastSeq = null;
    this.gaps = 0;
    this.version = 0;
  }

  reset_(info) {
    this.info = { resolution: info.resolution, width: info.width, height: info.height, origin_x: info.origin_x,
      origin_y: info.origin_y };
    this.cells = new Uint8Array(info.width * info.height);
    this.count = 0;
    this.pending = [];
    this.resetPending = true;
  }

  /** Applies one sample; false (and ignored) if its geometry is unusable. */
  apply(u) {
    const info = u.info;
    if (!info || !(info.resolution > 0) || !(info.width > 0) || !(info.height > 0)) return false;
    if (!sameGeometry(this.info, info)) this.reset_(info);
    const seq = Number(u.seq);
    if (this.lastSeq !== null && seq !== ((this.lastSeq + 1) >>> 0) && !u.full_snapshot) this.gaps++;
    this.lastSeq = seq;
    const total = this.cells.length;
    for (const c of u.cells) {
      if (c >= total || this.cells[c]) continue;
      this.cells[c] = 1;
      this.count++;
      this.pending.push(c);
    }
    this.version++;
    return true;
  }

  /** Whether the cell containing world point (x, y) (m) is searched. */
  searchedAt(x, y) {
    if (!this.info) return false;
    const i = Math.floor((x - this.info.origin_x) / this.info.resolution);
    const j = Math.floor((y - this.info.origin_y) / this.info.resolution);
    if (i < 0 || j < 0 || i >= this.info.width || j >= this.info.height) return false;
    return this.cells[j * this.info.width + i] === 1;
  }

  /** The searched area, m². */
  area() {
    return this.info ? this.count * this.info.resolution * this.info.resolution : 0;
  }
}
