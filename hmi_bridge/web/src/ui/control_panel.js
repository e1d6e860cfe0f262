// The controlled robot's panel: what it is doing and why (mode, behaviour, FSM
// state, evaluator findings, stop reason), and the operator's levers: mode
// selector, autonomy slider (MODE_ACTION_SET_WEIGHT), override toggle,
// emergency stop and release, the joystick pad and the waypoint queue.

import { h, num, setClass, setHidden, setText } from "./dom.js";
import { Mode, MODE_LABEL } from "../core/enums.js";

const EVAL_REASON = ["too close to an obstacle", "away from an object of interest"];

export class ControlPanel {
  constructor({ store, commands, joystick }) {
    this.store = store;
    this.commands = commands;
    this.joystick = joystick;
    this.root = document.getElementById("control-panel");
    this.seen = "";
    this.build_();
  }

  build_() {
    const e = (this.el = {});
    e.title = h("span", {}, "Control");
    e.mode = h("span", { class: "mode-badge" });
    e.stopBadge = h("span", { class: "mode-badge stop-badge", hidden: true }, "E-STOP");
    e.kv = h("dl", { class: "kv" });
    e.modeSelect = h("select", { id: "mode-select", title: "mediator mode (thesis 3.4.2)" },
      ...MODE_LABEL.map((l, i) => h("option", { value: String(i) }, l)));
    e.modeSelect.addEventListener("change", () => {
      const id = this.store.controlled;
      if (id) this.commands.mode(id, Number(e.modeSelect.value));
      e.modeSelect.blur();
    });
    e.weight = h("input", { id: "autonomy-slider", type: "range", min: "0", max: "1", step: "0.05",
      title: "autonomy weight: 0 = the operator alone, 1 = autonomy alone (puts the robot in weighted mode)" });
    e.weightOut = h("output", {});
    e.weight.addEventListener("pointerdown", () => (this.draggingWeight = true));
    e.weight.addEventListener("input", () => setText(e.weightOut, num(Number(e.weight.value), 2)));
    e.weight.addEventListener("change", () => {
      this.draggingWeight = false;
      const id = this.store.controlled;
      const r = this.store.controlledRobot();
      if (id) {
        const w = Number(e.weight.value);
        // The slider is the weighted mode's lever (thesis 4.8): moving it asks for that mode.
        if (r && r.status && r.status.mode !== Mode.WEIGHTED) this.commands.mode(id, Mode.WEIGHTED);
        this.commands.weight(id, w);
      }
      e.weight.blur();
    });
    e.override = h("input", { id: "override-toggle", type: "checkbox" });
    e.override.addEventListener("change", () => {
      const id = this.store.controlled;
      if (id) this.commands.override(id, e.override.checked);
      e.override.blur();
    });
    e.stop = h("button", { id: "estop-robot", class: "danger", title: "emergency stop this robot" }, "Stop robot");
    e.release = h("button", { id: "release-robot", title: "release this robot's emergency stop" }, "Release");
    e.stop.addEventListener("click", () => this.store.controlled && this.commands.estop(this.store.controlled, true));
    e.release.addEventListener("click", () => this.store.controlled && this.commands.estop(this.store.controlled, false));
    e.wpList = h("ol", { id: "waypoint-list" });
    e.wpCount = h("span", { class: "muted" });
    e.wpClear = h("button", { id: "waypoints-reset", title: "empty the queue (X)" }, "Reset");
    e.wpClear.addEventListener("click", () => this.store.controlled && this.commands.waypointClear(this.store.controlled));
    e.gain = h("input", { id: "waypoint-gain", type: "range", min: "0", max: "200", step: "1",
      title: "waypoint manager gain (thesis 4.7.2)" });
    e.gainOut = h("output", {});
    e.gain.addEventListener("pointerdown", () => (this.draggingGain = true));
    e.gain.addEventListener("input", () => setText(e.gainOut, e.gain.value));
    e.gain.addEventListener("change", () => {
      this.draggingGain = false;
      if (this.store.controlled) this.commands.waypointGain(this.store.controlled, Number(e.gain.value));
      e.gain.blur();
    });
    this.root.replaceChildren(
      h("h2", {}, e.title, e.mode, e.stopBadge),
      e.kv,
      h("div", { class: "row" }, h("label", { for: "mode-select" }, "Mode"), e.modeSelect,
        h("label", { class: "small", title: "operator commands unquestioned: the evaluator only reports" }, e.override,
          " override")),
      h("div", { class: "row slider-row" }, h("label", { for: "autonomy-slider" }, "Autonomy"),
        h("span", { class: "small" }, "operator"), e.weight, h("span", { class: "small" }, "robot"), e.weightOut),
      h("div", { class: "row" }, e.stop, e.release, h("span", { class: "note" }, "Space stops every robot")),
      h("div", { class: "drive" }, this.joystick.element(),
        h("div", { class: "waypoints" },
          h("div", { class: "row" }, h("b", {}, "Waypoints"), e.wpCount, e.wpClear),
          e.wpList,
          h("div", { class: "row slider-row" }, h("span", { class: "small" }, "gain"), e.gain, e.gainOut),
          h("div", { class: "note" }, "right-click the map to add one"))));
  }

