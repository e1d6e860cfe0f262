// The console on a replay: a short run of the default system (sim, controllers, bridge) is
// recorded with `usar_record` (DDS samples and the bridge's /viz channels), then a fresh bridge
// alone on the bus is fed by `usar_replay`: a Foxglove client of that bridge sees the fleet
// (every robot, online) only once the replay runs (the control: before it, the fresh bridge
// knows no robot on the bus), and the recorded robot statuses come through it decoded.
"use strict";
const assert = require("assert");
const fs = require("fs");
const os = require("os");
const path = require("path");
const { spawn } = require("child_process");
const t = require("../../tests/js/support.cjs");

/** Bridge outputs: a replay that feeds a fresh bridge leaves them out (the bridge makes them again). */
const BRIDGE_OUTPUTS = [
  "rt/usar/fleet", "rt/usar/merged_map", "rt/usar/victim_registry", "rt/usar/victim_registry/progress",
  "rt/usar/interactions", "rt/usar/operator/replies", "rt/usar/intervention/commands", "rt/map",
  "rt/usar/robot/joystick", "rt/usar/robot/waypoints", "rt/usar/robot/behaviour", "rt/usar/robot/mode",
  "rt/usar/robot/estop",
].join(",");

function run(program, args) {
  return new Promise((resolve) => {
    const c = spawn(path.join(t.BUILD, "bin", program), args, { stdio: ["ignore", "pipe", "pipe"] });
    let out = "";
    c.stdout.on("data", (d) => (out += d));
    c.stderr.on("data", (d) => (out += d));
    c.on("close", (code) => resolve({ code, out }));
  });
}

function fleetOf(fx) {
  const seen = { robots: new Map(), messages: 0 };
  t.subscribe(fx, "rt/usar/fleet", (f) => {
    seen.messages++;
    for (const r of f.robots) seen.robots.set(r.robot_id, r);
  });
  return seen;
}

async function main() {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "usar_replay_console_"));
  const file = path.join(dir, "run.mcap");
  const common = ["--profile", "default", ...t.portOverrides()];

  // 1. Live: record the system for a while.
  const rec = t.start("rc_record", "usar_record", ["--out", file, ...common]);
  await t.waitFor("the recorder's readers", () => t.log(rec).includes("recording "), 30000);
  const sim = t.start("rc_sim", "usar_sim", common);
  const ctl = t.start("rc_controller", "usar_controller", common);
  const bridge = t.start("rc_bridge", "usar_bridge", common);
  const live = await t.connect();
  const liveFleet = fleetOf(live);
  await t.waitFor("the live fleet of 3 robots", () => liveFleet.robots.size === 3, 60000);
  const liveCount = liveFleet.messages;
  await t.waitFor("10 more fleet samples (5 s)", () => liveFleet.messages >= liveCount + 10, 60000);
  live.client.close();
  for (const c of [sim, ctl, bridge]) process.kill(-c.pid, "SIGTERM");
  await t.waitFor("the live system to stop", () => [sim, ctl, bridge].every((c) => c.exitCode !== null || c.signalCode !== null), 20000);
  process.kill(-rec.pid, "SIGTERM");
  await t.waitFor("the recording to be finished", () => rec.exitCode !== null, 30000);
  assert.strictEqual(rec.exitCode, 0, t.log(rec));

  const inspected = await run("usar_mcap_inspect", [file]);
  assert.strictEqual(inspected.code, 0, inspected.out);
  const summary = JSON.parse(inspected.out.slice(inspected.out.indexOf("{")));
  for (const topic of ["rt/usar/status", "rt/usar/sensors", "rt/usar/clock", "rt/usar/fleet"])
    assert.ok(summary.topics[topic] && summary.topics[topic].messages > 0, `${topic} recorded`);
  assert.ok(summary.topics["/viz/scene"] && summary.topics["/viz/scene"].messages > 0, "the bridge's /viz/scene recorded");
  assert.strictEqual(summary.topics["/viz/scene"].schema, "foxglove.SceneUpdate");
  console.log(`[ measured ] ${summary.messages} messages, ${summary.bytes} bytes, ${summary.sim_seconds} s sim`);

  // 2. Replay into a fresh bridge.
  const fresh = t.start("rc_fresh_bridge", "usar_bridge", common);
  const fx = await t.connect();
  const fleet = fleetOf(fx);
  let status = null;
  t.subscribe(fx, "rt/usar/status", (m) => (status = m));
  // Control: with nothing on the bus the fresh bridge's fleet names no robot as seen.
  await t.waitFor("the fresh bridge's first fleet sample", () => fleet.messages >= 2, 20000);
  const online = () => [...fleet.robots.values()].filter((r) => r.online).length;
  assert.strictEqual(online(), 0, "no robot is online before the replay");
  assert.strictEqual(status, null, "no status before the replay");

  const replay = t.start("rc_replay", "usar_replay", [file, "--rate", "1", "--exclude", BRIDGE_OUTPUTS,
                                                       "--wait-for", "rt/usar/status", ...common]);
  await t.waitFor("every robot online from the replay", () => online() === 3, 60000);
  assert.ok(status && status.robot_id.startsWith("robot_"), "recorded statuses come through the fresh bridge");
  await t.waitFor("the replay to end", () => replay.exitCode !== null, 120000);
  assert.strictEqual(replay.exitCode, 0, t.log(replay));
  fx.client.close();
  process.kill(-fresh.pid, "SIGTERM");
  fs.rmSync(dir, { recursive: true, force: true });
  console.log("replay console test passed");
}

main()
  .then(() => t.stopAll().then(() => process.exit(0)))
  .catch(async (e) => {
    console.error(e);
    t.dumpLogs();
    await t.stopAll();
    process.exit(1);
  });
