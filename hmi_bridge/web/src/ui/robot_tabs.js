// Robot tabs (thesis 4.7.3): one per robot, coloured by its attention state
// (intervention service), with its alert message; a click makes it the
// controlled robot and focuses the map on it. Virtualised for large teams.

import { h, setClass, setText } from "./dom.js";
import { VirtualList } from "./virtual_list.js";
import { attentionClass, tabState } from "../core/models.js";
import { Attention, ATTENTION_LABEL, MODE_LABEL } from "../core/enums.js";

const ROW = 46;

export class RobotTabs {
  constructor({ store, onSelect }) {
    this.store = store;
    this.onSelect = onSelect;
    this.list = new VirtualList(document.getElementById("robot-list"), {
      rowHeight: ROW,
      empty: "waiting for robots",
      create: () => {
        const el = h("div", { class: "tab", role: "tab" },
          h("div", { class: "stripe" }), h("div", { class: "name" }), h("div", { class: "meta" }),
          h("div", { class: "message" }));
        el.addEventListener("click", () => this.onSelect(el.dataset.robot));
        return el;
      },
      update: (el, item) => this.fill_(el, item),
    });
    this.summary = document.getElementById("robots-summary");
    this.sortToggle = document.getElementById("robots-sort");
    this.sortToggle.addEventListener("change", () => (this.seen = -1));
    this.flashUntil = new Map();
    this.seen = -1;
    this.lastRefresh = 0;
  }

  /** Draws attention to a robot's tab for a few seconds (new alert). */
  flash(id) {
    this.flashUntil.set(id, performance.now() + 2500);
    this.list.dirty = true;
  }

  /** Index of a robot in the list as shown. */
  indexOf(id) {
    return this.list.items.findIndex((r) => r.id === id);
  }

  /** The robot ids in display order. */
  order() {
    return this.list.items.map((r) => r.id);
  }

  render(now) {
    const s = this.store;
    const key = s.v.robots + s.v.attention + s.v.controlled + s.v.alerts;
    // Staleness (offline) depends on time as well: refresh at least once a second.
    if (key !== this.seen || now - this.lastRefresh > 1000) {
      this.seen = key;
      this.lastRefresh = now;
      const nowMs = Date.now();
      let items = s.robotIds.map((id) => {
        const r = s.robots.get(id);
        return { id, r, st: tabState(r, nowMs) };
      });
      if (this.sortToggle.checked) {
        const rank = (st) => (st.level === Attention.NEEDS_ATTENTION ? 3 + st.severity : st.level === Attention.OFFLINE ? 1 : 0);
        items = items.slice().sort((a, b) => rank(b.st) - rank(a.st));
      }
      this.list.setItems(items);
      const needing = items.filter((i) => i.st.level === Attention.NEEDS_ATTENTION).length;
      const offline = items.filter((i) => i.st.level === Attention.OFFLINE).length;
      setText(this.summary, `${items.length}` + (needing ? ` · ${needing} need attention` : "") +
        (offline ? ` · ${offline} offline` : ""));
    }
    this.list.render();
  }

  fill_(el, { id, r, st }) {
    const flashing = (this.flashUntil.get(id) || 0) > performance.now();
    setClass(el, `tab ${attentionClass(st.level, st.severity)}${id === this.store.controlled ? " controlled" : ""}` +
      (flashing ? " flash" : ""));
    el.dataset.robot = id;
    el.title = `${id}: ${ATTENTION_LABEL[st.level] ?? st.level}${st.message ? " - " + st.message : ""}`;
    setText(el.children[1], id);
    const mode = r.status ? MODE_LABEL[r.status.mode] ?? "?" : "";
    const open = r.attention ? r.attention.open_alerts : 0;
    const meta = el.children[2];
    const text = `${r.status && r.status.emergency_stop ? "STOPPED · " : ""}${mode}`;
    if (meta.dataset.text !== `${text}|${open}`) {
      meta.dataset.text = `${text}|${open}`;
      meta.replaceChildren(text, open > 0 ? h("span", { class: "badge alerts", title: "open alerts" }, String(open)) : "");
    }
    setText(el.children[3], st.message || ATTENTION_LABEL[st.level] || "");
  }
}
