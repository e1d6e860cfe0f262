// One requestAnimationFrame loop for the whole console: each panel registers a
// render task with a minimum interval (the map at ~30 Hz, DOM lists at ~5 Hz),
// so bursts of messages never cause more than one render per panel per frame.
// It also measures what every frame costs (frame time = the work done in
// one animation frame), for the 100-robot measurement.

const RING = 1200;

export class Scheduler {
  constructor() {
    this.tasks = [];
    this.work = new Float64Array(RING);  // ms of work per frame that did any
    this.intervals = new Float64Array(RING);  // ms between consecutive animation frames
    this.frames = 0;
    this.count = 0;
    this.last = 0;
    this.errors = 0;
    this.running = false;
  }

  /** Runs fn(nowMs) from the animation frame at most every `minIntervalMs`. */
  every(name, minIntervalMs, fn) {
    this.tasks.push({ name, minIntervalMs, fn, lastRun: -Infinity, totalMs: 0, runs: 0 });
  }

  start() {
    if (this.running) return;
    this.running = true;
    const frame = (now) => {
      if (!this.running) return;
      if (this.last) {
        this.intervals[this.frames % RING] = now - this.last;
        this.frames++;
      }
      this.last = now;
      const t0 = performance.now();
      let ran = false;
      for (const t of this.tasks) {
        if (now - t.lastRun < t.minIntervalMs - 1) continue;
        t.lastRun = now;
        const s = performance.now();
        try {
          t.fn(now);
        } catch (e) {
          this.errors++;
          if (this.errors < 20) console.error(`render task ${t.name} failed`, e);
        }
        t.totalMs += performance.now() - s;
        t.runs++;
        ran = true;
      }
      if (ran) {
        this.work[this.count % RING] = performance.now() - t0;
        this.count++;
      }
      requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
  }

  stop() {
    this.running = false;
  }

  /** Forgets the samples so far (start of a measurement window). */
  resetStats() {
    this.frames = 0;
    this.count = 0;
    for (const t of this.tasks) {
      t.totalMs = 0;
      t.runs = 0;
    }
  }

  /** Percentiles of frame work and of the interval between frames, in ms. */
  stats() {
    const pick = (arr, n) => {
      const a = Array.from(arr.subarray(0, Math.min(n, RING))).sort((x, y) => x - y);
      const q = (p) => (a.length ? a[Math.min(a.length - 1, Math.floor(p * a.length))] : 0);
      return { n: a.length, p50: q(0.5), p95: q(0.95), p99: q(0.99), max: a.length ? a[a.length - 1] : 0 };
    };
    return {
      work: pick(this.work, this.count),
      interval: pick(this.intervals, this.frames),
      errors: this.errors,
      tasks: Object.fromEntries(this.tasks.map((t) => [t.name, { runs: t.runs, meanMs: t.runs ? t.totalMs / t.runs : 0 }])),
    };
  }
}
