// Vision panel (thesis 4.8.1): the controlled robot's camera blobs as boxes,
// robots red, unidentified objects black, real victims green, negative victims
// blue, placed by bearing within the camera's field of view and sized by their
// angular size. Redrawn once per perception cycle.

import { setText } from "./dom.js";
import { blobBox } from "../core/geometry.js";
import { BlobColour } from "../core/enums.js";

const FILL = {
  [BlobColour.RED]: "#d32f2f",
  [BlobColour.GREEN]: "#2e9d44",
  [BlobColour.BLUE]: "#2f6fde",
  [BlobColour.AMBIGUOUS]: "#111111",
};
const NAME = { [BlobColour.RED]: "robot", [BlobColour.GREEN]: "victim", [BlobColour.BLUE]: "negative",
  [BlobColour.AMBIGUOUS]: "unidentified" };

export class VisionPanel {
  constructor({ store }) {
    this.store = store;
    this.canvas = document.getElementById("vision-canvas");
    this.ctx = this.canvas.getContext("2d");
    this.title = document.getElementById("vision-title");
    this.seen = "";
    this.boxes = [];
  }

  render() {
    const s = this.store;
    const r = s.controlledRobot();
    const stale = !r || !r.sensors || Date.now() - r.sensorsAt > 1500;
    const key = `${s.v.sensors}|${s.v.controlled}|${stale}|${this.canvas.clientWidth}`;
    if (key === this.seen) return;
    this.seen = key;
    const dpr = window.devicePixelRatio || 1;
    const w = this.canvas.clientWidth || 320;
    const hgt = Math.round(w * 9 / 16);
    if (this.canvas.width !== Math.round(w * dpr)) {
      this.canvas.width = Math.round(w * dpr);
      this.canvas.height = Math.round(hgt * dpr);
    }
    const ctx = this.ctx;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    // Sky and floor, split at the horizon (blobs sit on it: the camera looks level).
    ctx.fillStyle = "#e9e7e1";
    ctx.fillRect(0, 0, w, hgt / 2);
    ctx.fillStyle = "#d6d2c8";
    ctx.fillRect(0, hgt / 2, w, hgt / 2);
    const fov = r ? s.cameraFov(r.id) : Math.PI / 3;
    // Bearing ticks every 15 degrees.
    ctx.strokeStyle = "#0002";
    ctx.lineWidth = 1;
    for (let deg = -90; deg <= 90; deg += 15) {
      const x = w / 2 - (deg * Math.PI / 180) * (w / fov);
      if (x < 0 || x > w) continue;
      ctx.beginPath();
      ctx.moveTo(x, hgt - (deg === 0 ? 14 : 7));
      ctx.lineTo(x, hgt);
      ctx.stroke();
    }
    this.boxes = [];
    if (!r) {
      setText(this.title, "no robot selected");
      return;
    }
    if (stale) {
      setText(this.title, `${r.id}: no camera frame`);
      ctx.fillStyle = "#555";
      ctx.font = "13px system-ui, sans-serif";
      ctx.fillText("no camera frame", 10, 20);
      return;
    }
    const blobs = [...r.sensors.blobs].sort((a, b) => b.range - a.range);  // far first, near on top
    for (const b of blobs) {
      const box = blobBox(b, fov, w, hgt);
      if (!box) continue;
      ctx.fillStyle = FILL[b.colour] ?? "#777";
      ctx.fillRect(box.x, box.y, box.w, box.h);
      ctx.strokeStyle = "#fff";
      ctx.lineWidth = 1;
      ctx.strokeRect(box.x + 0.5, box.y + 0.5, box.w - 1, box.h - 1);
      ctx.fillStyle = "#222";
      ctx.font = "10px system-ui, sans-serif";
      ctx.fillText(`${b.range.toFixed(1)} m`, box.x, Math.min(hgt - 2, box.y + box.h + 11));
      this.boxes.push({ colour: b.colour, ...box });
    }
    const counts = {};
    for (const b of r.sensors.blobs) counts[NAME[b.colour] ?? "?"] = (counts[NAME[b.colour] ?? "?"] || 0) + 1;
    const text = Object.entries(counts).map(([k, n]) => `${n} ${k}`).join(", ");
    setText(this.title, `${r.id} · ${(fov * 180 / Math.PI).toFixed(0)}° · ${text || "nothing in view"}`);
  }
}
