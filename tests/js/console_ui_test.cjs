// The console in headless Chromium against a scripted bridge (fake_bridge.cjs):
// every panel's input produces exactly the operator command the API defines,
// every reply (accepted or refused, with its reason) is shown, and every
// channel is drawn where it belongs (tabs, alerts, map pixels, camera boxes,
// behaviour sliders from the published ParamSpec ranges).
"use strict";
const assert = require("assert");
const fs = require("fs");
const path = require("path");
const fx = require("./fake_bridge.cjs");
const { launch, screenshotDir, waitInPage } = require("./browser.cjs");

const W = 20000;  // generous waits for a loaded 2-core machine (they end as soon as the state is there)

const ROBOTS = [
  { id: "robot_1", x: 3, y: 3 },
  { id: "robot_2", x: 10, y: 6 },
  { id: "robot_3", x: 15, y: 15 },
];

async function main() {
  const bridge = new fx.FakeBridge({ config: { profile: "fake", robots: ROBOTS.map((r) => r.id), ws_path: "/ws",
    identify_range_m: 3, camera_fov_rad: Math.PI / 2, robot_size_m: 0.4, max_linear: 0.5, max_angular: 1.75 } });
  const port = await bridge.start(0);
  let tick = 100;
  const modes = { robot_1: 2, robot_2: 1, robot_3: 0 };
  let blobs = [];
  bridge.publish("rt/usar/world", fx.world({ robots: ROBOTS }));
  for (const r of ROBOTS) {
    bridge.publish("rt/usar/behaviours", fx.behaviourSet(r.id));
    bridge.publish("rt/usar/attention", fx.attention(r.id, 0, ""));
  }
  const waypointsOf = { robot_2: [{ x: 11, y: 7 }, { x: 12, y: 8 }] };
  const timer = setInterval(() => {
    tick++;
    bridge.publish("rt/usar/clock", fx.clock(tick));
    for (const r of ROBOTS) {
      bridge.publish("rt/usar/status", fx.status(r.id, { tick, x: r.x, y: r.y, theta: 0.3, mode: modes[r.id],
        waypoints: waypointsOf[r.id] || [] }));
      bridge.publish("rt/usar/sensors", fx.sensors(r.id, { tick, x: r.x, y: r.y, theta: 0.3, blobs }));
    }
  }, 100);
  const b = await launch({ width: 1400, height: 860 });
  const { page } = b;
  const shots = screenshotDir();
  try {
    await page.goto(`http://127.0.0.1:${port}/?operator=ui-test`);
    await page.waitForSelector("body[data-ready='1']", { timeout: 20000 });

    // ---- robot tabs, selection
    step("robot tabs, selection");
    await page.waitForFunction(() => document.querySelectorAll("#robot-list .tab:not([hidden])").length === 3, null,
      { timeout: 20000 });
    const names = await page.$$eval("#robot-list .tab:not([hidden]) .name", (els) => els.map((e) => e.textContent));
    assert.deepStrictEqual(names, ["robot_1", "robot_2", "robot_3"]);
    await page.click(".tab[data-robot='robot_2']");
    const sel = await bridge.waitForCommand("select", (m) => m.robot_id === "robot_2", W);
    assert.strictEqual(sel.operator_id, "ui-test");
    await page.waitForSelector(".tab.controlled[data-robot='robot_2']", { timeout: W });
    await page.waitForSelector("#command-log .entry.accepted[data-kind='select']", { timeout: W });
    // The map is centred on robot_2.
    const centre = await page.evaluate(() => [window.usarConsole.map.view.cx, window.usarConsole.map.view.cy]);
    assert.ok(Math.hypot(centre[0] - 10, centre[1] - 6) < 0.01, `map centred on robot_2, got ${centre}`);
    // Keyboard: 3 selects the third robot, [ the previous one.
    await page.keyboard.press("3");
    await bridge.waitForCommand("select", (m) => m.robot_id === "robot_3", W);
    await page.keyboard.press("[");
    await bridge.waitForCommand("select", (m) => m.robot_id === "robot_2" && bridge.received("select").length >= 3, W);

    // ---- right-click adds a waypoint where the operator clicked
    step("right-click adds a waypoint where the operator clicked");
    const target = { x: 12.5, y: 7.25 };
    const at = await page.evaluate(({ x, y }) => window.usarConsole.map.worldToClient(x, y), target);
    await page.mouse.click(at.x, at.y, { button: "right" });
    const wp = await bridge.waitForCommand("waypoints", (m) => m.action === "WAYPOINT_ADD", W);
    assert.strictEqual(wp.robot_id, "robot_2");
    assert.strictEqual(wp.points.length, 1);
    assert.ok(Math.hypot(wp.points[0].x - target.x, wp.points[0].y - target.y) < 0.05, JSON.stringify(wp.points));
    // The queue the status reports is listed; reset and gain.
    await page.waitForFunction(() => document.querySelectorAll("#waypoint-list li").length === 2, null, { timeout: W });
    await page.click("#waypoints-reset");
    await bridge.waitForCommand("waypoints", (m) => m.action === "WAYPOINT_CLEAR" && m.robot_id === "robot_2", W);
    await clickRange(page, "#waypoint-gain", 0.25);
    const gain = await bridge.waitForCommand("waypoints", (m) => m.action === "WAYPOINT_SET_GAIN", W);
    assert.ok(Math.abs(gain.gain - 50) <= 6, `gain ${gain.gain}`);

    // ---- autonomy slider: robot_2 is teleoperated, so it asks for weighted mode and the weight
    step("autonomy slider");
    await clickRange(page, "#autonomy-slider", 0.8);
    const weight = await bridge.waitForCommand("mode", (m) => m.action === "MODE_ACTION_SET_WEIGHT", W);
    assert.ok(Math.abs(weight.autonomy_weight - 0.8) <= 0.051, `weight ${weight.autonomy_weight}`);
    assert.ok(bridge.received("mode", (m) => m.action === "MODE_ACTION_SET_MODE" && m.mode === "MODE_WEIGHTED").length === 1);
    await page.click("#override-toggle");  // (the box then shows what the robot reports)
    await bridge.waitForCommand("mode", (m) => m.action === "MODE_ACTION_SET_OVERRIDE" && m.override_on === true, W);

    // ---- a refusal is shown with its reason (log and toast)
    step("a refusal is shown with its reason");
    bridge.replyWith = (c) => (c.topic.endsWith("/mode") ? { status: 1, reason: "robot_2 is emergency-stopped: release it first" }
      : { status: 0 });
    await page.selectOption("#mode-select", "4");
    await bridge.waitForCommand("mode", (m) => m.mode === "MODE_BEHAVIOUR_WEIGHTING", W);
    await page.waitForSelector("#command-log .entry.rejected[data-kind='mode']", { timeout: W });
    const reason = await page.textContent("#command-log .entry.rejected[data-kind='mode'] .reason");
    assert.match(reason, /emergency-stopped: release it first/);
    await page.waitForFunction(() => [...document.querySelectorAll(".toast")].some((t) => /release it first/.test(t.textContent)),
      null, { timeout: W });
    bridge.replyWith = () => ({ status: 0 });
    // No reply at all: the log says so.
    bridge.replyWith = (c) => (c.topic.endsWith("/estop") && c.msg.robot_id === "robot_2" ? null : { status: 0 });
    await page.click("#estop-robot");
    await page.waitForSelector("#command-log .entry.no-reply[data-kind='estop']", { timeout: 15000 });
    bridge.replyWith = () => ({ status: 0 });
    await page.click("#release-robot");
    await bridge.waitForCommand("estop", (m) => m.action === "STOP_RELEASE" && m.robot_id === "robot_2", W);

    // ---- joystick: a held key repeats its command (10 Hz: the period is checked on a fake timer
    // in console_units_test), then exactly one release. Held until 3 commands came, not for a
    // fixed second: on a loaded machine the browser's timers fire late (1 command in 1 s was seen).
    step("joystick");
    await page.click("#map-canvas", { position: { x: 5, y: 5 } });  // focus the page, away from inputs
    const before = bridge.received("joystick").length;
    await page.keyboard.down("w");
    await bridge.waitForCommand("joystick", () => bridge.received("joystick").slice(before).filter((c) => !c.msg.released).length >= 3, W,
      "3 joystick commands while W is held");
    await page.keyboard.up("w");
    await bridge.waitForCommand("joystick", (m) => m.released === true, W);
    const js = bridge.received("joystick").slice(before);
    const held = js.filter((c) => !c.msg.released);
    assert.ok(held.length >= 3, `${held.length} joystick commands while W was held`);
    for (const c of held) assert.deepStrictEqual([c.msg.forward, c.msg.left, c.msg.robot_id], [1, 0, "robot_2"]);
    assert.strictEqual(js.filter((c) => c.msg.released).length, 1);
    // Pointer on the pad: up-left of the centre = forward and turning left.
    const pad = await page.locator("#joystick").boundingBox();
    const n0 = bridge.received("joystick").length;
    await page.mouse.move(pad.x + pad.width * 0.3, pad.y + pad.height * 0.2);
    await page.mouse.down();
    await redrawn(page);
    await page.mouse.up();
    // The pad's own release (the keyboard's, before n0, does not count).
    await bridge.waitForCommand("joystick", () => bridge.received("joystick").slice(n0 + 1).some((c) => c.msg.released), W,
      "the pad's release");
    const padCmds = bridge.received("joystick").slice(n0);
    assert.ok(padCmds[0].msg.forward > 0.5 && padCmds[0].msg.left > 0.3, JSON.stringify(padCmds[0].msg));
    assert.strictEqual(padCmds[padCmds.length - 1].msg.released, true);

    // ---- Space: emergency stop of every robot, but not while typing a name
    step("Space");
    await page.click("#new-behaviour-name");
    await page.keyboard.type("a b");
    assert.strictEqual(bridge.received("estop", (m) => m.robot_id === "*").length, 0);
    assert.strictEqual(await page.inputValue("#new-behaviour-name"), "a b");
    await page.fill("#new-behaviour-name", "");
    await page.keyboard.press("Escape");  // leaves the field; now Space is the emergency stop
    await page.keyboard.press("Space");
    const stopAll = await bridge.waitForCommand("estop", (m) => m.robot_id === "*", W);
    assert.strictEqual(stopAll.action, "STOP_ENGAGE");
    await page.click("#release-all");
    await bridge.waitForCommand("estop", (m) => m.robot_id === "*" && m.action === "STOP_RELEASE", W);

    // ---- behaviours: switch, sliders with the published ranges, add/remove, save/load
    step("behaviours");
    await page.waitForSelector("#behaviour-list .behaviour-item[data-behaviour='approach']", { timeout: W });
    await page.check("#behaviour-list .behaviour-item[data-behaviour='approach'] input[type=radio]");
    await bridge.waitForCommand("behaviour", (m) => m.action === "BEHAVIOUR_SWITCH" && m.behaviour === "approach", W);
    const range = await page.$eval(".schema[data-schema='noise'] input[data-param='persistence']", (e) => [e.min, e.max]);
    assert.deepStrictEqual(range, ["1", "500"], "slider range = the schema type's ParamSpec");
    await clickRange(page, ".schema[data-schema='noise'] input[data-param='persistence']", 0.5);
    const param = await bridge.waitForCommand("behaviour", (m) => m.action === "BEHAVIOUR_SET_PARAM", W);
    assert.deepStrictEqual([param.behaviour, param.schema, param.param], ["explore", "noise", "persistence"]);
    assert.ok(Math.abs(param.value - 250) < 25, `persistence ${param.value}`);
    await clickRange(page, ".schema[data-schema='avoid'] input[data-param='gain']", 0.1);
    const g2 = await bridge.waitForCommand("behaviour", (m) => m.action === "BEHAVIOUR_SET_PARAM" && m.param === "gain", W);
    assert.ok(g2.value >= 0 && g2.value <= 2, `avoid gain ${g2.value} within its 0..10 range near 10 %`);
    await page.click(".schema[data-schema='avoid'] header button");
    await bridge.waitForCommand("behaviour", (m) => m.action === "BEHAVIOUR_REMOVE_SCHEMA" && m.schema === "avoid", W);
    await page.selectOption("#schema-editor select", "move_to_goal");
    await page.click("#schema-editor button:has-text('Add schema')");
    const addS = await bridge.waitForCommand("behaviour", (m) => m.action === "BEHAVIOUR_ADD_SCHEMA", W);
    assert.deepStrictEqual([addS.behaviour, addS.schema, addS.schema_type], ["explore", "move_to_goal", "move_to_goal"]);
    await page.fill("#new-behaviour-name", "corridor");
    await page.click("#behaviour-panel button:has-text('Add behaviour')");
    await bridge.waitForCommand("behaviour", (m) => m.action === "BEHAVIOUR_ADD" && m.behaviour === "corridor", W);
    const yaml = "behaviours:\n  explore:\n    noise: {type: noise, gain: 10}\n";
    bridge.replyWith = (c) => (c.msg.action === "BEHAVIOUR_SAVE" ? { status: 0, detail: yaml } : { status: 0 });
    const [download] = await Promise.all([page.waitForEvent("download", { timeout: W }), page.click("#behaviour-save")]);
    assert.strictEqual(download.suggestedFilename(), "robot_2-behaviours.yaml");
    assert.strictEqual(fs.readFileSync(await download.path(), "utf8"), yaml);
    bridge.replyWith = () => ({ status: 0 });
    await page.setInputFiles("#behaviour-file", { name: "mine.yaml", mimeType: "text/yaml", buffer: Buffer.from(yaml) });
    const loadCmd = await bridge.waitForCommand("behaviour", (m) => m.action === "BEHAVIOUR_LOAD", W);
    assert.strictEqual(loadCmd.document, yaml);
    assert.strictEqual(loadCmd.robot_id, "robot_2");
    // A new revision from the robot redraws the panel.
    bridge.publish("rt/usar/behaviours", { ...fx.behaviourSet("robot_2", 2, "approach") });
    await page.waitForFunction(() => /rev 2/.test(document.querySelector("#behaviour-panel h2").textContent), null,
      { timeout: W });

    // ---- vision: boxes by bearing and angular size
    step("vision");
    blobs = [
      { colour: 1, bearing: 0.3, range: 2, angular_width: 0.2, angular_height: 0.15 },
      { colour: 0, bearing: -0.5, range: 4, angular_width: 0.1, angular_height: 0.08 },
      { colour: 3, bearing: 2.5, range: 6, angular_width: 0.1, angular_height: 0.1 },  // outside the 90 degree view
    ];
    const boxes = await waitInPage(page, "three-blob frame", () => {
      const v = window.usarConsole.vision;
      return v.boxes.length === 2 ? { boxes: v.boxes, w: v.canvas.clientWidth } : null;
    }, null, W);
    const green = boxes.boxes.find((x) => x.colour === 1);
    const red = boxes.boxes.find((x) => x.colour === 0);
    const pxPerRad = boxes.w / (Math.PI / 2);
    assert.ok(Math.abs(green.x + green.w / 2 - (boxes.w / 2 - 0.3 * pxPerRad)) < 1, "green left of centre by its bearing");
    assert.ok(red.x > boxes.w / 2, "red right of centre");
    assert.ok(Math.abs(green.w - 0.2 * pxPerRad) < 1 && Math.abs(red.w - 0.1 * pxPerRad) < 1, "sized by angular width");
    assert.match(await page.textContent("#vision-title"), /1 victim, 1 robot, 1 unidentified/);

    // ---- merged map: exact pixels, incremental upload, decay, layer toggle
    step("merged map");
    await page.evaluate(() => {
      const m = window.usarConsole.map;
      m.setFollow(false);
      m.view.scale = 250;  // 5 px per 2 cm cell
      m.view.centreOn(4, 4);
    });
    const black = [];
    for (let ix = 150; ix < 250; ix++) black.push([ix, 200, 21]);  // a wall at y = 4.0 m, x = 3.0 .. 5.0 m
    bridge.publish("rt/usar/merged_map", fx.mapUpdate(0, tick, black, { snapshot: true }));
    await waitInPage(page, "the snapshot", () => window.usarConsole.store.map.synced && window.usarConsole.store.map.everShownCells === 100,
      null, W);
    await page.waitForFunction(() => window.usarConsole.map.stats.frames > 0 && window.usarConsole.store.map.version > 0, null);
    await redrawn(page);
    assert.deepStrictEqual(await pixelAt(page, 4.01, 4.01), [0, 0, 0], "black cell");
    const uploaded0 = await page.evaluate(() => window.usarConsole.map.stats.uploadedPx);
    bridge.publish("rt/usar/merged_map", fx.mapUpdate(1, tick, [[245, 205, 21]]));
    await waitInPage(page, "the increment", () => window.usarConsole.store.map.everShownCells === 101, null, W);
    await redrawn(page);
    const uploaded1 = await page.evaluate(() => window.usarConsole.map.stats.uploadedPx);
    assert.strictEqual(uploaded1 - uploaded0, 1, "one changed cell uploads one pixel");
    assert.deepStrictEqual(await pixelAt(page, 4.91, 4.11), [0, 0, 0]);
    // A grey cell (value 4) fades 4 ticks after it was set (the clock runs at 10 Hz here); black stays.
    bridge.publish("rt/usar/merged_map", fx.mapUpdate(2, tick, [[190, 190, 4]]));
    await waitInPage(page, "the grey cell", () => window.usarConsole.store.map.everShownCells === 102, null, W);
    await waitInPage(page, "the grey cell fading", () => window.usarConsole.store.map.visibleCells === 101 &&
      window.usarConsole.store.map.stats.decayed === 1, null, W);
    await redrawn(page);
    assert.notDeepStrictEqual(await pixelAt(page, 3.81, 3.81), [150, 150, 150]);
    assert.deepStrictEqual(await pixelAt(page, 4.01, 4.01), [0, 0, 0], "black is permanent");
    await page.click("#layers-button");
    await page.uncheck("#layers-menu input[data-layer='map']");
    await redrawn(page);
    assert.notDeepStrictEqual(await pixelAt(page, 4.01, 4.01), [0, 0, 0], "map layer off");
    await page.check("#layers-menu input[data-layer='map']");
    await page.keyboard.press("Escape");
    await redrawn(page);
    assert.deepStrictEqual(await pixelAt(page, 4.01, 4.01), [0, 0, 0], "map layer on again");
    // ---- searched area: drawn from the bridge's layer, on by default, under the map's cells
    step("searched area");
    assert.ok(await page.isChecked("#layers-menu input[data-layer='searched']"), "the searched layer is on by default");
    const unsearched = await pixelAt(page, 3.3, 4.3);
    // The bridge's layer: 0.2 m cells over a 20 m arena; cells (15..21, 20..22) = x 3.0 .. 4.4, y 4.0 .. 4.6 m.
    const swept = [];
    for (let ix = 15; ix < 22; ix++) for (let iy = 20; iy < 23; iy++) swept.push([ix, iy, 1]);
    const layer = { width: 100, height: 100, resolution: 0.2, source: "searched" };
    bridge.publish("rt/usar/searched_area", fx.mapUpdate(0, tick, swept, { snapshot: true, ...layer }));
    await waitInPage(page, "the searched area", () => window.usarConsole.store.searched.count === 21, null, W);
    await redrawn(page);
    const SEARCHED = [214, 235, 247];
    assert.deepStrictEqual(await pixelAt(page, 3.3, 4.3), SEARCHED, "a searched cell is pale blue");
    assert.notDeepStrictEqual(unsearched, SEARCHED, "control: the same cell before the layer said searched");
    assert.deepStrictEqual(await pixelAt(page, 4.7, 4.3), unsearched, "an unsearched cell keeps the arena's colour");
    assert.deepStrictEqual(await pixelAt(page, 4.01, 4.01), [0, 0, 0], "the map's cells are drawn over it");
    bridge.publish("rt/usar/searched_area", fx.mapUpdate(1, tick, [[23, 21, 1]], layer));
    await waitInPage(page, "a newly searched cell", () => window.usarConsole.store.searched.count === 22, null, W);
    await redrawn(page);
    assert.deepStrictEqual(await pixelAt(page, 4.7, 4.3), SEARCHED, "an increment adds its cell");
    await page.click("#layers-button");
    await page.uncheck("#layers-menu input[data-layer='searched']");
    await redrawn(page);
    assert.deepStrictEqual(await pixelAt(page, 3.3, 4.3), unsearched, "searched layer off");
    await page.check("#layers-menu input[data-layer='searched']");
    await page.keyboard.press("Escape");
    await redrawn(page);
    assert.deepStrictEqual(await pixelAt(page, 3.3, 4.3), SEARCHED, "searched layer on again");
    assert.match(await page.textContent("#map-status"), /searched 0\.9 m²/);

    // A lost update: the map says it waits for a snapshot.
    bridge.publish("rt/usar/merged_map", fx.mapUpdate(5, tick, [[270, 200, 21]]));
    await page.waitForFunction(() => /waiting for a snapshot/.test(document.getElementById("map-status").textContent), null,
      { timeout: W });

    // ---- victims: click an unidentified one, label it, see its colour change
    step("victims");
    bridge.publish("rt/usar/victim_registry", fx.victim(7, 4.5, 3.5, 0));
    await waitInPage(page, "victim 7", () => window.usarConsole.store.victims.has(7), null, W);
    await redrawn(page);
    assert.deepStrictEqual(await pixelAt(page, 4.5 - 0.03, 3.5 - 0.03), [17, 17, 17], "unidentified = black box");
    const v = await page.evaluate(() => window.usarConsole.map.worldToClient(4.5, 3.5));
    await page.mouse.click(v.x, v.y);
    await page.waitForSelector("#victim-popup:not([hidden])", { timeout: W });
    await page.click("#victim-popup button.real");
    const label = await bridge.waitForCommand("label", () => true, W);
    assert.deepStrictEqual([label.victim_id, label.label], [7, "LABEL_REAL"]);
    bridge.publish("rt/usar/victim_registry", fx.victim(7, 4.5, 3.5, 1));
    await waitInPage(page, "victim 7 labelled", () => window.usarConsole.store.victims.get(7).label === 1, null, W);
    await redrawn(page);
    assert.deepStrictEqual(await pixelAt(page, 4.5 - 0.03, 3.5 - 0.03), [31, 157, 58], "real = green box");
    // Keyboard in the popup: N = negative.
    await page.mouse.click(v.x, v.y);
    await page.waitForSelector("#victim-popup:not([hidden])", { timeout: W });
    await page.keyboard.press("n");
    await bridge.waitForCommand("label", (m) => m.label === "LABEL_NEGATIVE", W);
    // Left-click elsewhere centres the map there.
    const c2 = await page.evaluate(() => window.usarConsole.map.worldToClient(3.2, 4.6));
    await page.mouse.click(c2.x, c2.y);
    const centred = await page.evaluate(() => [window.usarConsole.map.view.cx, window.usarConsole.map.view.cy]);
    assert.ok(Math.hypot(centred[0] - 3.2, centred[1] - 4.6) < 0.02, `centred at ${centred}`);

    // ---- a new alert: listed by severity, cued, acknowledged and resolved
    step("a new alert");
    const played = await page.evaluate(() => window.usarConsole.sound.played);
    bridge.publish("rt/usar/alerts", fx.alert(41, "robot_1", { severity: 1, kind: "confused", message: "robot_1 keeps seeing beacon 3" }));
    bridge.publish("rt/usar/alerts", fx.alert(42, "robot_3", { severity: 2, kind: "stuck", message: "robot_3 is stuck: drive it out" }));
    bridge.publish("rt/usar/attention", fx.attention("robot_3", 1, "stuck: drive it out", { top: 42, severity: 2, open: 1 }));
    await page.waitForFunction(() => document.querySelectorAll("#alert-list .alert:not([hidden])").length === 2, null,
      { timeout: W });
    const kinds = await page.$$eval("#alert-list .alert:not([hidden])", (els) =>
      els.sort((a, b) => a.getBoundingClientRect().top - b.getBoundingClientRect().top).map((e) => e.dataset.kind));
    assert.deepStrictEqual(kinds, ["stuck", "confused"], "critical first");
    await page.waitForSelector(".tab.att-critical[data-robot='robot_3']", { timeout: W });
    assert.match(await page.textContent(".tab[data-robot='robot_3'] .message"), /stuck: drive it out/);
    assert.strictEqual(await page.evaluate(() => window.usarConsole.sound.played), played + 2, "one cue per new alert");
    await page.waitForFunction(() => [...document.querySelectorAll(".toast")].some((t) => /robot_3 stuck/.test(t.textContent)),
      null, { timeout: W });
    await page.screenshot({ path: path.join(shots, "console_ui.png") });
    await page.click("#alert-list .alert[data-alert='42'] button.ack");
    await bridge.waitForCommand("alert", (m) => m.alert_id === 42 && m.action === "ALERT_ACKNOWLEDGE", W);
    await page.click("#alert-list .alert[data-alert='42'] button.resolve");
    await bridge.waitForCommand("alert", (m) => m.alert_id === 42 && m.action === "ALERT_RESOLVE", W);
    bridge.publish("rt/usar/alerts", fx.alert(42, "robot_3", { severity: 2, state: 2 }));
    await page.waitForFunction(() => document.querySelectorAll("#alert-list .alert:not([hidden])").length === 1, null,
      { timeout: W });
    // N jumps to the robot with the most severe open alert.
    await page.keyboard.press("n");
    await bridge.waitForCommand("select", (m) => m.robot_id === "robot_1" && bridge.received("select").length >= 4, W);

    // ---- help overlay and the interaction counts
    step("help overlay and the interaction counts");
    await page.keyboard.press("?");
    await page.waitForSelector("#help:not([hidden])", { timeout: W });
    assert.match(await page.textContent("#help"), /EMERGENCY STOP every robot/);
    await page.keyboard.press("Escape");
    await page.waitForSelector("#help[hidden]", { state: "attached", timeout: W });
    bridge.publish("rt/usar/interactions", { operator_id: "ui-test", stamp: fx.time(1), total: 17n, rejected: 2n,
      counts: [{ robot_id: "robot_2", kind: "waypoint_add", count: 3n }, { robot_id: "robot_2", kind: "joystick", count: 2n }] });
    await page.waitForFunction(() => /interactions 17 · 2 refused/.test(document.getElementById("interactions").textContent),
      null, { timeout: W });
    await page.waitForFunction(() => /waypoint_add 3/.test(document.getElementById("counts").textContent), null, { timeout: W });
    assert.deepStrictEqual(b.errors, [], "no errors in the page");
    console.log("console UI test passed");
  } catch (e) {
    try {
      await page.screenshot({ path: path.join(shots, "console_ui_failure.png") });
    } catch {}
    console.error(`page errors: ${JSON.stringify(b.errors)}`);
    throw e;
  } finally {
    clearInterval(timer);
    await b.close();
    await bridge.stop();
  }
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
/** Logs the section that starts (so a run stopped at its timeout shows where it was). */
const t0 = Date.now();
function step(name) {
  console.log(`[${((Date.now() - t0) / 1000).toFixed(1)} s] ${name}`);
}

/** Clicks a range input at `fraction` of its width (what a person does to move a slider). */
async function clickRange(page, selector, fraction) {
  let box = null;
  for (let attempt = 0; attempt < 20 && !box; attempt++) {
    // The panel may be redrawn between two calls: try again with the new element.
    try {
      await page.locator(selector).scrollIntoViewIfNeeded({ timeout: W });
      box = await page.locator(selector).boundingBox({ timeout: W });
    } catch {
      box = null;
    }
    if (!box) await sleep(100);
  }
  if (!box) throw new Error(`no visible ${selector}`);
  // Chromium's range thumb is ~16 px wide: the value maps onto the track inside half a thumb of each end.
  const thumb = 8;
  await page.mouse.click(box.x + thumb + (box.width - 2 * thumb) * fraction, box.y + box.height / 2);
}

/** Waits until the map has drawn two more frames (so what changed before is on the canvas). */
async function redrawn(page) {
  const f0 = await page.evaluate(() => window.usarConsole.map.stats.frames);
  await page.waitForFunction((f) => window.usarConsole.map.stats.frames >= f + 2, f0, { timeout: W });
}

/** RGB of the map canvas at world point (x, y). */
function pixelAt(page, x, y) {
  return page.evaluate(({ x, y }) => {
    const m = window.usarConsole.map;
    const [sx, sy] = m.view.worldToScreen(x, y);
    const dpr = window.devicePixelRatio || 1;
    const d = m.ctx.getImageData(Math.round(sx * dpr), Math.round(sy * dpr), 1, 1).data;
    return [d[0], d[1], d[2]];
  }, { x, y });
}

main().then(() => process.exit(0)).catch((e) => {
  console.error(e);
  process.exit(1);
});
