// The console's plain logic (hmi_bridge/web/src/core/), without a browser:
// command ids and reply matching, the occupancy map's incremental pixels and
// decay (also against the map rule's shared test vectors), the CDR key peek,
// geometry of the joystick, camera boxes and the view,
// alert ordering, virtual-list windows, paths and chart series.
"use strict";
const assert = require("assert");
const path = require("path");
const { pathToFileURL } = require("url");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageWriter } = require("@foxglove/omgidl-serialization");
const fs = require("fs");

const SRC = path.join(process.env.USAR_SOURCE_DIR, "hmi_bridge", "web", "src", "core");
const load = (m) => import(pathToFileURL(path.join(SRC, m)).href);

const tests = [];
const test = (name, fn) => tests.push({ name, fn });

test("every command gets a unique id and the operator id; a reply completes exactly its command", async () => {
  const { CommandCenter } = await load("commands.js");
  const sent = [];
  let now = 0;
  const c = new CommandCenter({ operatorId: "alice", send: (topic, m) => (sent.push({ topic, m }), null), now: () => now,
    idPrefix: "p" });
  const a = c.select("robot_1");
  const b = c.waypointAdd("robot_1", [{ x: 1, y: 2 }]);
  const w = c.weight("robot_2", 0.3);
  assert.deepStrictEqual(sent.map((s) => s.topic), ["rt/usar/operator/select", "rt/usar/operator/waypoints", "rt/usar/operator/mode"]);
  const ids = sent.map((s) => s.m.command_id);
  assert.strictEqual(new Set(ids).size, 3);
  for (const s of sent) assert.strictEqual(s.m.operator_id, "alice");
  assert.deepStrictEqual(sent[1].m.points, [{ x: 1, y: 2 }]);
  assert.strictEqual(sent[1].m.action, "WAYPOINT_ADD");
  assert.strictEqual(sent[2].m.action, "MODE_ACTION_SET_WEIGHT");
  assert.strictEqual(sent[2].m.autonomy_weight, 0.3);
  // Someone else's reply with our id is not ours.
  assert.strictEqual(c.onReply({ command_id: ids[1], operator_id: "bob", status: 0 }), false);
  assert.strictEqual(b.state, "pending");
  assert.strictEqual(c.onReply({ command_id: ids[1], operator_id: "alice", status: 1, reason: "outside the arena" }), true);
  assert.strictEqual(b.state, "rejected");
  assert.strictEqual(b.reason, "outside the arena");
  assert.strictEqual((await b.done).state, "rejected");
  // A second reply for the same command changes nothing.
  assert.strictEqual(c.onReply({ command_id: ids[1], operator_id: "alice", status: 0 }), false);
  assert.strictEqual(b.state, "rejected");
  c.onReply({ command_id: ids[0], operator_id: "alice", status: 0, reason: "", detail: "" });
  assert.strictEqual(a.state, "accepted");
  // No reply: flagged after the timeout, and a late reply still lands.
  now = 6000;
  c.expire();
  assert.strictEqual(w.state, "no reply");
  c.onReply({ command_id: ids[2], operator_id: "alice", status: 0 });
  assert.strictEqual(w.state, "accepted");
  assert.strictEqual(c.pendingCount(), 0);
});

test("a command that cannot be sent is refused at once with the reason", async () => {
  const { CommandCenter } = await load("commands.js");
  const c = new CommandCenter({ operatorId: "o", send: () => "not connected to the HMI bridge" });
  const e = c.estop("*", true);
  assert.strictEqual(e.state, "rejected");
  assert.match(e.reason, /not connected/);
  assert.strictEqual(c.pendingCount(), 0);
});

test("joystick messages of one deflection share one log entry; release closes it", async () => {
  const { CommandCenter } = await load("commands.js");
  const sent = [];
  const c = new CommandCenter({ operatorId: "o", send: (t, m) => (sent.push(m), null) });
  c.joystick("robot_1", 1, 0);
  c.joystick("robot_1", 0.8, 0.2);
  const e = c.joystick("robot_1", 0, 0, true);
  assert.strictEqual(c.log.length, 1);
  assert.strictEqual(e.sent, 3);
  assert.strictEqual(sent[2].released, true);
  for (const m of sent) c.onReply({ command_id: m.command_id, operator_id: "o", status: 0 });
  assert.strictEqual(e.state, "accepted");
  assert.strictEqual(e.accepted, 3);
  c.joystick("robot_1", 1, 0);
  assert.strictEqual(c.log.length, 2, "a new deflection is a new entry");
  c.onReply({ command_id: sent[3].command_id, operator_id: "o", status: 1, reason: "emergency stop engaged" });
  assert.strictEqual(c.log[1].state, "rejected");
  assert.match(c.log[1].reason, /emergency stop/);
});

