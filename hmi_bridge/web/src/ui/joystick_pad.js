// The joystick (thesis 4.7.1): a square pad with a crosshair; the pointer's
// offset from the centre is the command (up = forward, left of the line = turn
// left). Keyboard: W/A/S/D or the arrow keys (Shift = half deflection). While
// held it sends a JoystickCommand every 100 ms (10 Hz: the controller treats
// input older than 0.5 s as released) and once more with released = true on
// let-go, so a robot never keeps the last deflection.

import { padDeflection, padPoint, keysDeflection } from "../core/geometry.js";

const PERIOD_MS = 100;
const MIN_GAP_MS = 50;

export class JoystickPad {
  constructor({ store, commands }) {
    this.store = store;
    this.commands = commands;
    this.canvas = null;
    this.pointer = null;  // [forward, left] from the pointer, or null
    this.keys = null;  // [forward, left] from the keyboard, or null
    this.robot = null;  // robot receiving the current deflection
    this.timer = null;
    this.lastSent = 0;
    this.sent = 0;
  }

  /** Builds the pad's canvas. */
  element() {
    const c = document.createElement("canvas");
    c.id = "joystick";
    c.title = "joystick: press and drag (or W/A/S/D, arrow keys; Shift = fine)";
    this.canvas = c;
    const size = () => c.getBoundingClientRect().width || 150;
    const at = (e) => {
      const r = c.getBoundingClientRect();
      return padDeflection(e.clientX - r.left, e.clientY - r.top, size());
    };
    c.addEventListener("pointerdown", (e) => {
      if (e.button !== 0) return;
      c.setPointerCapture(e.pointerId);
      this.pointer = at(e);
      this.update_();
    });
    c.addEventListener("pointermove", (e) => {
      if (!this.pointer) return;
      this.pointer = at(e);
      this.update_();
    });
    const up = () => {
      if (!this.pointer) return;
      this.pointer = null;
      this.update_();
    };
    c.addEventListener("pointerup", up);
    c.addEventListener("pointercancel", up);
    c.addEventListener("lostpointercapture", up);
    window.addEventListener("blur", () => this.releaseAll());
    document.addEventListener("visibilitychange", () => document.hidden && this.releaseAll());
    this.draw();
    return c;
  }

  /** Keyboard deflection from the set of held direction names. */
  setKeys(held, fine) {
    this.keys = held.size ? keysDeflection(held, fine) : null;
    this.update_();
  }

  /** Lets go of everything (window lost focus, robot changed). */
  releaseAll() {
    this.pointer = null;
    this.keys = null;
    this.update_();
  }

  active() {
    return this.pointer || this.keys;
  }

  deflection() {
    return this.pointer || this.keys || [0, 0];
  }

  update_() {
    const target = this.store.controlled;
    // Switching robots mid-deflection releases the old one first.
    if (this.robot && this.robot !== target) this.release_();
    if (this.active() && target) {
      // A new deflection is sent when it starts; only a continued one (pointer moves) is held
      // to MIN_GAP_MS, so a quick tap right after a release still reaches the robot.
      if (!this.robot) {
        this.robot = target;
        this.send_();
      } else {
        this.sendNow_();
      }
      if (!this.timer) this.timer = setInterval(() => this.tick_(), PERIOD_MS);
    } else if (this.robot) {
      this.release_();
    }
    this.draw();
  }

  tick_() {
    if (!this.active() || !this.robot) return;
    this.send_();
  }

  sendNow_() {
    if (performance.now() - this.lastSent < MIN_GAP_MS) return;
    this.send_();
  }

  send_() {
    const [f, l] = this.deflection();
    this.commands.joystick(this.robot, Math.round(f * 1000) / 1000, Math.round(l * 1000) / 1000, false);
    this.lastSent = performance.now();
    this.sent++;
  }

  release_() {
    if (this.timer) clearInterval(this.timer);
    this.timer = null;
    if (this.robot) this.commands.joystick(this.robot, 0, 0, true);
    this.robot = null;
  }

  draw() {
    const c = this.canvas;
    if (!c) return;
    const dpr = window.devicePixelRatio || 1;
    const size = c.getBoundingClientRect().width || 150;
    if (c.width !== Math.round(size * dpr)) {
      c.width = Math.round(size * dpr);
      c.height = Math.round(size * dpr);
    }
    const ctx = c.getContext("2d");
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, size, size);
    const half = size / 2;
    ctx.strokeStyle = "#2c3a46";
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.arc(half, half, half - 2, 0, 2 * Math.PI);
    ctx.moveTo(half, 4);
    ctx.lineTo(half, size - 4);
    ctx.moveTo(4, half);
    ctx.lineTo(size - 4, half);
    ctx.stroke();
    ctx.fillStyle = "#8b98a5";
    ctx.font = "10px system-ui, sans-serif";
    ctx.fillText("forward", half + 4, 12);
    const [f, l] = this.deflection();
    const [x, y] = padPoint(f, l, size);
    const on = this.active() && this.robot;
    ctx.strokeStyle = on ? "#4ea1ff" : "#44515d";
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(half, half);
    ctx.lineTo(x, y);
    ctx.stroke();
    ctx.fillStyle = on ? "#4ea1ff" : "#44515d";
    ctx.beginPath();
    ctx.arc(x, y, 9, 0, 2 * Math.PI);
    ctx.fill();
  }
}
