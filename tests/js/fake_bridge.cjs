// A scripted stand-in for the HMI bridge, for console tests that need exact,
// repeatable inputs (100 robots, a big map, an alert at a chosen moment, a
// refusal with a chosen reason): it serves the built console and
// /api/config.json over HTTP, speaks the Foxglove WebSocket protocol at /ws
// with @foxglove/ws-protocol's own server, advertises the bridge's channels
// with the same omgidl schema (our IDL bundle) and CDR encoding, and records
// every command the console publishes. Tests against the real system use the
// real bridge (console_e2e_test.cjs).
"use strict";
const fs = require("fs");
const http = require("http");
const path = require("path");
const { WebSocketServer } = require("ws");
const { FoxgloveServer } = require("@foxglove/ws-protocol");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageWriter, MessageReader } = require("@foxglove/omgidl-serialization");

const BUILD = process.env.USAR_BUILD_DIR;
const T = "usar_msgs::msg::dds_::";

// topic -> [type, durable key field or null]
const CHANNELS = {
  "rt/usar/clock": ["SimClock_", null],
  "rt/usar/world": ["WorldInfo_", "name"],
  "rt/usar/status": ["RobotStatus_", null],
  "rt/usar/sensors": ["SensorFrame_", null],
  "rt/usar/sim_robot_state": ["SimRobotState_", null],
  "rt/usar/alerts": ["Alert_", "alert_id"],
  "rt/usar/attention": ["AttentionState_", "robot_id"],
  "rt/usar/behaviours": ["BehaviourSet_", "robot_id"],
  "rt/usar/victim_candidates": ["VictimCandidates_", null],
  "rt/usar/victim_registry": ["VictimRecord_", "victim_id"],
  "rt/usar/fleet": ["FleetState_", "tick"],
  "rt/usar/interactions": ["InteractionCounts_", "operator_id"],
  "rt/usar/operator/replies": ["CommandReply_", null],
  "rt/usar/map_updates": ["MapUpdate_", null],
  "rt/usar/merged_map": ["MapUpdate_", null],
  "rt/usar/searched_area": ["MapUpdate_", null],
};

/** The IDL bundle the real bridge advertises, read from the generated source. */
function idlBundle() {
  const cpp = fs.readFileSync(path.join(BUILD, "generated", "usar_idl_bundle.cpp"), "utf8");
  const start = cpp.indexOf('R"usaridl(') + 'R"usaridl('.length;
  return cpp.slice(start, cpp.indexOf(')usaridl"', start));
}

const MIME = { ".html": "text/html", ".js": "text/javascript", ".css": "text/css", ".map": "application/json" };

class FakeBridge {
  constructor({ config }) {
    this.config = config;
    this.schema = idlBundle();
    this.definitions = parseIDL(this.schema);
    this.writers = new Map();
    this.readers = new Map();
    this.server = new FoxgloveServer({ name: "fake usar bridge", capabilities: ["clientPublish", "time"],
      supportedEncodings: ["json"] });
    this.ids = new Map();  // topic -> channel id
    this.durable = new Map();  // channel id -> Map(key -> payload)
    this.commands = [];  // {topic, msg, at}
    this.replyWith = () => ({ status: 0, reason: "", detail: "" });  // per command, or null: no reply
    this.clients = 0;
    for (const [topic, [type]] of Object.entries(CHANNELS)) {
      const id = this.server.addChannel({ topic, encoding: "cdr", schemaName: T + type, schema: this.schema,
        schemaEncoding: "omgidl" });
      this.ids.set(topic, id);
    }
    this.server.on("subscribe", (chanId) => {
      const cache = this.durable.get(chanId);
      if (cache) for (const payload of cache.values()) this.server.sendMessage(chanId, this.now(), payload);
    });
    this.server.on("message", ({ channel, data }) => this.onCommand_(channel, data));
    this.server.on("error", () => {});
  }

  now() {
    return BigInt(Date.now()) * 1000000n;
  }

  writer(type) {
    if (!this.writers.has(type)) this.writers.set(type, new MessageWriter(T + type, this.definitions, { kind: 0x01 }));
    return this.writers.get(type);
  }

  /** Decodes CDR bytes as `type` (to check what we send). */
  decode(type, bytes) {
    if (!this.readers.has(type)) this.readers.set(type, new MessageReader(T + type, this.definitions));
    return this.readers.get(type).readMessage(bytes);
  }

  /** Publishes `msg` on `topic` (CDR); durable topics also remember it for late subscribers. */
  publish(topic, msg) {
    const [type, key] = CHANNELS[topic];
    const payload = this.writer(type).writeMessage(msg);
    const id = this.ids.get(topic);
    if (key) {
      if (!this.durable.has(id)) this.durable.set(id, new Map());
      this.durable.get(id).set(topic === "rt/usar/fleet" ? "fleet" : String(msg[key]), payload);
    }
    this.server.sendMessage(id, this.now(), payload);
    return payload;
  }

