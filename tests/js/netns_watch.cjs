// Runs inside the operator's namespace: connects to the bridge there with a
// real Foxglove client and prints, once a second, a JSON snapshot of what an
// operator sees: how far each robot moved since the start and in the last 2 s,
// whether the sim safe-stopped it, and its open alerts.
"use strict";
const t = require("./support.cjs");

process.stdout.on("error", () => process.exit(0));  // the orchestrator stopped listening

async function main() {
  const port = Number(process.argv[2]);
  const durationMs = Number(process.argv[3]);
  const fx = await t.connect(`ws://127.0.0.1:${port}`, 60000);
  const first = {}, history = {}, safe = {}, alerts = new Map();
  t.subscribe(fx, "rt/usar/status", (s) => {
    const p = { x: s.pose.x, y: s.pose.y, at: Date.now() };
    if (!first[s.robot_id]) first[s.robot_id] = p;
    (history[s.robot_id] = history[s.robot_id] || []).push(p);
    if (history[s.robot_id].length > 200) history[s.robot_id].shift();
  });
  t.subscribe(fx, "rt/usar/sim_robot_state", (s) => { safe[s.robot_id] = s.safe_stopped; });
  t.subscribe(fx, "rt/usar/alerts", (a) => alerts.set(String(a.alert_id), a));
  const end = Date.now() + durationMs;
  while (Date.now() < end) {
    await t.sleep(1000);
    const now = Date.now();
    const snap = { type: "snapshot", at: now, moved: {}, recent_motion: {}, safe_stopped: {}, open_alerts: {} };
    for (const [r, h] of Object.entries(history)) {
      const last = h[h.length - 1];
      snap.moved[r] = Math.hypot(last.x - first[r].x, last.y - first[r].y);
      const old = h.find((p) => p.at >= now - 2000) || last;
      snap.recent_motion[r] = Math.hypot(last.x - old.x, last.y - old.y);
      snap.safe_stopped[r] = !!safe[r];
    }
    for (const a of alerts.values())
      if (a.state !== 2) (snap.open_alerts[a.robot_id] = snap.open_alerts[a.robot_id] || []).push(a.kind);
    process.stdout.write(JSON.stringify(snap) + "\n");
  }
  process.exit(0);
}
main().catch((e) => { console.error(e); process.exit(1); });