test("enum fields are sent by IDL name", async () => {
  const { CommandCenter } = await load("commands.js");
  const { Mode, VictimLabel } = await load("enums.js");
  const sent = [];
  const c = new CommandCenter({ operatorId: "o", send: (t, m) => (sent.push(m), null) });
  c.mode("robot_1", Mode.TELEOPERATED);
  c.label(7, VictimLabel.NEGATIVE);
  c.alert(12n, "RESOLVE", "done");
  c.behaviour("robot_1", "SET_PARAM", { behaviour: "explore", schema: "noise", param: "gain", value: 5 });
  assert.strictEqual(sent[0].mode, "MODE_TELEOPERATED");
  assert.strictEqual(sent[1].label, "LABEL_NEGATIVE");
  assert.strictEqual(sent[1].victim_id, 7);
  assert.strictEqual(sent[2].alert_id, 12);
  assert.strictEqual(sent[2].action, "ALERT_RESOLVE");
  assert.strictEqual(sent[3].action, "BEHAVIOUR_SET_PARAM");
  assert.strictEqual(JSON.stringify(sent[3]).includes("undefined"), false);
});

function update(seq, tick, cells, snapshot = false, w = 600, h = 300) {
  return { source: "merged", tick: BigInt(tick), seq, full_snapshot: snapshot,
    info: { resolution: 0.02, width: w, height: h, origin_x: 0, origin_y: 0 },
    cells: Uint32Array.from(cells.map(([x, y]) => y * w + x)), values: Int8Array.from(cells.map((c) => c[2])) };
}

function pixel(map, ix, iy) {
  for (const t of map.tiles.values()) {
    const lx = ix - t.tx * 256;
    const ly = iy - t.ty * 256;
    if (lx < 0 || ly < 0 || lx >= t.w || ly >= t.h) continue;
    const py = t.h - 1 - ly;  // image row 0 is the tile's top
    return Array.from(map.pixels(t, { x0: lx, y0: py, x1: lx + 1, y1: py + 1 }));
  }
  return null;
}

test("the searched area takes the bridge's cells, only grows and lists what to upload", async () => {
  const { SearchedArea } = await load("searched.js");
  const a = new SearchedArea();
  const info = { resolution: 0.2, width: 100, height: 50, origin_x: 0, origin_y: 0 };
  const sample = (seq, cells, full = false) => ({ source: "searched", seq, full_snapshot: full, info, tick: 1n,
    cells: Uint32Array.from(cells), values: Int8Array.from(cells.map(() => 1)) });
  assert.strictEqual(a.apply(sample(0, [0, 101, 4999], true)), true);
  assert.strictEqual(a.count, 3);
  assert.deepStrictEqual(a.pending, [0, 101, 4999]);
  assert.strictEqual(a.searchedAt(0.3, 0.3), true, "cell (1, 1)");
  assert.strictEqual(a.searchedAt(0.5, 0.3), false, "cell (2, 1) was not searched");
  assert.strictEqual(a.searchedAt(19.9, 9.9), true, "the last cell");
  assert.strictEqual(a.searchedAt(-0.1, 0.1), false, "outside");
  a.pending = [];
  a.apply(sample(1, [101, 102, 5000]));  // one repeat, one new, one outside the grid
  assert.strictEqual(a.count, 4);
  assert.deepStrictEqual(a.pending, [102], "only the new cell is uploaded");
  assert.ok(Math.abs(a.area() - 4 * 0.04) < 1e-12);
  a.apply(sample(5, [103]));
  assert.strictEqual(a.gaps, 1, "a lost sample is counted; the next snapshot heals it");
  a.apply(sample(6, [0, 101, 102, 103, 4999], true));
  assert.strictEqual(a.count, 5);
  assert.strictEqual(a.apply({ ...sample(7, [1]), info: { ...info, width: 0 } }), false, "an unusable geometry");
  a.apply({ ...sample(8, [7]), info: { ...info, width: 10, height: 10 } });
  assert.strictEqual(a.count, 1, "a new geometry starts the layer afresh");
  assert.strictEqual(a.resetPending, true);
});