  onCommand_(channel, data) {
    let msg;
    try {
      msg = JSON.parse(Buffer.from(data.buffer, data.byteOffset, data.byteLength).toString("utf8"));
    } catch (e) {
      msg = { unparsable: String(e) };
    }
    const cmd = { topic: channel.topic, msg, at: Date.now() };
    this.commands.push(cmd);
    const r = this.replyWith(cmd);
    if (r && msg.command_id) {
      this.publish("rt/usar/operator/replies", { command_id: msg.command_id, operator_id: msg.operator_id,
        command_kind: channel.topic.split("/").pop(), robot_id: msg.robot_id || "", status: r.status,
        reason: r.reason || "", detail: r.detail || "", stamp: { sec_: 0, nanosec_: 0 } });
    }
  }

  /** Commands received on `topic` (suffix after rt/usar/operator/) matching pred. */
  received(kind, pred = () => true) {
    return this.commands.filter((c) => c.topic === `rt/usar/operator/${kind}` && pred(c.msg));
  }

  async waitForCommand(kind, pred, timeoutMs, what) {
    const end = Date.now() + timeoutMs;
    for (;;) {
      const hit = this.received(kind, pred);
      if (hit.length) return hit[hit.length - 1].msg;
      if (Date.now() > end) {
        const seen = this.commands.slice(-8).map((c) => `${c.topic} ${JSON.stringify(c.msg)}`).join("\n  ");
        throw new Error(`timed out after ${timeoutMs} ms waiting for ${what || kind}; last commands:\n  ${seen}`);
      }
      await new Promise((r) => setTimeout(r, 50));
    }
  }

  /** Serves HTTP and the WebSocket on 127.0.0.1:port (0 = any free port); resolves to the port. */
  start(port = 0) {
    const root = path.join(BUILD, "web");
    this.http = http.createServer((req, res) => {
      const url = new URL(req.url, "http://x");
      if (url.pathname === "/api/config.json") {
        res.writeHead(200, { "content-type": "application/json" });
        res.end(JSON.stringify(this.config));
        return;
      }
      const p = path.normalize(path.join(root, url.pathname === "/" ? "index.html" : url.pathname));
      if (!p.startsWith(root) || !fs.existsSync(p) || fs.statSync(p).isDirectory()) {
        res.writeHead(404);
        res.end("not found");
        return;
      }
      res.writeHead(200, { "content-type": MIME[path.extname(p)] || "application/octet-stream" });
      fs.createReadStream(p).pipe(res);
    });
    this.wss = new WebSocketServer({ noServer: true, handleProtocols: (protocols) => this.server.handleProtocols(protocols) });
    this.http.on("upgrade", (req, socket, head) => {
      if (new URL(req.url, "http://x").pathname !== "/ws") {
        socket.destroy();
        return;
      }
      this.wss.handleUpgrade(req, socket, head, (ws) => {
        this.clients++;
        this.server.handleConnection(ws, `client-${this.clients}`);
      });
    });
    return new Promise((resolve) => this.http.listen(port, "127.0.0.1", () => resolve(this.http.address().port)));
  }

  async stop() {
    for (const c of this.wss ? this.wss.clients : []) c.terminate();
    await new Promise((r) => (this.http ? this.http.close(() => r()) : r()));
  }
}

// ------------------------------------------------------------------ sample builders
const time = (s) => ({ sec_: Math.floor(s), nanosec_: Math.round((s - Math.floor(s)) * 1e9) });

function status(robotId, { tick = 1, x = 1, y = 1, theta = 0, mode = 2, weight = 0.5, ...rest } = {}) {
  return {
    robot_id: robotId, tick: BigInt(tick), stamp: time(tick * 0.1), pose: { x, y, theta }, mode, autonomy_weight: weight,
    override_active: false, emergency_stop: false, behaviour: "explore", fsm_state: "explore",
    schemas: [
      { name: "noise", type: "noise", gain: 10, vector: { magnitude: 4, orientation: 0.5 } },
      { name: "move_ahead", type: "move_ahead", gain: 30, vector: { magnitude: 30, orientation: 0 } },
      { name: "avoid", type: "avoid_static_obstacles", gain: 2, vector: { magnitude: 12, orientation: -2.4 } },
    ],
    autonomy: { magnitude: 25, orientation: 0.1 }, joystick: { magnitude: 0, orientation: 0 },
    waypoint: { magnitude: 0, orientation: 0 }, blended: { magnitude: 20, orientation: 0.05 },
    linear: 0.3, angular: 0.1, evaluator: [], waypoints: [], waypoint_gain: 80, has_goal: false, goal: { x: 0, y: 0 },
    goal_kind: "", stop_reason: "", sensor_age: 0.05, operator_input_age: -1, tick_compute_us: 120, ...rest,
  };
}

