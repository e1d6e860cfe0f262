// Every command and its fate: pending, accepted, or refused with the bridge's
// (or the controller's) reason, newest first; refusals also pop up as toasts.

import { h, setText } from "./dom.js";

const STATE_ICON = { pending: "…", accepted: "✓", rejected: "✗", "no reply": "?" };
const SHOWN = 60;

export class CommandLog {
  constructor({ store, commands, toast }) {
    this.store = store;
    this.commands = commands;
    this.toast = toast;
    this.root = document.getElementById("command-log");
    this.summary = document.getElementById("log-summary");
    this.seen = -1;
    this.rows = new Map();  // entry -> row element
    commands.onComplete((e) => {
      if (e.state === "rejected")
        this.toast({ title: `Refused: ${e.summary}`, text: e.reason || "no reason given", cls: "rejected" });
      else if (e.state === "no reply") this.toast({ title: `No reply yet: ${e.summary}`, text: e.reason, cls: "rejected" });
    });
  }

  render() {
    const c = this.commands;
    if (c.version === this.seen) return;
    this.seen = c.version;
    const entries = c.log.slice(-SHOWN).reverse();
    const keep = new Set(entries);
    for (const [e, row] of this.rows) {
      if (!keep.has(e)) {
        row.remove();
        this.rows.delete(e);
      }
    }
    let prev = null;
    for (const e of entries) {
      let row = this.rows.get(e);
      if (!row) {
        const t = new Date(e.sentAt);
        row = h("div", { class: "entry" }, h("span", { class: "time" }, t.toTimeString().slice(0, 8)),
          h("span", { class: "state" }), h("span", { class: "what" }, h("span", { class: "summary" }),
            h("span", { class: "reason" })));
        this.rows.set(e, row);
      }
      row.className = `entry ${e.state.replace(" ", "-")}`;
      row.dataset.state = e.state;
      row.dataset.kind = e.kind;
      if (e.id) row.dataset.command = e.id;
      setText(row.children[1], STATE_ICON[e.state] ?? "?");
      setText(row.children[2].children[0], e.summary);
      const reason = e.state === "accepted" ? (e.reason || "") : e.reason;
      setText(row.children[2].children[1], reason || "");
      row.children[2].children[1].hidden = !reason;
      // Keep DOM order = newest first, moving only what is out of place.
      const want = prev ? prev.nextSibling : this.root.firstChild;
      if (want !== row) this.root.insertBefore(row, want);
      prev = row;
    }
    const refused = c.log.filter((e) => e.state === "rejected").length;
    setText(this.summary, `${c.log.length} sent · ${c.pendingCount()} waiting · ${refused} refused`);
  }
}

/** Toasts: short notices at the top right; click to act, they go by themselves. */
export class Toasts {
  constructor() {
    this.root = document.getElementById("toasts");
  }

  /** Shows {title, text, cls, onClick, ms}. */
  show({ title, text = "", cls = "", onClick = null, ms = 6000 }) {
    const el = h("div", { class: `toast ${cls}`, role: "status" }, h("b", {}, title), text);
    el.addEventListener("click", () => {
      if (onClick) onClick();
      el.remove();
    });
    this.root.prepend(el);
    while (this.root.children.length > 5) this.root.lastChild.remove();
    setTimeout(() => el.remove(), ms);
  }
}
