// The launcher's service states reach an operator's tool: usar_launch runs the default
// profile, robot_2's controller is killed (kill -9), and a Foxglove client of the bridge
// decodes "controller restarting (1st time, last exit: signal 9)" from rt/usar/launch/services.
"use strict";
const assert = require("assert");
const fs = require("fs");
const os = require("os");
const path = require("path");
const t = require("./support.cjs");

function pidOf(parts) {
  for (const d of fs.readdirSync("/proc")) {
    if (!/^\d+$/.test(d)) continue;
    let cmd = "";
    try { cmd = fs.readFileSync(`/proc/${d}/cmdline`, "utf8").split("\0").join(" "); } catch { continue; }
    if (parts.every((p) => cmd.includes(p))) return Number(d);
  }
  return -1;
}

async function main() {
  const state = fs.mkdtempSync(path.join(os.tmpdir(), "usar_services_"));
  t.start("svc_launch", "usar_launch", ["default", "--set", "launch.restart.initial_backoff_s=0.2", "--set",
    `controller.state_dir=${state}`, ...t.portOverrides()]);
  const fx = await t.connect(undefined, 40000);
  assert.strictEqual(fx.channels.get("rt/usar/launch/services").schemaName, "usar_msgs::msg::dds_::ServiceState_");
  const seen = [];
  t.subscribe(fx, "rt/usar/launch/services", (m) => seen.push(m));
  // Durable: the states published before this client subscribed arrive too.
  await t.waitFor("robot_2's state", () => seen.find((m) => m.service === "robot_2" && m.state === 0), 30000);
  const victim = pidOf(["usar_controller", "--robots robot_2", `dds.domain=${process.env.USAR_DOMAIN}`]);
  assert.ok(victim > 0, "robot_2's controller runs");
  process.kill(victim, "SIGKILL");
  const r = await t.waitFor("robot_2 restarting",
    () => seen.find((m) => m.service === "robot_2" && m.state === 1), 30000);
  assert.strictEqual(r.text, "controller restarting (1st time, last exit: signal 9)");
  assert.deepStrictEqual(r.robots, ["robot_2"]);
  assert.strictEqual(r.last_exit, "signal 9");
  await t.waitFor("robot_2 running again",
    () => seen.find((m) => m.service === "robot_2" && m.state === 0 && m.restarts === 1), 30000);
  await t.stopAll();
  fs.rmSync(state, { recursive: true, force: true });
}

main().then(() => process.exit(0), async (e) => {
  console.error(e);
  t.dumpLogs();
  await t.stopAll();
  process.exit(1);
});