test("the occupancy map shades cells as the thesis says and only touches what changed", async () => {
  const { OccupancyMap, shadeOf } = await load("occupancy.js");
  assert.deepStrictEqual([-1, 0, 1, 19, 20, 21].map((v) => shadeOf(v)), [0, 0, 1, 1, 2, 2]);
  const m = new OccupancyMap();
  m.apply(update(0, 100, [[10, 10, 21], [300, 200, 5], [599, 299, 20]], true));
  assert.strictEqual(m.synced, true);
  assert.deepStrictEqual(pixel(m, 10, 10), [0, 0, 0, 255], "black");
  assert.deepStrictEqual(pixel(m, 300, 200), [150, 150, 150, 255], "grey");
  assert.deepStrictEqual(pixel(m, 599, 299), [0, 0, 0, 255], "20 is black (permanent)");
  assert.strictEqual(m.visibleCells, 3);
  // Three tiles hold them (600 x 300 cells = 3 x 2 tiles; cells in 3 of them); no other tile exists.
  assert.strictEqual(m.tiles.size, 3);
  for (const t of m.tiles.values()) t.clean();
  m.apply(update(1, 101, [[11, 10, 2]]));
  const dirty = [...m.tiles.values()].filter((t) => t.dirty);
  assert.strictEqual(dirty.length, 1);
  assert.deepStrictEqual([dirty[0].dirty.x1 - dirty[0].dirty.x0, dirty[0].dirty.y1 - dirty[0].dirty.y0], [1, 1],
    "one changed cell = one pixel to upload");
  assert.deepStrictEqual(dirty[0].changes, [(255 - 10) * 256 + 11], "listed as a single pixel");
  assert.ok(Math.abs(m.everShownArea() - 4 * 0.02 * 0.02) < 1e-12);
  // Many scattered changes: the tile falls back to uploading its dirty rectangle.
  dirty[0].clean();
  const many = [];
  for (let k = 0; k < 500; k++) many.push([k % 250, 20 + Math.floor(k / 250) * 9, 21]);
  m.apply(update(2, 102, many));
  assert.strictEqual(dirty[0].overflow, true);
  assert.deepStrictEqual(dirty[0].changes, []);
});

test("grey cells fade on time (value v set at tick t is hidden from tick t + v); black ones stay", async () => {
  const { OccupancyMap } = await load("occupancy.js");
  const m = new OccupancyMap();
  m.apply(update(0, 100, [[1, 1, 3], [2, 2, 21], [3, 3, 19]], true));
  m.advance(102);
  assert.strictEqual(pixel(m, 1, 1)[3], 255, "still grey at t + 2");
  assert.strictEqual(m.valueAt(0.03, 0.03), 1);
  m.advance(103);
  assert.strictEqual(pixel(m, 1, 1)[3], 0, "hidden at t + 3");
  assert.strictEqual(m.visibleCells, 2);
  // Hit again before it fades: the newer value rules.
  m.apply(update(1, 104, [[3, 3, 19]]));
  m.advance(119);
  assert.strictEqual(pixel(m, 3, 3)[3], 255, "refreshed at 104 with 19: visible until 123");
  m.advance(123);
  assert.strictEqual(pixel(m, 3, 3)[3], 0);
  m.advance(100000);
  assert.deepStrictEqual(pixel(m, 2, 2), [0, 0, 0, 255]);
  assert.strictEqual(m.everShownCells, 3, "explored area never shrinks");
  // Ticks beyond 2^16 (the stored stamps wrap): still fades on time.
  m.apply(update(2, 200000, [[4, 4, 2]]));
  assert.strictEqual(m.valueAt(0.09, 0.09), 2);
  m.advance(200001);
  assert.strictEqual(m.valueAt(0.09, 0.09), 1);
  assert.strictEqual(pixel(m, 4, 4)[3], 255);
  m.advance(200002);
  assert.strictEqual(pixel(m, 4, 4)[3], 0);
});

