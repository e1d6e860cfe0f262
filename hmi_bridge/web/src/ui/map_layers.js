// Drawing of the map's layers (thesis 4.8.2) on a 2D canvas in CSS pixels.
// Each function draws one layer; the map panel decides which are on.

import { arrowEnd } from "../core/geometry.js";
import { Attention, VictimLabel } from "../core/enums.js";
import { MIP_LEVELS } from "../core/occupancy.js";

export const LAYERS = [
  { key: "searched", label: "Searched area (the cameras' sweep)", on: true },
  { key: "map", label: "Map (merged occupancy grid)", on: true },
  { key: "grid", label: "Grid", on: true },
  { key: "paths", label: "Recent paths", on: true },
  { key: "waypoints", label: "Waypoints", on: true },
  { key: "laser", label: "Laser (controlled robot)", on: true },
  { key: "vectors", label: "Schema vectors (controlled robot)", on: true },
  { key: "goal", label: "Goal (controlled robot)", on: true },
  { key: "victims", label: "Victims", on: true },
  { key: "robots", label: "Robots", on: true },
  { key: "names", label: "Robot names", on: true },
];

export const COLOURS = {
  background: "#f4f1ea",
  arena: "#fbfaf6",
  arenaLine: "#9a968c",
  searched: [214, 235, 247],  // the searched area: pale blue under the map's cells
  grid: "#e2ddd2",
  gridMajor: "#cfc8b9",
  robot: "#1565c0",
  robotFill: "rgba(21, 101, 192, 0.55)",
  offline: "#8a8a8a",
  needs: "#e3a008",
  critical: "#e53935",
  waypoint: "#1b9e3e",
  laser: "#e53935",
  goal: "#b0159b",
  victim: ["#111111", "#1f9d3a", "#2f6fde"],  // by VictimLabel
};

// Distinct colours for schema vectors; the blended vector is black and thick.
export const VECTOR_COLOURS = ["#e6194b", "#f58231", "#911eb4", "#42d4f4", "#f032e6", "#9a6324", "#469990", "#808000"];
const SPECIAL_VECTORS = { autonomy: "#3cb44b", joystick: "#4363d8", waypoint: "#1b9e3e", blended: "#000000" };

/** Light background and the arena's extent. */
export function drawBackground(ctx, view, world) {
  ctx.fillStyle = COLOURS.background;
  ctx.fillRect(0, 0, view.width, view.height);
  if (!world) return;
  const [x0, y0] = view.worldToScreen(0, world.height);
  ctx.fillStyle = COLOURS.arena;
  ctx.fillRect(x0, y0, world.width * view.scale, world.height * view.scale);
  ctx.strokeStyle = COLOURS.arenaLine;
  ctx.lineWidth = 1.5;
  ctx.strokeRect(x0, y0, world.width * view.scale, world.height * view.scale);
}

/** Grid lines at a spacing that keeps them >= 40 px apart; every 5th line darker. */
export function drawGrid(ctx, view) {
  const steps = [0.5, 1, 2, 5, 10, 20, 50, 100];
  const step = steps.find((s) => s * view.scale >= 40) ?? 100;
  const r = view.visibleWorld();
  ctx.lineWidth = 1;
  for (const major of [false, true]) {
    ctx.strokeStyle = major ? COLOURS.gridMajor : COLOURS.grid;
    ctx.beginPath();
    for (let x = Math.ceil(r.x0 / step) * step; x <= r.x1; x += step) {
      const isMajor = Math.abs(Math.round(x / step) % 5) === 0;
      if (isMajor !== major) continue;
      const [sx] = view.worldToScreen(x, 0);
      ctx.moveTo(Math.round(sx) + 0.5, 0);
      ctx.lineTo(Math.round(sx) + 0.5, view.height);
    }
    for (let y = Math.ceil(r.y0 / step) * step; y <= r.y1; y += step) {
      const isMajor = Math.abs(Math.round(y / step) % 5) === 0;
      if (isMajor !== major) continue;
      const [, sy] = view.worldToScreen(0, y);
      ctx.moveTo(0, Math.round(sy) + 0.5);
      ctx.lineTo(view.width, Math.round(sy) + 0.5);
    }
    ctx.stroke();
  }
  return step;
}