function sensors(robotId, { tick = 1, x = 1, y = 1, theta = 0, blobs = [], ranges = null } = {}) {
  const n = 361;
  return {
    robot_id: robotId, tick: BigInt(tick), stamp: time(tick * 0.1),
    odom: { pose: { x, y, theta }, linear: 0.3, angular: 0 },
    laser: { angle_min: -Math.PI / 2, angle_increment: Math.PI / (n - 1), range_min: 0.05, range_max: 8,
      ranges: ranges || Float32Array.from({ length: n }, (_, i) => 2 + Math.sin(i / 20)) },
    blobs, fiducials: [],
  };
}

function world({ width = 20, height = 20, robots = [] } = {}) {
  return {
    name: "fake", run_id: "fake-run", width, height, tick_period: 0.1, identify_range: 3,
    robots: robots.map((r) => ({ robot_id: r.id, start: { x: r.x, y: r.y, theta: 0 }, size: 0.4, max_linear: 0.5,
      max_angular: 1.75, laser_fov: Math.PI, laser_beams: 361, laser_range: 8, camera_fov: Math.PI / 2,
      camera_range: 10, fiducial_range: 3 })),
  };
}

function clock(tick) {
  return { tick: BigInt(tick), stamp: time(tick * 0.1), mode: 0, tick_period: 0.1, speed: 1, real_time_factor: 1,
    lockstep_timeouts: 0n, paused: false, run_id: "fake-run" };
}

function behaviourSet(robotId, revision = 1, active = "explore") {
  const p = (name, def, min, max, unit, description = "") => ({ name, default_value: def, min, max, unit, description });
  return {
    robot_id: robotId, revision, active,
    behaviours: [
      { name: "explore", schemas: [
        { name: "noise", type: "noise", gain: 10, params: [{ name: "persistence", value: 100 }] },
        { name: "move_ahead", type: "move_ahead", gain: 30, params: [] },
        { name: "avoid", type: "avoid_static_obstacles", gain: 2, params: [{ name: "influence", value: 1.28 }] },
      ] },
      { name: "approach", schemas: [{ name: "goal", type: "move_to_goal", gain: 80, params: [] }] },
    ],
    schema_types: [
      { type: "noise", description: "random wander", params: [p("gain", 10, 0, 100, ""), p("persistence", 100, 1, 500, "cycles")] },
      { type: "move_ahead", description: "straight on", params: [p("gain", 30, 0, 100, "")] },
      { type: "avoid_static_obstacles", description: "away from laser returns",
        params: [p("gain", 2, 0, 10, ""), p("influence", 1.28, 0.2, 5, "m")] },
      { type: "move_to_goal", description: "towards the goal", params: [p("gain", 80, 0, 200, "")] },
    ],
  };
}

function alert(id, robotId, { severity = 1, state = 0, kind = "stuck", message = "robot is stuck", tick = 10 } = {}) {
  return {
    alert_id: BigInt(id), robot_id: robotId, recogniser: kind, kind, severity, state, message,
    evidence: [{ name: "displacement_m", value: 0 }], raised_tick: BigInt(tick), raised_at: time(tick * 0.1),
    acknowledged_at: time(0), acknowledged_by: "", resolved_at: time(0), resolved_by: "", escalations: 0,
  };
}

function attention(robotId, level = 0, message = "", { top = 0, severity = 0, open = 0 } = {}) {
  return { robot_id: robotId, level, message, top_alert_id: BigInt(top), top_severity: severity, open_alerts: open,
    stamp: time(0) };
}

function victim(id, x, y, label = 0) {
  return { victim_id: id, position: { x, y }, label, label_source: label ? "operator" : "", labelled_by: "",
    first_seen_by: "robot_1", first_seen: time(1), labelled_at: time(0), sightings: 3 };
}

/** A MapUpdate_ of the merged map: cells as [[ix, iy, value], ...]. */
function mapUpdate(seq, tick, cells, { snapshot = false, width = 1000, height = 1000, resolution = 0.02,
  source = "merged" } = {}) {
  return {
    source, tick: BigInt(tick), seq, full_snapshot: snapshot,
    info: { resolution, width, height, origin_x: 0, origin_y: 0 },
    cells: Uint32Array.from(cells.map(([ix, iy]) => iy * width + ix)),
    values: Int8Array.from(cells.map(([, , v]) => v)),
  };
}

module.exports = { FakeBridge, status, sensors, world, clock, behaviourSet, alert, attention, victim, mapUpdate, time };
