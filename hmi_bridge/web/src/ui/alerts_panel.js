// Open alerts (intervention service, thesis 3.4.1), most severe first, with
// acknowledge and resolve. A newly raised alert sounds (WebAudio) and flashes
// the panel and the robot's tab.

import { h, setClass, setText } from "./dom.js";
import { VirtualList } from "./virtual_list.js";
import { openAlertsSorted, seconds } from "../core/models.js";
import { AlertState, SEVERITY_LABEL } from "../core/enums.js";

const ROW = 66;

export class AlertsPanel {
  constructor({ store, commands, onSelectRobot }) {
    this.store = store;
    this.commands = commands;
    this.onSelectRobot = onSelectRobot;
    this.panel = document.getElementById("alerts-panel");
    this.summary = document.getElementById("alerts-summary");
    this.list = new VirtualList(document.getElementById("alert-list"), {
      rowHeight: ROW,
      empty: "no open alerts",
      create: () => {
        const ack = h("button", { class: "ack", title: "acknowledge: you are on it (K for the controlled robot)" }, "Ack");
        const resolve = h("button", { class: "resolve", title: "resolve: the problem is dealt with" }, "Resolve");
        const el = h("div", { class: "alert" }, h("div", { class: "title" }), h("div", { class: "actions" }, ack, resolve),
          h("div", { class: "text" }));
        ack.addEventListener("click", (e) => {
          e.stopPropagation();
          this.commands.alert(el.dataset.alert, "ACKNOWLEDGE");
        });
        resolve.addEventListener("click", (e) => {
          e.stopPropagation();
          this.commands.alert(el.dataset.alert, "RESOLVE");
        });
        el.addEventListener("click", () => el.dataset.robot && this.onSelectRobot(el.dataset.robot));
        return el;
      },
      update: (el, a) => this.fill_(el, a),
    });
    this.seen = -1;
    this.lastRefresh = 0;
  }

  flash() {
    this.panel.classList.remove("flash");
    void this.panel.offsetWidth;  // restart the animation
    this.panel.classList.add("flash");
  }

  render(now) {
    const s = this.store;
    if (s.v.alerts !== this.seen || now - this.lastRefresh > 1000) {
      this.seen = s.v.alerts;
      this.lastRefresh = now;
      const open = openAlertsSorted(s.alerts.known.values());
      this.list.setItems(open);
      const raised = open.filter((a) => a.state === AlertState.RAISED).length;
      setText(this.summary, open.length ? `${open.length} open · ${raised} new` : "");
    }
    this.list.render();
  }

  fill_(el, a) {
    const acked = a.state === AlertState.ACKNOWLEDGED;
    setClass(el, `alert sev-${a.severity}${acked ? " acked" : ""}`);
    el.dataset.alert = String(a.alert_id);
    el.dataset.robot = a.robot_id;
    el.dataset.kind = a.kind;
    const age = Math.max(0, this.store.simTime() - seconds(a.raised_at));
    setText(el.children[0], `${SEVERITY_LABEL[a.severity] ?? a.severity} · ${a.robot_id || "fleet"} · ${a.kind}` +
      ` · ${age < 90 ? `${age.toFixed(0)} s` : `${(age / 60).toFixed(0)} min`}` +
      (a.escalations ? ` · escalated ${a.escalations}x` : ""));
    el.children[1].children[0].disabled = acked;
    el.children[1].children[0].textContent = acked ? "Acked" : "Ack";
    const by = acked && a.acknowledged_by ? ` (acknowledged by ${a.acknowledged_by})` : "";
    setText(el.children[2], a.message + by);
    el.title = a.message + by;
  }
}