/** Brings a surface's canvas up to date: its few changed pixels one by one, or the changed rectangle. */
function upload(map, surf) {
  if (!surf.surface) {
    surf.surface = document.createElement("canvas");
    surf.surface.width = surf.w;
    surf.surface.height = surf.h;
    surf.ctx = surf.surface.getContext("2d");
    surf.markAllDirty();
  }
  if (!surf.dirty) return 0;
  let n;
  if (!surf.overflow) {
    // A few scattered cells: paint them one by one (cheaper than a rectangle spanning them).
    const tc = surf.ctx;
    for (const i of surf.changes) {
      const px = i % surf.w;
      const py = (i - px) / surf.w;
      const shade = map.shadeAt(surf, px, py);
      if (shade === 0) tc.clearRect(px, py, 1, 1);
      else {
        tc.fillStyle = shade === 2 ? "#000000" : "#969696";
        tc.fillRect(px, py, 1, 1);
      }
    }
    n = surf.changes.length;
  } else {
    const d = surf.dirty;
    const w = d.x1 - d.x0;
    const h = d.y1 - d.y0;
    surf.ctx.putImageData(new ImageData(map.pixels(surf, d), w, h), d.x0, d.y0);
    n = w * h;
  }
  surf.clean();
  return n;
}

/**
 * The fleet's searched area (SearchedArea): one pixel per cell in an offscreen
 * canvas, only the newly searched cells uploaded, drawn scaled under the map's
 * cells. `cache` holds the canvas between frames. Returns the pixels written.
 */
export function drawSearched(ctx, view, area, cache) {
  if (!area.info) return 0;
  const { width, height, resolution, origin_x: ox, origin_y: oy } = area.info;
  if (area.resetPending || !cache.canvas || cache.canvas.width !== width || cache.canvas.height !== height) {
    cache.canvas = document.createElement("canvas");
    cache.canvas.width = width;
    cache.canvas.height = height;
    cache.ctx = cache.canvas.getContext("2d");
    area.resetPending = false;
    area.pending = [];
    for (let c = 0; c < area.cells.length; c++) if (area.cells[c]) area.pending.push(c);
  }
  const n = area.pending.length;
  if (n > 0) {
    const [r, g, b] = COLOURS.searched;
    cache.ctx.fillStyle = `rgb(${r}, ${g}, ${b})`;
    for (const c of area.pending) {
      const x = c % width;
      const y = (c - x) / width;
      cache.ctx.fillRect(x, height - 1 - y, 1, 1);  // row 0 of the image is the top (largest y)
    }
    area.pending = [];
  }
  const [sx, sy] = view.worldToScreen(ox, oy + height * resolution);
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(cache.canvas, sx, sy, width * resolution * view.scale, height * resolution * view.scale);
  ctx.imageSmoothingEnabled = true;
  return n;
}

/**
 * The merged occupancy grid, tile by tile: each visible tile's changes are
 * uploaded into its canvas, then it is drawn scaled. Zoomed out (a cell under
 * a pixel) it draws the tile's coarse level instead, each pixel the darkest of
 * the cells it covers, so one-cell walls do not fade away. Returns the number
 * of pixels written this frame.
 */
export function drawOccupancy(ctx, view, map) {
  if (!map.info) return 0;
  let uploaded = 0;
  const vis = view.visibleWorld();
  const res = map.info.resolution;
  const cellPx = res * view.scale;
  const k = cellPx >= 1 ? 0 : Math.min(MIP_LEVELS, Math.ceil(Math.log2(1 / cellPx) - 1e-9));
  ctx.imageSmoothingEnabled = cellPx * 2 ** k < 1;
  for (const tile of map.tiles.values()) {
    if (tile.visible === 0 && !tile.surface) continue;
    const r = map.tileRect(tile);
    if (r.x > vis.x1 || r.x + r.w < vis.x0 || r.y > vis.y1 || r.y + r.h < vis.y0) continue;
    const surf = tile.level(k);
    uploaded += upload(map, surf);
    if (tile.visible === 0) continue;
    const f = 2 ** k;
    const [sx, sy] = view.worldToScreen(r.x, r.y + r.h);
    ctx.drawImage(surf.surface, sx, sy, surf.w * f * res * view.scale, surf.h * f * res * view.scale);
  }
  ctx.imageSmoothingEnabled = true;
  return uploaded;
}

/**
 * Paths of the other robots, cached in an offscreen canvas: new segments are
 * added as robots move; the whole layer is redrawn only when the view changed
 * (at most every 250 ms; in between the old image is shifted and scaled).
 */
export class TrailCache {
  constructor() {
    this.canvas = document.createElement("canvas");
    this.ctx = this.canvas.getContext("2d");
    this.at = null;  // view {cx, cy, scale, width, height} the image was drawn for
    this.drawn = new Map();  // robot id -> points drawn
    this.lastFull = 0;
    this.segments = 0;
    this.pending = false;
  }