  render() {
    const s = this.store;
    const r = s.controlledRobot();
    const st = r && r.status;
    const key = `${s.v.controlled}|${st ? `${st.tick}` : "-"}|${r && r.sim ? r.sim.tick : "-"}`;
    if (key === this.seen) return;
    this.seen = key;
    const e = this.el;
    const disabled = !st;
    for (const c of [e.modeSelect, e.weight, e.override, e.stop, e.release, e.wpClear, e.gain]) c.disabled = disabled;
    setText(e.title, r ? `Control ${r.id}` : "Control: click a robot tab");
    if (!st) {
      setText(e.mode, r ? "no status" : "");
      setHidden(e.stopBadge, true);
      e.kv.replaceChildren();
      return;
    }
    setText(e.mode, MODE_LABEL[st.mode] ?? `mode ${st.mode}`);
    setHidden(e.stopBadge, !st.emergency_stop);
    if (document.activeElement !== e.modeSelect) e.modeSelect.value = String(st.mode);
    if (!this.draggingWeight && document.activeElement !== e.weight) {
      e.weight.value = String(st.autonomy_weight);
      setText(e.weightOut, num(st.autonomy_weight, 2));
    }
    e.override.checked = st.override_active;
    if (!this.draggingGain && document.activeElement !== e.gain) {
      e.gain.value = String(st.waypoint_gain);
      setText(e.gainOut, num(st.waypoint_gain, 0));
    }
    const rows = [
      ["behaviour", `${st.behaviour} · ${st.fsm_state}`],
      ["speed", `${num(st.linear, 2)} m/s, ${num(st.angular, 2)} rad/s`],
      ["pose", `(${num(st.pose.x, 2)}, ${num(st.pose.y, 2)}) ${num(st.pose.theta * 180 / Math.PI, 0)}°`],
    ];
    if (st.has_goal) rows.push(["goal", `${st.goal_kind} (${num(st.goal.x, 1)}, ${num(st.goal.y, 1)})`]);
    if (st.stop_reason) rows.push(["stopped", st.stop_reason, "warn"]);
    for (const n of st.evaluator) {
      rows.push([`evaluator`, `${n.source}: ${EVAL_REASON[n.reason] ?? n.reason} x${num(n.factor, 2)}` +
        `${n.applied ? "" : " (override: not applied)"}${n.message ? ` - ${n.message}` : ""}`, "warn"]);
    }
    if (r.sim && r.sim.safe_stopped) rows.push(["sim", `safe stop: ${r.sim.stop_reason}`, "warn"]);
    if (st.sensor_age > 0.5) rows.push(["sensors", `${num(st.sensor_age, 1)} s old`, "warn"]);
    const kvKey = JSON.stringify(rows);
    if (kvKey !== this.kvKey) {
      this.kvKey = kvKey;
      e.kv.replaceChildren(...rows.flatMap(([k, v, cls]) => [h("dt", {}, k), h("dd", { class: cls || "", title: v }, v)]));
    }
    const wps = st.waypoints;
    setText(e.wpCount, `${wps.length} queued`);
    const wpKey = wps.map((w) => `${w.x.toFixed(2)},${w.y.toFixed(2)}`).join(";");
    if (wpKey !== this.wpKey) {
      this.wpKey = wpKey;
      e.wpList.replaceChildren(...wps.map((w) => h("li", {}, `(${num(w.x, 2)}, ${num(w.y, 2)})`)));
    }
    setClass(e.stop, st.emergency_stop ? "danger engaged" : "danger");
  }
}
