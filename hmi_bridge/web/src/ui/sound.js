// The new-alert sound, synthesised with WebAudio (no asset): one tone for info,
// two for a warning, three rising ones for a critical alert. Browsers allow
// audio only after a user gesture, so the context is created on the first one.

export class AlertSound {
  constructor() {
    this.ctx = null;
    this.muted = localStorage.getItem("usar.muted") === "1";
    this.played = 0;
    const unlock = () => {
      if (!this.ctx) {
        try {
          this.ctx = new AudioContext();
        } catch {
          this.ctx = null;
        }
      }
      if (this.ctx && this.ctx.state === "suspended") this.ctx.resume();
    };
    window.addEventListener("pointerdown", unlock, { capture: true });
    window.addEventListener("keydown", unlock, { capture: true });
  }

  setMuted(m) {
    this.muted = m;
    localStorage.setItem("usar.muted", m ? "1" : "0");
  }

  /** Plays the cue for an alert of `severity` (0 info, 1 warning, 2 critical). */
  play(severity) {
    this.played++;
    if (this.muted || !this.ctx || this.ctx.state !== "running") return;
    const tones = severity >= 2 ? [880, 1175, 1568] : severity === 1 ? [740, 740] : [660];
    const t0 = this.ctx.currentTime + 0.01;
    tones.forEach((f, i) => {
      const osc = this.ctx.createOscillator();
      const gain = this.ctx.createGain();
      osc.type = "sine";
      osc.frequency.value = f;
      const t = t0 + i * 0.16;
      gain.gain.setValueAtTime(0.0001, t);
      gain.gain.exponentialRampToValueAtTime(0.25, t + 0.02);
      gain.gain.exponentialRampToValueAtTime(0.0001, t + 0.14);
      osc.connect(gain).connect(this.ctx.destination);
      osc.start(t);
      osc.stop(t + 0.15);
    });
  }
}