  draw(ctx, view, store, dpr, nowMs) {
    const v = { cx: view.cx, cy: view.cy, scale: view.scale, width: view.width, height: view.height };
    const same = this.at && this.at.cx === v.cx && this.at.cy === v.cy && this.at.scale === v.scale &&
      this.at.width === v.width && this.at.height === v.height;
    if (this.controlled !== store.controlled || (!same && (nowMs - this.lastFull > 250 || !this.at)))
      this.full_(view, store, dpr, nowMs);
    else if (same) this.extend_(view, store);
    // Still showing an image drawn for another view: the panel must come back for a full redraw.
    this.pending = !(this.at.cx === v.cx && this.at.cy === v.cy && this.at.scale === v.scale &&
      this.at.width === v.width && this.at.height === v.height);
    if (!this.at) return;
    // Draw the cached image where the view it was drawn for lies in today's view.
    const k = view.scale / this.at.scale;
    const [sx, sy] = view.worldToScreen(this.at.cx - this.at.width / 2 / this.at.scale,
      this.at.cy + this.at.height / 2 / this.at.scale);
    ctx.drawImage(this.canvas, sx, sy, this.at.width * k, this.at.height * k);
  }

  full_(view, store, dpr, nowMs) {
    const c = this.canvas;
    const w = Math.round(view.width * dpr);
    const h = Math.round(view.height * dpr);
    if (c.width !== w || c.height !== h) {
      c.width = w;
      c.height = h;
    } else {
      this.ctx.clearRect(0, 0, w, h);
    }
    this.at = { cx: view.cx, cy: view.cy, scale: view.scale, width: view.width, height: view.height, dpr };
    this.drawn.clear();
    this.controlled = store.controlled;
    this.lastFull = nowMs;
    this.extend_(view, store);
  }

  extend_(view, store) {
    const ctx = this.ctx;
    const dpr = this.at.dpr;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.strokeStyle = "rgba(21, 101, 192, 0.35)";
    ctx.lineWidth = 1.2;
    ctx.lineJoin = "round";
    ctx.beginPath();
    for (const id of store.robotIds) {
      if (id === store.controlled) continue;
      const p = store.robots.get(id).path;
      let from = this.drawn.get(id) ?? 0;
      if (p.n < from) from = 0;  // decimated: start over (a little overdraw, corrected at the next full redraw)
      if (p.n === from) continue;
      const start = Math.max(0, from - 1);
      for (let i = start; i < p.n; i++) {
        const [sx, sy] = view.worldToScreen(p.xy[2 * i], p.xy[2 * i + 1]);
        if (i === start) ctx.moveTo(sx, sy);
        else ctx.lineTo(sx, sy);
      }
      this.segments += p.n - start;
      this.drawn.set(id, p.n);
    }
    ctx.stroke();
  }
}

/** The controlled robot's path, live, on top of the cached ones. */
export function drawControlledPath(ctx, view, robot) {
  const p = robot.path;
  if (p.n < 2) return;
  ctx.strokeStyle = "rgba(21, 101, 192, 0.9)";
  ctx.lineWidth = 2;
  ctx.lineJoin = "round";
  ctx.beginPath();
  for (let i = 0; i < p.n; i++) {
    const [sx, sy] = view.worldToScreen(p.xy[2 * i], p.xy[2 * i + 1]);
    if (i === 0) ctx.moveTo(sx, sy);
    else ctx.lineTo(sx, sy);
  }
  if (robot.status) {
    const [sx, sy] = view.worldToScreen(robot.status.pose.x, robot.status.pose.y);
    ctx.lineTo(sx, sy);
  }
  ctx.stroke();
}

/** Queued waypoints: a green line from the robot through its queue, each point circled (thesis fig. 4.3). */
export function drawWaypoints(ctx, view, store) {
  for (const id of store.robotIds) {
    const r = store.robots.get(id);
    const s = r.status;
    if (!s || !s.waypoints || s.waypoints.length === 0) continue;
    const controlled = id === store.controlled;
    ctx.globalAlpha = controlled ? 1 : 0.45;
    ctx.strokeStyle = COLOURS.waypoint;
    ctx.lineWidth = controlled ? 2 : 1;
    ctx.beginPath();
    let [px, py] = view.worldToScreen(s.pose.x, s.pose.y);
    ctx.moveTo(px, py);
    for (const w of s.waypoints) {
      [px, py] = view.worldToScreen(w.x, w.y);
      ctx.lineTo(px, py);
    }
    ctx.stroke();
    s.waypoints.forEach((w, i) => {
      const [x, y] = view.worldToScreen(w.x, w.y);
      ctx.beginPath();
      ctx.arc(x, y, controlled ? 6 : 4, 0, 2 * Math.PI);
      ctx.stroke();
      if (controlled) {
        ctx.fillStyle = COLOURS.waypoint;
        ctx.font = "10px system-ui, sans-serif";
        ctx.fillText(String(i + 1), x + 7, y - 6);
      }
    });
  }
  ctx.globalAlpha = 1;
}

