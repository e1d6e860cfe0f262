// The top bar: connection, sim clock, operator, this operator's interaction
// counts, sound, and the fleet-wide emergency stop (also: Space).

import { setClass, setText } from "./dom.js";

export class StatusBar {
  constructor({ store, commands, sound }) {
    this.store = store;
    this.commands = commands;
    this.sound = sound;
    this.conn = document.getElementById("conn");
    this.clock = document.getElementById("clock");
    this.interactions = document.getElementById("interactions");
    this.estop = document.getElementById("estop-all");
    this.muteButton = document.getElementById("mute");
    this.muteButton.addEventListener("click", () => this.toggleMute());
    setText(document.getElementById("operator"), `operator ${store.config.operatorId}`);
    this.showMute_();
  }

  toggleMute() {
    this.sound.setMuted(!this.sound.muted);
    this.showMute_();
  }

  showMute_() {
    setText(this.muteButton, this.sound.muted ? "sound off" : "sound on");
  }

  setConnection(state, detail) {
    setClass(this.conn, `pill ${state}`);
    setText(this.conn, state === "open" ? "connected" : state === "connecting" ? "connecting" : "disconnected");
    this.conn.title = detail || "";
  }

  render() {
    const s = this.store;
    const c = s.clock;
    if (c) {
      const t = s.simTime();
      const mm = Math.floor(t / 60);
      const ss = (t - mm * 60).toFixed(1).padStart(4, "0");
      setText(this.clock, `sim ${mm}:${ss} · ×${c.real_time_factor.toFixed(2)}${c.mode === 1 ? " lockstep" : ""}` +
        `${c.paused ? " · paused" : ""}`);
    }
    const mine = s.interactions.get(s.config.operatorId);
    setText(this.interactions, `interactions ${mine ? Number(mine.total) : 0}` +
      (mine && Number(mine.rejected) ? ` · ${Number(mine.rejected)} refused` : ""));
    let stopped = 0;
    for (const r of s.robots.values()) if (r.status && r.status.emergency_stop) stopped++;
    setClass(this.estop, stopped ? "estop engaged" : "estop");
    this.estop.title = stopped ? `${stopped} robot(s) emergency-stopped; Space stops every robot` :
      "emergency stop every robot (Space)";
  }
}