test("coarse levels show the darkest cell they cover and follow changes", async () => {
  const { OccupancyMap } = await load("occupancy.js");
  const m = new OccupancyMap();
  m.apply(update(0, 100, [[10, 10, 21], [11, 10, 3], [40, 40, 2]], true));
  const t = m.tiles.get(0);
  const at = (k, ix, iy) => t.mips[k - 1].shadeAt(ix >> k, (255 - iy) >> k);
  assert.deepStrictEqual([at(1, 10, 10), at(2, 10, 10), at(3, 10, 10)], [2, 2, 2], "black wins");
  assert.deepStrictEqual([at(1, 40, 40), at(3, 40, 40)], [1, 1], "a lone grey cell stays grey above");
  m.advance(102);
  assert.deepStrictEqual([at(1, 40, 40), at(3, 40, 40)], [0, 0], "and disappears when it fades");
  m.advance(103);
  assert.strictEqual(at(1, 11, 10), 2, "(11, 10) fading leaves its black neighbour");
  assert.ok(t.mips[2].dirty, "changed coarse pixels are marked for upload");
  assert.strictEqual(t.mips[0].w, 128);
  const edge = new OccupancyMap();
  edge.apply(update(0, 1, [[599, 299, 21]], true));
  const e = [...edge.tiles.values()][0];
  assert.deepStrictEqual([e.w, e.h, e.mips[2].w, e.mips[2].h], [88, 44, 11, 6], "edge tiles round up");
  assert.strictEqual(e.mips[2].shadeAt(87 >> 3, 0), 2);
});

test("a sequence gap waits for the next snapshot, which replaces the map", async () => {
  const { OccupancyMap } = await load("occupancy.js");
  const m = new OccupancyMap();
  m.apply(update(0, 10, [[5, 5, 21]], true));
  m.apply(update(2, 12, [[6, 6, 21]]));  // seq 1 lost
  assert.strictEqual(m.synced, false);
  assert.strictEqual(m.stats.gaps, 1);
  assert.deepStrictEqual(pixel(m, 6, 6), [0, 0, 0, 255], "updates still show while waiting");
  m.apply(update(3, 13, [[7, 7, 21]], true));
  assert.strictEqual(m.synced, true);
  assert.strictEqual(pixel(m, 5, 5)[3], 0, "the snapshot does not list (5, 5): gone");
  assert.deepStrictEqual(pixel(m, 7, 7), [0, 0, 0, 255]);
  assert.strictEqual(m.visibleCells, 1);
  // A new geometry starts over.
  m.apply(update(4, 14, [[1, 1, 21]], false, 100, 100));
  assert.strictEqual(m.info.width, 100);
  assert.strictEqual(m.visibleCells, 1);
  // Unusable geometry or out-of-grid cells are ignored, not thrown.
  assert.strictEqual(m.apply({ ...update(5, 15, []), info: { resolution: 0, width: 0, height: 0 } }), false);
  m.apply(update(5, 15, [[99, 99, 21]], false, 100, 100));
  m.apply({ ...update(6, 16, [], false, 100, 100), cells: Uint32Array.of(100 * 100 + 5), values: Int8Array.of(21) });
  assert.strictEqual(m.visibleCells, 2);
});

// The map rule's test vectors (common/tests/data/occupancy_vectors.json), the same
// ones the robots' grid and the bridge's merged map are checked against
// (common/tests/occupancy_vectors_test.cpp, hmi_bridge/tests/merged_map_test.cpp).
// The console applies one stream (the bridge's merged map), so it runs the
// vectors' single-source streams; merging several sources is the bridge's job.
// It keeps what it draws: every cell's shade and the value of every shown cell
// (grey or black) are exact; a hidden cell reads as hidden (0 or -1), because
// the console creates no tile for cells that were never shown and stores 16-bit
// stamps, so a hidden cell's 0 and -1 are not told apart.
const vectors = JSON.parse(fs.readFileSync(
  path.join(process.env.USAR_SOURCE_DIR, "common", "tests", "data", "occupancy_vectors.json"), "utf8"));