/** The controlled robot's current laser returns (world frame, from the frame's own odometry). */
export function drawLaser(ctx, view, frame) {
  if (!frame) return 0;
  const { pose } = frame.odom;
  const l = frame.laser;
  const ranges = l.ranges;
  ctx.fillStyle = COLOURS.laser;
  let n = 0;
  for (let i = 0; i < ranges.length; i++) {
    const r = ranges[i];
    if (!Number.isFinite(r) || r >= l.range_max || r < l.range_min) continue;
    const a = pose.theta + l.angle_min + i * l.angle_increment;
    const [sx, sy] = view.worldToScreen(pose.x + r * Math.cos(a), pose.y + r * Math.sin(a));
    ctx.fillRect(sx - 1.5, sy - 1.5, 3, 3);
    n++;
  }
  return n;
}

/** Victims of the shared registry as small solid boxes by label (thesis 4.8.2). Returns their screen boxes. */
export function drawVictims(ctx, view, victims) {
  const boxes = [];
  const size = Math.max(9, 0.25 * view.scale);
  for (const v of victims.values()) {
    const [sx, sy] = view.worldToScreen(v.position.x, v.position.y);
    if (sx < -size || sy < -size || sx > view.width + size || sy > view.height + size) continue;
    ctx.fillStyle = COLOURS.victim[v.label] ?? COLOURS.victim[0];
    ctx.fillRect(sx - size / 2, sy - size / 2, size, size);
    ctx.strokeStyle = "#fff";
    ctx.lineWidth = 1.5;
    ctx.strokeRect(sx - size / 2, sy - size / 2, size, size);
    if (v.label === VictimLabel.UNKNOWN) {
      ctx.fillStyle = "#fff";
      ctx.font = `bold ${Math.round(size * 0.8)}px system-ui, sans-serif`;
      ctx.textAlign = "center";
      ctx.textBaseline = "middle";
      ctx.fillText("?", sx, sy + 0.5);
      ctx.textAlign = "start";
      ctx.textBaseline = "alphabetic";
    }
    boxes.push({ id: v.victim_id, x: sx, y: sy, r: size / 2 + 4 });
  }
  return boxes;
}

function robotPose(r) {
  if (r.status) return r.status.pose;
  if (r.fleet) return r.fleet.pose;
  if (r.info) return r.info.start;
  return null;
}

/**
 * Robots as boxes of their true size (at least 10 px): empty blue, the
 * controlled one shaded (thesis 4.8.2); a ring for attention, grey when offline.
 * Returns their screen positions for hit testing.
 */
export function drawRobots(ctx, view, store, nowMs, names) {
  const hits = [];
  for (const id of store.robotIds) {
    const r = store.robots.get(id);
    const pose = robotPose(r);
    if (!pose) continue;
    const [sx, sy] = view.worldToScreen(pose.x, pose.y);
    const size = Math.max(10, store.robotSize(id) * view.scale);
    if (sx < -size * 2 || sy < -size * 2 || sx > view.width + size * 2 || sy > view.height + size * 2) continue;
    const controlled = id === store.controlled;
    const offline = !r.statusAt || nowMs - r.statusAt > 2000;
    const att = r.attention ? r.attention.level : Attention.OK;
    ctx.save();
    ctx.translate(sx, sy);
    ctx.rotate(-pose.theta);
    if (controlled) {
      ctx.fillStyle = COLOURS.robotFill;
      ctx.fillRect(-size / 2, -size / 2, size, size);
    }
    ctx.strokeStyle = offline ? COLOURS.offline : COLOURS.robot;
    ctx.lineWidth = controlled ? 2.5 : 1.6;
    if (offline) ctx.setLineDash([3, 3]);
    ctx.strokeRect(-size / 2, -size / 2, size, size);
    ctx.setLineDash([]);
    ctx.beginPath();
    ctx.moveTo(0, 0);
    ctx.lineTo(size / 2 + 4, 0);
    ctx.stroke();
    ctx.restore();
    if (att === Attention.NEEDS_ATTENTION && !offline) {
      ctx.strokeStyle = r.attention.top_severity >= 2 ? COLOURS.critical : COLOURS.needs;
      ctx.lineWidth = 2.5;
      ctx.beginPath();
      ctx.arc(sx, sy, size * 0.85 + 3, 0, 2 * Math.PI);
      ctx.stroke();
    }
    if (r.status && r.status.emergency_stop) {
      ctx.strokeStyle = COLOURS.critical;
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.moveTo(sx - size / 2, sy - size / 2);
      ctx.lineTo(sx + size / 2, sy + size / 2);
      ctx.moveTo(sx + size / 2, sy - size / 2);
      ctx.lineTo(sx - size / 2, sy + size / 2);
      ctx.stroke();
    }
    if (names && (controlled || view.scale >= 12 || store.robotIds.length <= 12)) {
      ctx.font = controlled ? "bold 11px system-ui, sans-serif" : "11px system-ui, sans-serif";
      ctx.fillStyle = offline ? COLOURS.offline : "#0d2c54";
      ctx.fillText(id, sx + size / 2 + 4, sy - size / 2 - 2);
    }
    hits.push({ id, x: sx, y: sy, r: size * 0.75 + 4 });
  }
  return hits;
}

