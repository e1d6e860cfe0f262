// The map panel (thesis 4.8.2): the merged occupancy grid and everything the
// operator needs on it, on one canvas redrawn at most ~30 times a second and
// only when something changed. Left-click centres (or selects a robot, or
// opens the label popup of a victim), drag pans, the wheel zooms, right-click
// adds a waypoint for the controlled robot.

import { h, setText } from "./dom.js";
import { MapView } from "../core/view.js";
import { VictimLabel, VICTIM_LABEL_TEXT } from "../core/enums.js";
import {
  LAYERS, TrailCache, drawBackground, drawSearched, drawControlledPath, drawGoal, drawGrid, drawLaser, drawOccupancy, drawRobots,
  drawVectors, drawVictims, drawWaypoints,
} from "./map_layers.js";

const DRAG_PX = 4;

export class MapPanel {
  constructor({ store, commands, onSelectRobot, toast }) {
    this.store = store;
    this.commands = commands;
    this.onSelectRobot = onSelectRobot;
    this.toast = toast;
    this.wrap = document.getElementById("map-wrap");
    this.canvas = document.getElementById("map-canvas");
    this.ctx = this.canvas.getContext("2d");
    this.popup = document.getElementById("victim-popup");
    this.legend = document.getElementById("vector-legend");
    this.readout = document.getElementById("map-readout");
    this.status = document.getElementById("map-status");
    this.view = new MapView();
    this.trails = new TrailCache();
    this.searchedCache = {};  // drawSearched()'s canvas
    this.layers = this.loadLayers_();
    this.follow = false;
    this.fitted = false;
    this.dirty = true;
    this.seen = "";
    this.hits = { robots: [], victims: [] };
    this.stats = { frames: 0, uploadedPx: 0, searchedPx: 0, laserPoints: 0 };
    this.legendKey = "";
    this.buildLayerMenu_();
    this.bindToolbar_();
    this.bindPointer_();
    new ResizeObserver(() => this.resize_()).observe(this.wrap);
    this.resize_();
  }

  // ------------------------------------------------------------------ public
  /** Centres the map on a robot (tab click). */
  focusRobot(id) {
    const r = this.store.robots.get(id);
    const pose = r && (r.status ? r.status.pose : r.fleet ? r.fleet.pose : r.info ? r.info.start : null);
    if (pose) this.view.centreOn(pose.x, pose.y);
    this.dirty = true;
  }

  fitArena() {
    const w = this.store.world;
    if (w) this.view.fit(0, 0, w.width, w.height, 16);
    else if (this.store.map.info) {
      const g = this.store.map.info;
      this.view.fit(g.origin_x, g.origin_y, g.origin_x + g.width * g.resolution, g.origin_y + g.height * g.resolution);
    }
    this.dirty = true;
  }

  setFollow(on) {
    this.follow = on;
    document.getElementById("follow-button").classList.toggle("on", on);
    if (on && this.store.controlled) this.focusRobot(this.store.controlled);
  }

  zoom(factor) {
    this.view.zoomAt(this.view.width / 2, this.view.height / 2, factor);
    this.dirty = true;
  }

  toggleLayersMenu() {
    const m = document.getElementById("layers-menu");
    m.hidden = !m.hidden;
  }

  /** Canvas-relative CSS pixel of a world point, plus the canvas's page offset (tests and tools). */
  worldToClient(x, y) {
    const [sx, sy] = this.view.worldToScreen(x, y);
    const r = this.canvas.getBoundingClientRect();
    return { x: r.left + sx, y: r.top + sy };
  }

  closePopup() {
    this.popup.hidden = true;
    this.popupVictim = null;
  }

  /** Opens the label popup for victim `id` at canvas point (sx, sy). */
  openVictimPopup(id, sx, sy) {
    const v = this.store.victims.get(id);
    if (!v) return;
    this.popupVictim = id;
    const label = (l) => {
      this.commands.label(id, l);
      this.closePopup();
    };
    this.popup.replaceChildren(
      h("div", {}, h("b", {}, `Victim ${id}`), ` · ${VICTIM_LABEL_TEXT[v.label] ?? v.label}`),
      h("div", { class: "note" }, `at (${v.position.x.toFixed(2)}, ${v.position.y.toFixed(2)}) m, first seen by ` +
        `${v.first_seen_by || "?"}` + (v.labelled_by ? `; labelled by ${v.labelled_by}` : "")),
      h("div", { class: "row" },
        h("button", { class: "real", onclick: () => label(VictimLabel.REAL), title: "R" }, "Real victim"),
        h("button", { class: "negative", onclick: () => label(VictimLabel.NEGATIVE), title: "N" }, "Negative"),
        h("button", { class: "close", onclick: () => this.closePopup(), title: "Esc" }, "×")));
    this.popup.hidden = false;
    const pw = this.popup.offsetWidth;
    const ph = this.popup.offsetHeight;
    this.popup.style.left = `${Math.min(Math.max(4, sx + 10), this.view.width - pw - 4)}px`;
    this.popup.style.top = `${Math.min(Math.max(4, sy + 10), this.view.height - ph - 4)}px`;
  }