const vg = vectors.geometry;
const vectorCell = (c) => [c % vg.width, Math.floor(c / vg.width)];
const vectorCentre = (c) => vectorCell(c).map((i, k) => [vg.origin_x, vg.origin_y][k] + (i + 0.5) * vg.resolution);
const vectorShade = (v) => (v >= vectors.rule.persist_threshold ? 2 : v > 0 ? 1 : 0);
const vectorUpdate = (seq, tick, cells, values) => ({ source: "merged", tick: BigInt(tick), seq, full_snapshot: seq === 0,
  info: vg, cells: Uint32Array.from(cells), values: Int8Array.from(values) });

// The value and the drawn shade of vector cell c now, against the expected value.
function expectVectorCell(m, c, expected, what) {
  const got = m.valueAt(...vectorCentre(c));
  if (expected > 0) assert.strictEqual(got, expected, `${what}: value of cell ${c}`);
  else assert.ok(got === 0 || got === -1, `${what}: cell ${c} reads ${got}, not hidden (expected ${expected})`);
  const p = pixel(m, ...vectorCell(c));
  const drawn = p === null || p[3] === 0 ? 0 : p[0] === 0 ? 2 : 1;
  assert.strictEqual(drawn, vectorShade(expected), `${what}: shade of cell ${c}`);
}

test("the occupancy map decays, shades and indexes as the map rule's vectors say", async () => {
  const { OccupancyMap, shadeOf } = await load("occupancy.js");
  for (const [v, s] of vectors.shade) assert.strictEqual(shadeOf(v, vectors.rule.persist_threshold), s, `shade of ${v}`);
  for (const [v, stamp, now, expected] of vectors.decay) {
    const m = new OccupancyMap({ blackThreshold: vectors.rule.persist_threshold });
    m.apply(vectorUpdate(0, stamp, [0], [v]));
    m.advance(now);
    expectVectorCell(m, 0, expected, `${v} after ${stamp}, at ${now}`);
  }
  const m = new OccupancyMap();
  m.reset(vg);
  for (const [x, y, expected] of vectors.index) assert.strictEqual(m.indexOf(x, y), expected, `(${x}, ${y})`);
});

test("the occupancy map holds the cells the map rule's vectors expect of one stream", async () => {
  const { OccupancyMap } = await load("occupancy.js");
  assert.ok(vectors.streams.length > 0);
  for (const seq of vectors.streams) {
    const m = new OccupancyMap({ blackThreshold: vectors.rule.persist_threshold });
    let n = 0;
    for (const step of seq.steps) {
      if (!("expect" in step)) {
        assert.strictEqual(m.apply(vectorUpdate(n++, step.tick, step.cells, step.values)), true);
        continue;
      }
      m.advance(step.expect);
      const expected = new Array(vg.width * vg.height).fill(-1);
      for (const [c, v] of step.cells) expected[c] = v;
      expected.forEach((v, c) => expectVectorCell(m, c, v, `${seq.name}, tick ${step.expect}`));
      assert.strictEqual(m.visibleCells, expected.filter((v) => v > 0).length, `${seq.name}: cells shown at ${step.expect}`);
    }
  }
});

test("the CDR key peek reads robot_id from real CDR of every per-robot type", async () => {
  const { peekKeyString } = await load("cdr_peek.js");
  const cpp = fs.readFileSync(path.join(process.env.USAR_BUILD_DIR, "generated", "usar_idl_bundle.cpp"), "utf8");
  const start = cpp.indexOf('R"usaridl(') + 10;
  const defs = parseIDL(cpp.slice(start, cpp.indexOf(')usaridl"', start)));
  for (const type of ["SensorFrame_", "RobotStatus_", "SimRobotState_", "BehaviourSet_", "VictimCandidates_"]) {
    const bytes = new MessageWriter(`usar_msgs::msg::dds_::${type}`, defs, { kind: 0x01 }).writeMessage({ robot_id: "robot_42" });
    assert.strictEqual(peekKeyString(bytes), "robot_42", type);
  }
  assert.strictEqual(peekKeyString(new Uint8Array([0, 1, 0, 0, 200, 0, 0, 0, 65])), null, "length beyond the buffer");
  assert.strictEqual(peekKeyString(new Uint8Array(3)), null);
  const be = new Uint8Array([0, 0, 0, 0, 0, 0, 0, 9, ...Buffer.from("robot_42"), 0]);
  assert.strictEqual(peekKeyString(be), "robot_42", "big-endian encapsulation");
});

