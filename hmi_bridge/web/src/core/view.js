// The map's camera: world metres (x east, y north) to canvas pixels (y down).

export class MapView {
  constructor({ minScale = 2, maxScale = 800 } = {}) {
    this.cx = 10;  // world point at the canvas centre, m
    this.cy = 10;
    this.scale = 30;  // px per m
    this.width = 1;  // canvas size, CSS px
    this.height = 1;
    this.minScale = minScale;
    this.maxScale = maxScale;
    this.version = 0;
  }

  resize(width, height) {
    if (width === this.width && height === this.height) return;
    this.width = Math.max(1, width);
    this.height = Math.max(1, height);
    this.version++;
  }

  /** Canvas pixel of world point (x, y). */
  worldToScreen(x, y) {
    return [this.width / 2 + (x - this.cx) * this.scale, this.height / 2 - (y - this.cy) * this.scale];
  }

  /** World point under canvas pixel (sx, sy). */
  screenToWorld(sx, sy) {
    return [this.cx + (sx - this.width / 2) / this.scale, this.cy - (sy - this.height / 2) / this.scale];
  }

  centreOn(x, y) {
    if (!Number.isFinite(x) || !Number.isFinite(y)) return;
    this.cx = x;
    this.cy = y;
    this.version++;
  }

  /** Zooms by `factor` keeping the world point under (sx, sy) where it is. */
  zoomAt(sx, sy, factor) {
    const [wx, wy] = this.screenToWorld(sx, sy);
    const s = Math.min(this.maxScale, Math.max(this.minScale, this.scale * factor));
    if (s === this.scale) return;
    this.scale = s;
    this.cx = wx - (sx - this.width / 2) / s;
    this.cy = wy + (sy - this.height / 2) / s;
    this.version++;
  }

  /** Moves the view so content follows a drag of (dx, dy) pixels. */
  panBy(dx, dy) {
    this.cx -= dx / this.scale;
    this.cy += dy / this.scale;
    this.version++;
  }

  /** Shows the world rectangle [x0, x1] x [y0, y1] whole, with `marginPx` around it. */
  fit(x0, y0, x1, y1, marginPx = 20) {
    const w = Math.max(1e-6, x1 - x0);
    const h = Math.max(1e-6, y1 - y0);
    const s = Math.min((this.width - 2 * marginPx) / w, (this.height - 2 * marginPx) / h);
    this.scale = Math.min(this.maxScale, Math.max(this.minScale, s));
    this.cx = (x0 + x1) / 2;
    this.cy = (y0 + y1) / 2;
    this.version++;
  }

  /** World rectangle visible now: {x0, y0, x1, y1}. */
  visibleWorld() {
    const [x0, y1] = this.screenToWorld(0, 0);
    const [x1, y0] = this.screenToWorld(this.width, this.height);
    return { x0, y0, x1, y1 };
  }
}
