// Workload and progress over sim time: this operator's interactions (the
// thesis's workload measure, 5.5) from rt/usar/interactions, and the area the
// operator-visible merged map has shown (never ground truth), with uPlot.

import uPlot from "uplot";
import { setText } from "./dom.js";

// uPlot's height is the plot's; its title and legend are extra rows.
const CHROME_PX = 46;
const size = (el) => ({ width: Math.max(120, el.clientWidth), height: Math.max(60, el.clientHeight - CHROME_PX) });

function chart(el, title, series, yLabel) {
  const opts = {
    title,
    ...size(el),
    legend: { show: true, live: false },
    cursor: { show: false },
    scales: { x: { time: false }, y: { range: (_, _min, max) => [0, max > 0 ? max * 1.15 : 1] } },
    axes: [
      { stroke: "#8b98a5", grid: { stroke: "#2c3a46" }, ticks: { stroke: "#2c3a46" }, size: 28,
        values: (_, ticks) => ticks.map((t) => (t >= 120 ? `${(t / 60).toFixed(0)}m` : `${t.toFixed(0)}s`)) },
      { stroke: "#8b98a5", grid: { stroke: "#2c3a46" }, ticks: { stroke: "#2c3a46" }, size: 44, label: yLabel, labelSize: 14 },
    ],
    series: [{}, ...series.map((s) => ({ label: s.label, stroke: s.colour, width: 1.6, points: { show: false } }))],
  };
  const u = new uPlot(opts, [[], ...series.map(() => [])], el);
  new ResizeObserver(() => u.setSize(size(el))).observe(el);
  return u;
}

export class ChartsPanel {
  constructor({ store }) {
    this.store = store;
    this.counts = document.getElementById("counts");
    this.summary = document.getElementById("counts-summary");
    this.interactions = chart(document.getElementById("chart-interactions"), "Your interactions",
      [{ label: "accepted", colour: "#4ea1ff" }, { label: "refused", colour: "#f85149" }], "count");
    this.mapped = chart(document.getElementById("chart-map"), "Mapped area (merged map)",
      [{ label: "ever shown", colour: "#3fb950" }, { label: "shown now", colour: "#e3a008" }], "m²");
    this.seen = -1;
    this.seenCounts = -1;
  }

  render() {
    const s = this.store;
    if (s.series.version !== this.seen) {
      this.seen = s.series.version;
      const [x, total, refused, ever, now] = s.series.data();
      this.interactions.setData([x, total, refused]);
      this.mapped.setData([x, ever, now]);
    }
    if (s.v.interactions !== this.seenCounts) {
      this.seenCounts = s.v.interactions;
      const mine = s.interactions.get(s.config.operatorId);
      let fleetTotal = 0;
      for (const c of s.interactions.values()) fleetTotal += Number(c.total);
      if (!mine) {
        setText(this.counts, "no interactions yet");
      } else {
        const byKind = new Map();
        for (const c of mine.counts) byKind.set(c.kind, (byKind.get(c.kind) || 0) + Number(c.count));
        setText(this.counts, [...byKind].sort((a, b) => b[1] - a[1]).map(([k, n]) => `${k} ${n}`).join(" · "));
      }
      setText(this.summary, `you: ${mine ? Number(mine.total) : 0} accepted, ${mine ? Number(mine.rejected) : 0} refused` +
        ` · all operators: ${fleetTotal}`);
    }
  }
}