test("joystick: a new press right after a release sends its deflection at once, not only the release", async () => {
  // A quick tap on the pad within the 50-ms send gap of the keyboard's last command (as a person
  // who lets go of W and taps the pad) must still reach the robot: only a continued deflection is
  // rate-limited, a new one is sent when it starts.
  const { JoystickPad } = await import(pathToFileURL(path.join(SRC, "..", "ui", "joystick_pad.js")).href);
  const sent = [];
  const pad = new JoystickPad({ store: { controlled: "robot_2" },
    commands: { joystick: (robot, forward, left, released) => sent.push({ robot, forward, left, released }) } });
  pad.setKeys(new Set(["up"]), false);
  pad.setKeys(new Set(), false);
  pad.pointer = [0.8, 0.4];  // what pointerdown sets
  pad.update_();
  pad.pointer = null;  // pointerup
  pad.update_();
  assert.deepStrictEqual(sent, [
    { robot: "robot_2", forward: 1, left: 0, released: false }, { robot: "robot_2", forward: 0, left: 0, released: true },
    { robot: "robot_2", forward: 0.8, left: 0.4, released: false }, { robot: "robot_2", forward: 0, left: 0, released: true }]);
  assert.strictEqual(pad.timer, null, "no timer left after the release");
});

test("joystick: a held deflection is re-sent every 100 ms by one timer, which the release stops", async () => {
  // The 10-Hz period, on a fake timer (the browser test cannot time it on a loaded machine: its
  // timers there fire late). The controller treats input older than 0.5 s as released.
  const { JoystickPad } = await import(pathToFileURL(path.join(SRC, "..", "ui", "joystick_pad.js")).href);
  const timers = [];
  const cleared = [];
  const [realSet, realClear] = [global.setInterval, global.clearInterval];
  global.setInterval = (fn, ms) => (timers.push({ fn, ms }), timers.length);
  global.clearInterval = (id) => cleared.push(id);
  try {
    const sent = [];
    const pad = new JoystickPad({ store: { controlled: "robot_1" },
      commands: { joystick: (robot, forward, left, released) => sent.push({ robot, forward, left, released }) } });
    pad.setKeys(new Set(["up", "left"]), true);
    assert.deepStrictEqual(timers.map((t) => t.ms), [100]);
    for (let i = 0; i < 3; i++) timers[0].fn();
    pad.setKeys(new Set(["up", "left"]), true);  // a repeat of the same keys starts no second timer
    assert.strictEqual(timers.length, 1);
    pad.setKeys(new Set(), false);
    assert.deepStrictEqual(cleared, [1]);
    const held = sent.filter((c) => !c.released);
    assert.ok(held.length >= 4, `${held.length} held commands: the first and one per timer tick`);
    for (const c of held) assert.deepStrictEqual([c.robot, c.forward, c.left], ["robot_1", 0.354, 0.354]);
    assert.deepStrictEqual(sent[sent.length - 1], { robot: "robot_1", forward: 0, left: 0, released: true });
    timers[0].fn();  // a late tick after the release sends nothing
    assert.strictEqual(sent.filter((c) => c.released).length, 1);
    assert.strictEqual(sent.length, held.length + 1);
  } finally {
    [global.setInterval, global.clearInterval] = [realSet, realClear];
  }
});

test("joystick pad and keys map into the unit disc: up = forward, left = turn left", async () => {
  const g = await load("geometry.js");
  assert.deepStrictEqual(g.padDeflection(75, 75, 150), [0, 0]);
  const [f, l] = g.padDeflection(75, 0, 150);
  assert.ok(Math.abs(f - 1) < 1e-9 && Math.abs(l) < 1e-9);
  const [f2, l2] = g.padDeflection(0, 0, 150);  // top-left corner: clamped to the disc
  assert.ok(Math.abs(Math.hypot(f2, l2) - 1) < 1e-9 && f2 > 0 && l2 > 0);
  const [f3, l3] = g.padDeflection(150, 150, 150);
  assert.ok(f3 < 0 && l3 < 0, "down-right = backwards, turning right");
  assert.deepStrictEqual(g.padDeflection(77, 76, 150), [0, 0], "dead zone at the crosshair");
  const [kf, kl] = g.keysDeflection(new Set(["up", "left"]));
  assert.ok(Math.abs(Math.hypot(kf, kl) - 1) < 1e-9 && kf > 0 && kl > 0);
  assert.deepStrictEqual(g.keysDeflection(new Set(["up"]), true), [0.5, 0]);
  assert.deepStrictEqual(g.keysDeflection(new Set(["up", "down"])), [0, 0]);
});

