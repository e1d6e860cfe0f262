// Keyboard shortcuts. Space is the emergency stop of every robot, from
// anywhere except a text field (where Escape leaves the field first). The
// table below is also what the help overlay shows (docs/console.md lists it).

import { h, isTextField } from "./dom.js";

const DIRECTIONS = {
  ArrowUp: "up", KeyW: "up", ArrowDown: "down", KeyS: "down",
  ArrowLeft: "left", KeyA: "left", ArrowRight: "right", KeyD: "right",
};

export const SHORTCUTS = [
  ["Space", "EMERGENCY STOP every robot (release with the 'release all' button)"],
  ["W A S D / arrows", "joystick for the controlled robot while held (Shift: half deflection)"],
  ["1 … 9", "control robot 1 … 9 of the list"],
  ["[  ]", "control the previous / next robot"],
  ["N", "control the next robot that needs attention (most severe alert first)"],
  ["K", "acknowledge the controlled robot's top alert"],
  ["X", "reset (empty) the controlled robot's waypoint queue"],
  ["C", "follow the controlled robot on the map (on / off)"],
  ["F", "fit the whole arena in the map"],
  ["+  -", "zoom the map in / out"],
  ["L", "open the map's layer menu"],
  ["R / N in the victim popup", "label the victim real / negative"],
  ["M", "alert sound on / off"],
  ["Esc", "close popups and menus, leave a text field"],
  ["?", "this help"],
];

export class Keyboard {
  /** `actions`: estopAll, joystickKeys(held, fine), selectIndex(i), selectStep(d), nextAttention,
   *  ackTop, clearWaypoints, toggleFollow, fit, zoom(f), layers, mute, popupKey(key) -> bool, closeAll, help */
  constructor(actions) {
    this.a = actions;
    this.held = new Set();
    window.addEventListener("keydown", (e) => this.down_(e), { capture: true });
    window.addEventListener("keyup", (e) => this.up_(e), { capture: true });
    window.addEventListener("blur", () => this.releaseAll_());
  }

  releaseAll_() {
    if (!this.held.size) return;
    this.held.clear();
    this.a.joystickKeys(this.held, false);
  }

  down_(e) {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    if (isTextField(e.target)) {
      if (e.key === "Escape") e.target.blur();
      return;
    }
    if (this.a.popupKey(e.key)) {
      e.preventDefault();
      e.stopPropagation();
      return;
    }
    if (e.code === "Space") {
      e.preventDefault();
      e.stopPropagation();
      if (!e.repeat) this.a.estopAll();
      return;
    }
    const dir = DIRECTIONS[e.code];
    if (dir) {
      e.preventDefault();
      e.stopPropagation();
      this.held.add(dir);
      this.a.joystickKeys(this.held, e.shiftKey);
      return;
    }
    if (e.repeat) return;
    let handled = true;
    switch (e.key) {
      case "[": this.a.selectStep(-1); break;
      case "]": this.a.selectStep(1); break;
      case "n": case "N": this.a.nextAttention(); break;
      case "k": case "K": this.a.ackTop(); break;
      case "x": case "X": this.a.clearWaypoints(); break;
      case "c": case "C": this.a.toggleFollow(); break;
      case "f": case "F": this.a.fit(); break;
      case "+": case "=": this.a.zoom(1.4); break;
      case "-": case "_": this.a.zoom(1 / 1.4); break;
      case "l": case "L": this.a.layers(); break;
      case "m": case "M": this.a.mute(); break;
      case "?": this.a.help(); break;
      case "Escape": this.a.closeAll(); break;
      default:
        if (/^Digit[1-9]$/.test(e.code)) this.a.selectIndex(Number(e.code.slice(5)) - 1);
        else handled = false;
    }
    if (handled) {
      e.preventDefault();
      e.stopPropagation();
    }
  }

  up_(e) {
    if (e.code === "Space" && !isTextField(e.target)) {
      e.preventDefault();  // a focused button would otherwise "click" on Space's keyup
      e.stopPropagation();
    }
    const dir = DIRECTIONS[e.code];
    if (dir && this.held.delete(dir)) this.a.joystickKeys(this.held, e.shiftKey);
    else if (e.key === "Shift" && this.held.size) this.a.joystickKeys(this.held, false);
  }
}

/** The help overlay's content. */
export function helpContent() {
  return h("div", {}, h("h3", {}, "Keyboard"),
    h("table", {}, ...SHORTCUTS.map(([k, v]) => h("tr", {}, h("td", {}, h("kbd", {}, k)), h("td", {}, v)))),
    h("h3", {}, "Mouse on the map"),
    h("div", {}, "left-click: centre there (on a robot: control it; on a victim: label it) · drag: pan · " +
      "wheel: zoom · right-click: waypoint for the controlled robot"),
    h("p", { class: "muted" }, "Esc or click to close."));
}