  /** Keys while the popup is open: R real, N negative, Esc close. True if handled. */
  popupKey(key) {
    if (this.popupVictim == null) return false;
    if (key === "Escape") this.closePopup();
    else if (key === "r" || key === "R") {
      this.commands.label(this.popupVictim, VictimLabel.REAL);
      this.closePopup();
    } else if (key === "n" || key === "N") {
      this.commands.label(this.popupVictim, VictimLabel.NEGATIVE);
      this.closePopup();
    } else return false;
    return true;
  }

  render(now) {
    const s = this.store;
    if (!this.fitted && (s.world || s.map.info) && this.view.width > 10) {
      this.fitted = true;
      this.fitArena();
    }
    const c = s.controlledRobot();
    if (this.follow && c && c.status) this.view.centreOn(c.status.pose.x, c.status.pose.y);
    const key = `${s.v.status}|${s.v.sensors}|${s.v.victims}|${s.v.world}|${s.v.controlled}|${s.v.attention}|` +
      `${s.map.version}|${s.searched.version}|${this.view.version}`;
    if (key === this.seen && !this.dirty && !this.trails.pending) return;
    this.seen = key;
    this.dirty = false;
    this.draw_(now);
  }

  // ------------------------------------------------------------------ drawing
  draw_(now) {
    const { ctx, view, store: s } = this;
    const dpr = window.devicePixelRatio || 1;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const L = this.layers;
    drawBackground(ctx, view, s.world);
    if (L.searched) this.stats.searchedPx += drawSearched(ctx, view, s.searched, this.searchedCache);
    if (L.grid) drawGrid(ctx, view);
    // With the layer off, tiles keep their dirty rectangles until it is on again.
    if (L.map) this.stats.uploadedPx += drawOccupancy(ctx, view, s.map);
    const c = s.controlledRobot();
    if (L.paths) {
      this.trails.draw(ctx, view, s, dpr, now);
      if (c) drawControlledPath(ctx, view, c);
    }
    if (L.waypoints) drawWaypoints(ctx, view, s);
    if (L.laser && c && c.sensors && Date.now() - c.sensorsAt < 2000) this.stats.laserPoints = drawLaser(ctx, view, c.sensors);
    if (L.goal && c) drawGoal(ctx, view, c.status);
    this.hits.victims = L.victims ? drawVictims(ctx, view, s.victims) : [];
    this.hits.robots = L.robots ? drawRobots(ctx, view, s, Date.now(), L.names) : [];
    const legend = L.vectors && c && c.status ? drawVectors(ctx, view, c.status) : [];
    this.updateLegend_(legend);
    this.stats.frames++;
    const m = s.map;
    setText(this.status, m.info
      ? `map ${m.synced ? "in sync" : "waiting for a snapshot"} · ${m.visibleCells} cells · ${m.everShownArea().toFixed(2)} m²` +
        ` · searched ${s.searched.area().toFixed(1)} m²`
      : "merged map: no data yet");
    this.status.title = "the fleet's merged occupancy grid: cells shown now, and the area it has ever shown; " +
      "the area the robots' cameras have searched";
  }

  updateLegend_(items) {
    const shown = items.filter((i) => i.magnitude > 0);
    const key = shown.map((i) => `${i.name}:${i.magnitude.toFixed(1)}`).join("|");
    if (key === this.legendKey) return;
    this.legendKey = key;
    this.legend.hidden = shown.length === 0;
    this.legend.replaceChildren(...shown.map((i) =>
      h("div", {}, h("i", { style: { background: i.colour } }), `${i.name} ${i.magnitude.toFixed(1)}`)));
  }

  resize_() {
    const r = this.wrap.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    this.canvas.width = Math.max(1, Math.round(r.width * dpr));
    this.canvas.height = Math.max(1, Math.round(r.height * dpr));
    this.view.resize(r.width, r.height);
    this.dirty = true;
  }

  // ------------------------------------------------------------------ layers menu and toolbar
  loadLayers_() {
    let saved = {};
    try {
      saved = JSON.parse(localStorage.getItem("usar.layers") || "{}");
    } catch {
      saved = {};
    }
    return Object.fromEntries(LAYERS.map((l) => [l.key, typeof saved[l.key] === "boolean" ? saved[l.key] : l.on]));
  }