test("camera blobs are placed by bearing (left = left of centre) and sized by angular size", async () => {
  const g = await load("geometry.js");
  const fov = Math.PI / 2;
  const b = g.blobBox({ bearing: 0.3, angular_width: 0.2, angular_height: 0.1 }, fov, 400, 225);
  assert.ok(Math.abs(b.x + b.w / 2 - (200 - 0.3 * 400 / fov)) < 1e-9);
  assert.ok(Math.abs(b.w - 0.2 * 400 / fov) < 1e-9);
  assert.ok(Math.abs(b.h - 0.1 * 400 / fov) < 1e-9);
  assert.ok(Math.abs(b.y + b.h / 2 - 112.5) < 1e-9, "centred on the horizon");
  assert.strictEqual(g.blobBox({ bearing: 3, angular_width: 0.1, angular_height: 0.1 }, fov, 400, 225), null);
  assert.strictEqual(g.blobBox({ bearing: NaN, angular_width: 0.1, angular_height: 0.1 }, fov, 400, 225), null);
  const [ex, ey] = g.arrowEnd(1, 1, Math.PI / 2, { magnitude: 2, orientation: Math.PI / 2 }, 0.5);
  assert.ok(Math.abs(ex - 0) < 1e-9 && Math.abs(ey - 1) < 1e-9, "orientation is relative to the heading");
});

test("the map view round-trips world and screen, zooms about the cursor and fits", async () => {
  const { MapView } = await load("view.js");
  const v = new MapView();
  v.resize(800, 600);
  v.fit(0, 0, 20, 20, 20);
  assert.strictEqual(v.scale, (600 - 40) / 20);
  const [sx, sy] = v.worldToScreen(3, 4);
  const [wx, wy] = v.screenToWorld(sx, sy);
  assert.ok(Math.abs(wx - 3) < 1e-9 && Math.abs(wy - 4) < 1e-9);
  assert.ok(v.worldToScreen(3, 5)[1] < sy, "north is up");
  v.zoomAt(100, 100, 2);
  const [zx, zy] = v.screenToWorld(100, 100);
  const [ox, oy] = [wx + (100 - sx) / (v.scale / 2), wy - (100 - sy) / (v.scale / 2)];
  assert.ok(Math.abs(zx - ox) < 1e-9 && Math.abs(zy - oy) < 1e-9, "the point under the cursor stays");
  v.zoomAt(0, 0, 1e9);
  assert.strictEqual(v.scale, v.maxScale);
});

test("open alerts: most severe first, then unacknowledged, newest; new ones only once live", async () => {
  const { openAlertsSorted, AlertTracker } = await load("models.js");
  const t = (s) => ({ sec_: s, nanosec_: 0 });
  const a = [
    { alert_id: 1n, severity: 1, state: 0, raised_at: t(5), robot_id: "r1" },
    { alert_id: 2n, severity: 2, state: 1, raised_at: t(1), robot_id: "r2" },
    { alert_id: 3n, severity: 2, state: 0, raised_at: t(2), robot_id: "r3" },
    { alert_id: 4n, severity: 2, state: 2, raised_at: t(9), robot_id: "r3" },
    { alert_id: 5n, severity: 1, state: 0, raised_at: t(7), robot_id: "r1" },
  ];
  assert.deepStrictEqual(openAlertsSorted(a).map((x) => Number(x.alert_id)), [3, 2, 5, 1]);
  const tr = new AlertTracker();
  assert.strictEqual(tr.ingest(a[0]), false, "initial values are not new");
  tr.goLive();
  assert.strictEqual(tr.ingest(a[0]), false);
  assert.strictEqual(tr.ingest(a[2]), true);
  assert.strictEqual(tr.ingest({ ...a[2], state: 1 }), false, "acknowledging is not new");
  assert.strictEqual(tr.ingest({ ...a[0], severity: 2 }), true, "an escalation cues again");
  assert.strictEqual(tr.ingest({ ...a[3] }), false, "a resolved alert never cues");
  assert.strictEqual(Number(tr.topFor("r1").alert_id), 1);
});