function arrow(ctx, x0, y0, x1, y1, colour, width) {
  const a = Math.atan2(y1 - y0, x1 - x0);
  const head = Math.min(9, Math.hypot(x1 - x0, y1 - y0) * 0.5);
  ctx.strokeStyle = colour;
  ctx.fillStyle = colour;
  ctx.lineWidth = width;
  ctx.beginPath();
  ctx.moveTo(x0, y0);
  ctx.lineTo(x1, y1);
  ctx.stroke();
  ctx.beginPath();
  ctx.moveTo(x1, y1);
  ctx.lineTo(x1 - head * Math.cos(a - 0.4), y1 - head * Math.sin(a - 0.4));
  ctx.lineTo(x1 - head * Math.cos(a + 0.4), y1 - head * Math.sin(a + 0.4));
  ctx.closePath();
  ctx.fill();
}

/**
 * The controlled robot's action vectors (thesis fig. 4.9): every motor schema
 * of the active behaviour (after its gain), the autonomy, joystick and
 * waypoint vectors after evaluation, and the blended result. Lengths are
 * relative: the largest is 80 px. Returns the legend entries.
 */
export function drawVectors(ctx, view, status) {
  if (!status) return [];
  const items = [];
  status.schemas.forEach((s, i) => items.push({ name: `${s.name} (${s.type})`, v: s.vector,
    colour: VECTOR_COLOURS[i % VECTOR_COLOURS.length], width: 2 }));
  for (const k of ["autonomy", "joystick", "waypoint", "blended"]) {
    items.push({ name: k, v: status[k], colour: SPECIAL_VECTORS[k], width: k === "blended" ? 3.5 : 2.5, dash: k !== "blended" });
  }
  const max = Math.max(1e-9, ...items.map((i) => (Number.isFinite(i.v.magnitude) ? i.v.magnitude : 0)));
  const [sx, sy] = view.worldToScreen(status.pose.x, status.pose.y);
  const pxPerUnit = 80 / max;
  for (const it of items) {
    if (!(it.v.magnitude > max * 0.01)) continue;
    // arrowEnd works in world units; here 1 unit = 1 px with the y axis flipped.
    const [ex, ey] = arrowEnd(0, 0, status.pose.theta, it.v, pxPerUnit);
    if (it.dash) ctx.setLineDash([5, 3]);
    arrow(ctx, sx, sy, sx + ex, sy - ey, it.colour, it.width);
    ctx.setLineDash([]);
  }
  return items.map((i) => ({ name: i.name, colour: i.colour, magnitude: i.v.magnitude }));
}

/** The controlled robot's move-to-goal target. */
export function drawGoal(ctx, view, status) {
  if (!status || !status.has_goal) return;
  const [gx, gy] = view.worldToScreen(status.goal.x, status.goal.y);
  const [rx, ry] = view.worldToScreen(status.pose.x, status.pose.y);
  ctx.strokeStyle = COLOURS.goal;
  ctx.lineWidth = 1.5;
  ctx.setLineDash([4, 4]);
  ctx.beginPath();
  ctx.moveTo(rx, ry);
  ctx.lineTo(gx, gy);
  ctx.stroke();
  ctx.setLineDash([]);
  ctx.beginPath();
  ctx.moveTo(gx - 6, gy - 6);
  ctx.lineTo(gx + 6, gy + 6);
  ctx.moveTo(gx + 6, gy - 6);
  ctx.lineTo(gx - 6, gy + 6);
  ctx.stroke();
  ctx.fillStyle = COLOURS.goal;
  ctx.font = "10px system-ui, sans-serif";
  ctx.fillText(status.goal_kind || "goal", gx + 8, gy + 12);
}
