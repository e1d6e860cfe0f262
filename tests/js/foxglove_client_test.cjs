// Done-when of the HMI bridge issue: the real @foxglove/ws-protocol client
// connects, lists channels, subscribes to a robot's status and decodes it with
// @foxglove/omgidl-serialization, then publishes a waypoint via clientPublish
// and sees the robot reach it in the sim.
"use strict";
const assert = require("assert");
const t = require("./support.cjs");

async function main() {
  const common = ["--profile", "default", ...t.portOverrides()];
  t.start("fx_sim", "usar_sim", common);
  t.start("fx_controller", "usar_controller", [...common, "--robots", "robot_1"]);
  t.start("fx_bridge", "usar_bridge", common);
  const fx = await t.connect();
  assert.ok(fx.serverInfo.capabilities.includes("clientPublish"), "clientPublish capability");
  for (const topic of ["rt/usar/status", "rt/usar/sensors", "rt/usar/alerts", "rt/usar/fleet", "rt/usar/operator/replies",
                       "/viz/scene", "/viz/tf", "/viz/robot_1/scan"])
    assert.ok(fx.channels.has(topic), `channel ${topic} is advertised`);
  assert.strictEqual(fx.channels.get("rt/usar/status").schemaEncoding, "omgidl");
  assert.strictEqual(fx.channels.get("rt/usar/status").schemaName, "usar_msgs::msg::dds_::RobotStatus_");
  assert.strictEqual(fx.channels.get("/viz/scene").schemaName, "foxglove.SceneUpdate");
  assert.strictEqual(fx.channels.get("rt/usar/launch/services").schemaName, "usar_msgs::msg::dds_::ServiceState_",
    "the launcher's service states reach the console");

  let status = null;
  t.subscribe(fx, "rt/usar/status", (m) => { if (m.robot_id === "robot_1") status = m; });
  const replies = new Map();
  t.subscribe(fx, "rt/usar/operator/replies", (r) => replies.set(r.command_id, r));
  await t.waitFor("a decoded status of robot_1", () => status, 20000);
  assert.ok(["explore", "approach"].includes(status.behaviour), `behaviour decodes (${status.behaviour})`);
  assert.strictEqual(status.behaviour, status.fsm_state, "the FSM picks the active behaviour");
  assert.ok(Number.isFinite(status.pose.x) && Number.isFinite(status.pose.y), "pose decodes");

  // The pass-through channels (kept as received, decoded only for a subscribed client): a robot's
  // sensor frame and sim state as CDR, and its laser scan decoded into a foxglove.LaserScan.
  let frame = null, simState = null, scan = null;
  t.subscribe(fx, "rt/usar/sensors", (m) => { if (m.robot_id === "robot_1") frame = m; });
  t.subscribe(fx, "rt/usar/sim_robot_state", (m) => { if (m.robot_id === "robot_1") simState = m; });
  t.subscribe(fx, "/viz/robot_1/scan", (m) => { scan = m; });
  await t.waitFor("a sensor frame, a sim state and a scan of robot_1", () => frame && simState && scan, 20000);
  assert.ok(frame.laser.ranges.length > 0, "the frame's laser decodes");
  assert.strictEqual(scan.ranges.length, frame.laser.ranges.length, "the scan has the frame's beams");

  // Teleoperated: the robot moves only because of the operator's waypoint.
  const mode = t.publisher(fx, "rt/usar/operator/mode", "usar_msgs::msg::dds_::ModeCommand_");
  mode({ command_id: "fx-mode-1", operator_id: "fx-test", robot_id: "robot_1", action: "MODE_ACTION_SET_MODE",
         mode: "MODE_TELEOPERATED" });
  const modeReply = await t.waitFor("the mode reply", () => replies.get("fx-mode-1"), 10000);
  assert.strictEqual(modeReply.status, 0, `mode accepted (${modeReply.reason})`);
  await t.waitFor("robot_1 in teleoperated mode", () => status.mode === 1, 10000);

  // A waypoint 0.7 m from the robot towards the arena's centre (the generator keeps
  // 1.4 m around every start free of obstacle centres).
  const p = status.pose;
  const dx = 10 - p.x, dy = 10 - p.y, n = Math.hypot(dx, dy);
  const goal = { x: p.x + 0.7 * dx / n, y: p.y + 0.7 * dy / n };
  const waypoints = t.publisher(fx, "rt/usar/operator/waypoints", "usar_msgs::msg::dds_::WaypointCommand_");
  waypoints({ command_id: "fx-wp-1", operator_id: "fx-test", robot_id: "robot_1", action: "WAYPOINT_ADD", points: [goal] });
  const wpReply = await t.waitFor("the waypoint reply", () => replies.get("fx-wp-1"), 10000);
  assert.strictEqual(wpReply.status, 0, `waypoint accepted (${wpReply.reason})`);
  await t.waitFor("robot_1 within 12 cm of the waypoint", () =>
    Math.hypot(status.pose.x - goal.x, status.pose.y - goal.y) <= 0.12 && status.waypoints.length === 0, 60000);

  // A bad command through the same path is refused with a reason, and nothing moves.
  waypoints({ command_id: "fx-wp-2", operator_id: "fx-test", robot_id: "robot_9", action: "WAYPOINT_ADD", points: [goal] });
  const bad = await t.waitFor("the bad waypoint reply", () => replies.get("fx-wp-2"), 10000);
  assert.strictEqual(bad.status, 1);
  assert.match(bad.reason, /unknown robot 'robot_9'/);
  console.log("foxglove client test passed");
}

main()
  .then(async () => { await t.stopAll(); process.exit(0); })
  .catch(async (e) => { console.error(e); t.dumpLogs(); await t.stopAll(); process.exit(1); });