test("virtual list windows, paths and chart series stay bounded", async () => {
  const { visibleRange, PathTrack, Series, tabState } = await load("models.js");
  assert.deepStrictEqual(visibleRange(0, 460, 46, 100, 4), [0, 14]);
  assert.deepStrictEqual(visibleRange(46 * 50, 460, 46, 100, 4), [46, 64]);
  assert.deepStrictEqual(visibleRange(46 * 98, 460, 46, 100, 4), [94, 100]);
  const p = new PathTrack(0.05, 16);
  assert.strictEqual(p.add(0, 0), true);
  assert.strictEqual(p.add(0.01, 0), false, "closer than the step");
  assert.strictEqual(p.add(NaN, 0), false);
  for (let i = 1; i < 100; i++) p.add(i, 0);
  assert.ok(p.n <= 16 && p.n >= 8);
  assert.strictEqual(p.xy[2 * (p.n - 1)], 99, "the newest point is kept");
  const s = new Series(["a"], 10);
  for (let i = 0; i < 100; i++) s.push(i, [i * 2]);
  assert.ok(s.x.length <= 10);
  assert.strictEqual(s.x[s.x.length - 1], 99);
  assert.strictEqual(s.ys[0][s.ys[0].length - 1], 198);
  s.push(50, [0]);
  assert.strictEqual(s.x[s.x.length - 1], 99, "time never goes back");
  const st = tabState({ statusAt: 0, attention: null }, 10000);
  assert.strictEqual(st.level, 3, "no status yet: offline");
  const ok = tabState({ statusAt: 9500, attention: { level: 1, message: "stuck", open_alerts: 1, top_severity: 2 } }, 10000);
  assert.deepStrictEqual(ok, { level: 1, message: "stuck", severity: 2 });
  // The launcher's state of the robot's controller process wins while it is not running.
  const text = "controller restarting (2nd time, last exit: signal 9)";
  const restarting = tabState({ statusAt: 9500, attention: null, service: { state: 1, text } }, 10000);
  assert.deepStrictEqual(restarting, { level: 3, message: text, severity: -1 });
  const back = tabState({ statusAt: 9500, attention: null,
    service: { state: 0, text: "controller running (restarted 2 times, last exit: signal 9)" } }, 10000);
  assert.strictEqual(back.level, 0, "running again: the status decides");
});

test("the store keeps robots in natural order and samples the chart series from the clock", async () => {
  const { Store } = await load("store.js");
  const s = new Store({ robots: ["robot_2", "robot_10", "robot_1"], operatorId: "o" });
  assert.deepStrictEqual(s.robotIds, ["robot_1", "robot_2", "robot_10"]);
  s.onInteractions({ operator_id: "o", total: 4n, rejected: 1n, counts: [] });
  s.onClock({ tick: 10n, stamp: { sec_: 1, nanosec_: 0 } });
  s.onClock({ tick: 11n, stamp: { sec_: 1, nanosec_: 500000000 } });
  s.onClock({ tick: 30n, stamp: { sec_: 3, nanosec_: 0 } });
  assert.deepStrictEqual(s.series.x, [1, 3]);
  assert.deepStrictEqual(s.series.ys[0], [4, 4]);
  let cued = null;
  s.onNewAlert = (a) => (cued = a);
  s.alerts.goLive();
  s.onAlert({ alert_id: 9n, robot_id: "robot_7", severity: 2, state: 0, raised_at: { sec_: 0, nanosec_: 0 } });
  assert.strictEqual(Number(cued.alert_id), 9);
  assert.ok(s.robots.has("robot_7"), "an alert's robot gets a tab");
});

(async () => {
  let failed = 0;
  for (const t of tests) {
    try {
      await t.fn();
      console.log(`ok   ${t.name}`);
    } catch (e) {
      failed++;
      console.error(`FAIL ${t.name}\n${e.stack}`);
    }
  }
  console.log(`${tests.length - failed}/${tests.length} console unit tests passed`);
  process.exit(failed ? 1 : 0);
})();
