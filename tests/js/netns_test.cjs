// Deployment across hosts, on one machine: three Linux network namespaces
// joined by veth links on a bridge (all made here, local addresses only):
//   sim          in host A
//   controllers  in host B
//   intervention and hmi_bridge in host C, where a real Foxglove client watches.
// Run once with multicast discovery and once with a Fast DDS Discovery Server.
// The robots explore; then host B's link is cut for 5 s: every robot must
// safe-stop and alerts must be raised; after the link returns everything
// resumes without a restart. Needs root (ip netns); exits 77 (skipped) otherwise.
"use strict";
const assert = require("assert");
const { execFileSync, spawn } = require("child_process");
const fs = require("fs");
const path = require("path");
const t = require("./support.cjs");

if (process.getuid && process.getuid() !== 0) {
  console.log("SKIP: network namespaces need root");
  process.exit(77);
}
try {
  execFileSync("ip", ["netns", "list"], { stdio: "ignore" });
} catch {
  console.log("SKIP: `ip netns` is not available (apt-get install iproute2)");
  process.exit(77);
}

const id = process.pid % 10000;
const subnet = `10.231.${process.pid % 250}`;
const hosts = { sim: { ns: `usar${id}a`, ip: `${subnet}.1` }, ctl: { ns: `usar${id}b`, ip: `${subnet}.2` },
                ops: { ns: `usar${id}c`, ip: `${subnet}.3` } };
const bridge = `usbr${id}`;
const ip = (...args) => execFileSync("ip", args, { stdio: ["ignore", "pipe", "pipe"] }).toString();

function setup() {
  ip("link", "add", bridge, "type", "bridge");
  ip("link", "set", bridge, "up");
  for (const [name, h] of Object.entries(hosts)) {
    const outer = `uv${id}${name[0]}o`, inner = `uv${id}${name[0]}i`;
    h.link = outer;
    ip("netns", "add", h.ns);
    ip("link", "add", outer, "type", "veth", "peer", "name", inner);
    ip("link", "set", inner, "netns", h.ns);
    ip("link", "set", outer, "master", bridge);
    ip("link", "set", outer, "up");
    ip("-n", h.ns, "link", "set", "lo", "up");
    ip("-n", h.ns, "addr", "add", `${h.ip}/24`, "dev", inner);
    ip("-n", h.ns, "link", "set", inner, "up");
    ip("-n", h.ns, "route", "add", "224.0.0.0/4", "dev", inner);
  }
}

function teardown() {
  for (const h of Object.values(hosts)) {
    try { ip("netns", "del", h.ns); } catch {}
  }
  try { ip("link", "del", bridge); } catch {}
}

const logs = [];
function startIn(host, name, program, args) {
  const logPath = path.join(t.BUILD, "tests", "logs", `${name}.${process.pid}.log`);
  fs.mkdirSync(path.dirname(logPath), { recursive: true });
  const out = fs.openSync(logPath, "w");
  const exe = program.startsWith("/") ? program : path.join(t.BUILD, "bin", program);
  const child = spawn("ip", ["netns", "exec", host.ns, exe, ...args], {
    stdio: ["ignore", out, out], env: { ...process.env, USAR_DOMAIN: String(t.DOMAIN) }, detached: true });
  logs.push({ name, logPath, child });
  return child;
}

const exited = (c) => c.exitCode !== null || c.signalCode !== null;

async function stopProcesses() {
  for (const l of [...logs].reverse()) { try { process.kill(-l.child.pid, "SIGTERM"); } catch {} }
  const end = Date.now() + 8000;
  while (Date.now() < end && !logs.every((l) => exited(l.child))) await t.sleep(100);
  for (const l of logs) if (!exited(l.child)) { try { process.kill(-l.child.pid, "SIGKILL"); } catch {} }
  while (!logs.every((l) => exited(l.child))) await t.sleep(50);  // ports and sockets are free again
  logs.length = 0;
}

function dump() {
  for (const l of logs) {
    try { console.error(`----- ${l.name} -----\n${fs.readFileSync(l.logPath, "utf8").slice(-4000)}`); } catch {}
  }
}

