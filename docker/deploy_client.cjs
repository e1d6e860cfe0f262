// The operator's side of `./usar deploy-test`: a real @foxglove/ws-protocol client on the host,
// against the bridge container's published Foxglove port, with an operator token.
//
//   node docker/deploy_client.cjs fleet URL TOKEN ROBOTS TIMEOUT_S
//       sees the whole fleet (a decoded status of every robot in ROBOTS, comma separated) and
//       sends robot 1 a waypoint that the controller answers ACCEPTED
//   node docker/deploy_client.cjs restart URL TOKEN ROBOT TIMEOUT_S PID
//       with ROBOT's status flowing, freezes its controller (SIGSTOP to PID, its process seen from
//       the host), waits for the intervention service's controller_offline alert about ROBOT (its
//       liveliness lapsed: seen by the system), then kills it (SIGKILL, as a crash) and waits for
//       a status of ROBOT received after that (the restart policy brought the container back).
//       Frozen first because a restart can be faster than the 1-s liveliness lease (0.46 s
//       measured here): a bare kill then leaves no outage for liveliness to see, by design.
//
// Exits 0 when every step held, 1 otherwise, naming the step. NODE_PATH: the build tree's
// js/node_modules, as for the other JS tests.
"use strict";
const { execFileSync } = require("child_process");
const t = require("../tests/js/support.cjs");

const fmt = (s) => `${s.robot_id} ${s.behaviour} at (${s.pose.x.toFixed(2)}, ${s.pose.y.toFixed(2)})`;

async function open(url, token, timeoutMs) {
  const fx = await t.connect(url, timeoutMs, { headers: { Authorization: `Bearer ${token}` } });
  for (const topic of ["rt/usar/status", "rt/usar/alerts", "rt/usar/operator/replies"])
    if (!fx.channels.has(topic)) throw new Error(`channel ${topic} not advertised`);
  return fx;
}

async function fleet(url, token, robots, timeoutMs) {
  const fx = await open(url, token, timeoutMs);
  const status = new Map();
  t.subscribe(fx, "rt/usar/status", (m) => status.set(m.robot_id, m));
  const replies = new Map();
  t.subscribe(fx, "rt/usar/operator/replies", (r) => replies.set(r.command_id, r));
  await t.waitFor(`a decoded status of each of ${robots.join(", ")}`, () => robots.every((r) => status.has(r)), timeoutMs);
  console.log(`fleet: ${robots.map((r) => fmt(status.get(r))).join("; ")}`);

  // A waypoint 0.5 m from the robot towards the arena's centre (free of obstacles: see
  // tests/js/foxglove_client_test.cjs).
  const p = status.get(robots[0]).pose;
  const dx = 10 - p.x, dy = 10 - p.y, n = Math.hypot(dx, dy) || 1;
  const goal = { x: p.x + 0.5 * dx / n, y: p.y + 0.5 * dy / n };
  const waypoints = t.publisher(fx, "rt/usar/operator/waypoints", "usar_msgs::msg::dds_::WaypointCommand_");
  // Sent again (with a new id) until one is answered: a client channel advertised just now
  // may not be matched on DDS yet.
  const ids = [];
  let reply = null;
  const end = Date.now() + timeoutMs;
  while (!reply && Date.now() < end) {
    const id = `deploy-wp-${process.pid}-${ids.length + 1}`;
    ids.push(id);
    waypoints({ command_id: id, operator_id: "", robot_id: robots[0], action: "WAYPOINT_ADD", points: [goal] });
    reply = await t.waitFor("the waypoint reply", () => ids.map((i) => replies.get(i)).find((r) => r), 5000)
      .catch(() => null);
  }
  if (!reply) throw new Error(`no reply to ${ids.length} waypoint commands within ${timeoutMs} ms`);
  if (reply.status !== 0) throw new Error(`waypoint ${reply.command_id} rejected: ${reply.reason}`);
  console.log(`waypoint ${reply.command_id} for ${robots[0]} answered ACCEPTED (operator '${reply.operator_id}')`);
}

async function restart(url, token, robot, timeoutMs, pid) {
  const fx = await open(url, token, timeoutMs);
  let frozen = false, killed = false, offline = null, back = null, last = null;
  t.subscribe(fx, "rt/usar/status", (m) => {
    if (m.robot_id !== robot) return;
    last = m;
    if (killed && !back) back = m;
  });
  t.subscribe(fx, "rt/usar/alerts", (a) => {
    if (frozen && !offline && a.robot_id === robot && a.kind === "controller_offline") offline = a;
  });
  await t.waitFor(`a status of ${robot}`, () => last, timeoutMs);
  const t0 = Date.now();
  process.kill(pid, "SIGSTOP");
  frozen = true;
  console.log(`frozen: kill -STOP ${pid}`);
  try {
    await t.waitFor(`the controller_offline alert about ${robot}`, () => offline, timeoutMs);
  } finally {
    process.kill(pid, "SIGKILL");  // never leave it frozen: a frozen container is not restarted
  }
  killed = true;
  const t1 = Date.now();
  console.log(`alert after ${((t1 - t0) / 1000).toFixed(1)} s: ${offline.message}`);
  console.log(`killed: kill -KILL ${pid}`);
  await t.waitFor(`a status of ${robot} after the kill`, () => back, timeoutMs);
  console.log(`back after ${((Date.now() - t1) / 1000).toFixed(1)} s: ${fmt(back)}`);
}

async function main() {
  const [mode, url, token, robots, timeoutS, ...rest] = process.argv.slice(2);
  const timeoutMs = 1000 * Number(timeoutS || 60);
  if (mode === "fleet" && robots) return fleet(url, token, robots.split(","), timeoutMs);
  if (mode === "restart" && robots && rest.length === 1) return restart(url, token, robots, timeoutMs, Number(rest[0]));
  throw new Error("usage: deploy_client.cjs fleet URL TOKEN ROBOTS TIMEOUT_S | restart URL TOKEN ROBOT TIMEOUT_S PID");
}

main()
  .then(() => process.exit(0))
  .catch((e) => { console.error(`deploy client: ${e.message || e}`); process.exit(1); });