  setLayer(key, on) {
    this.layers[key] = on;
    localStorage.setItem("usar.layers", JSON.stringify(this.layers));
    const box = document.querySelector(`#layers-menu input[data-layer="${key}"]`);
    if (box) box.checked = on;
    this.dirty = true;
  }

  buildLayerMenu_() {
    const menu = document.getElementById("layers-menu");
    menu.replaceChildren(...LAYERS.map((l) => {
      const box = h("input", { type: "checkbox", dataset: { layer: l.key } });
      box.checked = this.layers[l.key];
      box.addEventListener("change", () => this.setLayer(l.key, box.checked));
      return h("label", {}, box, l.label);
    }));
    document.getElementById("layers-button").addEventListener("click", (e) => {
      e.stopPropagation();
      this.toggleLayersMenu();
    });
    document.addEventListener("click", (e) => {
      if (!menu.hidden && !menu.contains(e.target)) menu.hidden = true;
    });
  }

  bindToolbar_() {
    document.getElementById("fit-button").addEventListener("click", () => this.fitArena());
    document.getElementById("follow-button").addEventListener("click", () => this.setFollow(!this.follow));
    document.getElementById("zoom-in").addEventListener("click", () => this.zoom(1.4));
    document.getElementById("zoom-out").addEventListener("click", () => this.zoom(1 / 1.4));
  }

  // ------------------------------------------------------------------ pointer
  bindPointer_() {
    const cv = this.canvas;
    let down = null;
    const local = (e) => {
      const r = cv.getBoundingClientRect();
      return [e.clientX - r.left, e.clientY - r.top];
    };
    cv.addEventListener("pointerdown", (e) => {
      if (e.button !== 0) return;
      const [x, y] = local(e);
      down = { x, y, lastX: x, lastY: y, dragging: false, id: e.pointerId };
      cv.setPointerCapture(e.pointerId);
    });
    cv.addEventListener("pointermove", (e) => {
      const [x, y] = local(e);
      const [wx, wy] = this.view.screenToWorld(x, y);
      setText(this.readout, `(${wx.toFixed(2)}, ${wy.toFixed(2)}) m`);
      if (!down) return;
      if (!down.dragging && Math.hypot(x - down.x, y - down.y) > DRAG_PX) {
        down.dragging = true;
        if (this.follow) this.setFollow(false);
      }
      if (down.dragging) {
        this.view.panBy(x - down.lastX, y - down.lastY);
        down.lastX = x;
        down.lastY = y;
      }
    });
    const up = (e) => {
      if (!down || e.pointerId !== down.id) return;
      const d = down;
      down = null;
      if (cv.hasPointerCapture(e.pointerId)) cv.releasePointerCapture(e.pointerId);
      if (!d.dragging && e.type === "pointerup") this.click_(d.x, d.y);
    };
    cv.addEventListener("pointerup", up);
    cv.addEventListener("pointercancel", up);
    cv.addEventListener("contextmenu", (e) => {
      e.preventDefault();
      const [x, y] = local(e);
      this.addWaypoint_(x, y);
    });
    cv.addEventListener("wheel", (e) => {
      e.preventDefault();
      const [x, y] = local(e);
      this.view.zoomAt(x, y, Math.exp(-e.deltaY * 0.0015));
    }, { passive: false });
  }

  hitTest_(x, y) {
    for (const v of this.hits.victims) if (Math.hypot(x - v.x, y - v.y) <= v.r) return { victim: v.id };
    let best = null;
    for (const r of this.hits.robots) {
      const d = Math.hypot(x - r.x, y - r.y);
      if (d <= r.r && (!best || d < best.d)) best = { robot: r.id, d };
    }
    return best;
  }

  click_(x, y) {
    const hit = this.hitTest_(x, y);
    if (hit && hit.victim !== undefined) {
      this.openVictimPopup(hit.victim, x, y);
      return;
    }
    this.closePopup();
    if (hit && hit.robot) {
      this.onSelectRobot(hit.robot);
      return;
    }
    const [wx, wy] = this.view.screenToWorld(x, y);
    if (this.follow) this.setFollow(false);
    this.view.centreOn(wx, wy);
  }

  addWaypoint_(x, y) {
    const id = this.store.controlled;
    if (!id) {
      this.toast({ title: "No controlled robot", text: "Click a robot tab first; waypoints go to the controlled robot.",
        cls: "rejected" });
      return;
    }
    const [wx, wy] = this.view.screenToWorld(x, y);
    this.commands.waypointAdd(id, [{ x: Math.round(wx * 1000) / 1000, y: Math.round(wy * 1000) / 1000 }]);
  }
}