// The Foxglove client must live in host C: run it there as a child and read its reports.
function watchFromOps(durationMs) {
  const script = path.join(__dirname, "netns_watch.cjs");
  return spawn("ip", ["netns", "exec", hosts.ops.ns, process.execPath, script, String(t.WS_PORT), String(durationMs)], {
    stdio: ["ignore", "pipe", "inherit"], env: process.env });
}

async function scenario(discovery) {
  const common = ["--profile", "default", ...t.portOverrides(), "--set", "hmi.foxglove.host=127.0.0.1",
                  "--set", "sim.command_timeout_s=0.5"];
  // No interface whitelist: each namespace has one interface besides lo. (A Discovery
  // Server client whitelisted to the very address its server listens on, in the same
  // namespace, never matched anyone in Fast DDS 2.9.1: see docs/deployment.md.)
  const dds = (h) => (discovery === "server"
                        ? ["--set", "dds.discovery.mode=server", "--set", `dds.discovery.servers=["${hosts.ops.ip}:11811"]`]
                        : []);
  if (discovery === "server")
    startIn(hosts.ops, "netns_discovery", "/usr/bin/fastdds", ["discovery", "-i", "0", "-l", hosts.ops.ip, "-p", "11811"]);
  startIn(hosts.sim, `netns_${discovery}_sim`, "usar_sim", [...common, ...dds(hosts.sim)]);
  startIn(hosts.ctl, `netns_${discovery}_controllers`, "usar_controller",
          [...common, ...dds(hosts.ctl), "--robots", "robot_1,robot_2,robot_3"]);
  startIn(hosts.ops, `netns_${discovery}_intervention`, "usar_intervention",
          [...common, ...dds(hosts.ops), "--set", `intervention.journal_path=${t.BUILD}/tests/logs/netns_${process.pid}.journal`]);
  startIn(hosts.ops, `netns_${discovery}_bridge`, "usar_bridge", [...common, ...dds(hosts.ops)]);

  const watcher = watchFromOps(90000);
  const events = [];
  let buffer = "";
  watcher.stdout.on("data", (d) => {
    buffer += d.toString();
    let i;
    while ((i = buffer.indexOf("\n")) >= 0) {
      const line = buffer.slice(0, i);
      buffer = buffer.slice(i + 1);
      try { events.push(JSON.parse(line)); } catch {}
    }
  });
  const latest = () => events.filter((e) => e.type === "snapshot").slice(-1)[0];
  const moving = (s) => s && ["robot_1", "robot_2", "robot_3"].every((r) => s.moved[r] > 0.05);

  await t.waitFor(`[${discovery}] every robot exploring, seen from host C`, () => moving(latest()), 60000);
  // Cut host B (the controllers) off for 5 s.
  ip("link", "set", hosts.ctl.link, "down");
  const cutAt = Date.now();
  await t.waitFor(`[${discovery}] every robot safe-stopped while its controller is unreachable`, () => {
    const s = latest();
    return s && s.at > cutAt && ["robot_1", "robot_2", "robot_3"].every((r) => s.safe_stopped[r]);
  }, 15000);
  await t.waitFor(`[${discovery}] alerts raised for the lost controllers`, () => {
    const s = latest();
    return s && ["robot_1", "robot_2", "robot_3"].every((r) => (s.open_alerts[r] || []).length > 0);
  }, 15000);
  const downFor = Date.now() - cutAt;
  if (downFor < 5000) await t.sleep(5000 - downFor);
  ip("link", "set", hosts.ctl.link, "up");
  const upAt = Date.now();
  // Everything resumes without a restart: robots move again and stop being safe-stopped.
  await t.waitFor(`[${discovery}] robots driving again after the link returned`, () => {
    const s = latest();
    return s && s.at > upAt + 1000 && ["robot_1", "robot_2", "robot_3"].every((r) => !s.safe_stopped[r] && s.recent_motion[r] > 0.02);
  }, 45000);
  for (const l of logs) assert.ok(!exited(l.child), `${l.name} kept running`);
  watcher.kill("SIGTERM");
  await stopProcesses();
}

async function main() {
  teardown();
  setup();
  await scenario("multicast");
  await scenario("server");
  console.log("netns deployment test passed (multicast and Discovery Server)");
}

main()
  .then(() => { teardown(); process.exit(0); })
  .catch(async (e) => { console.error(e); dump(); await stopProcesses(); teardown(); process.exit(1); });
