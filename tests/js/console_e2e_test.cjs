// The console against the running system (issue 7's browser test): sim, one
// controller per robot, intervention and bridge on this test's DDS domain and
// ports, in a known world (worlds/console_e2e.yaml); headless Chromium loads
// the console from the bridge's HTTP port and the test operates it like a
// person would. What the robots do is checked on the bridge's DDS passthrough
// with a second, independent Foxglove client.
//
//   three robot tabs; waypoint by right-click -> robot_1 drives there in the
//   sim; autonomy slider -> mode and weight in robot_1's status; label a victim
//   -> registry; joystick robot_2 into the wall -> stuck alert in the console.
"use strict";
const assert = require("assert");
const fs = require("fs");
const path = require("path");
const t = require("./support.cjs");
const { launch, screenshotDir, waitInPage } = require("./browser.cjs");

const WORLD = path.join(__dirname, "worlds", "console_e2e.yaml");
const STEP_MS = 60000;  // generous: a loaded 2-core machine
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** Waits for the console's newest command of `kind` to be answered; throws with the console's own words if refused. */
async function accepted(page, kind, what) {
  const r = await waitInPage(page, `the reply to ${what}`, (k) => {
    const e = [...window.usarConsole.commands.log].reverse().find((x) => x.kind === k);
    return e && e.state !== "pending" && e.state !== "no reply" ? { state: e.state, reason: e.reason, summary: e.summary } : null;
  }, kind, 20000);
  if (r.state !== "accepted") throw new Error(`the console shows ${what} refused: "${r.reason}" (${r.summary})`);
}

async function main() {
  const common = ["--profile", "default", "--set", `world.file=${WORLD}`, "--set", "world.source=file", ...t.portOverrides()];
  t.start("e2e_sim", "usar_sim", common);
  for (const id of ["robot_1", "robot_2", "robot_3"]) t.start(`e2e_${id}`, "usar_controller", [...common, "--robots", id]);
  t.start("e2e_intervention", "usar_intervention", common);
  t.start("e2e_bridge", "usar_bridge", common);

  // The independent observer: the robots' DDS status, the registry and the alerts as the bridge forwards them.
  const fx = await t.connect(undefined, 30000);
  const status = new Map();
  const victims = new Map();
  const alerts = new Map();
  const replies = new Map();
  t.subscribe(fx, "rt/usar/status", (m) => status.set(m.robot_id, m));
  t.subscribe(fx, "rt/usar/victim_registry", (m) => victims.set(m.victim_id, m));
  t.subscribe(fx, "rt/usar/alerts", (m) => alerts.set(String(m.alert_id), m));
  t.subscribe(fx, "rt/usar/operator/replies", (m) => replies.set(m.command_id, m));
  const mapSeqs = [];
  t.subscribe(fx, "rt/usar/merged_map", (m) => mapSeqs.push({ seq: m.seq, full: m.full_snapshot, cells: m.cells.length }));
  await t.waitFor("status from all three robots", () => status.size === 3, STEP_MS);
  // Setup by a second operator, at once: robot_2 and robot_3 hold still (teleoperated) so the world stays as placed.
  const mode = t.publisher(fx, "rt/usar/operator/mode", "usar_msgs::msg::dds_::ModeCommand_");
  for (const id of ["robot_2", "robot_3"]) {
    mode({ command_id: `setup-${id}`, operator_id: "e2e-setup", robot_id: id, action: "MODE_ACTION_SET_MODE",
      mode: "MODE_TELEOPERATED" });
  }

  const b = await launch({ width: 1280, height: 800 });
  const { page } = b;
  const shots = screenshotDir();
  try {
    await page.goto(`http://127.0.0.1:${t.HTTP_PORT}/?operator=e2e`);
    await page.waitForSelector("body[data-ready='1']", { timeout: 30000 });

    // ---- three robot tabs, each online (status arriving)
    await page.waitForFunction(() =>
      [...document.querySelectorAll("#robot-list .tab:not([hidden])")].filter((e) => !e.classList.contains("att-offline")).length === 3,
    null, { timeout: STEP_MS });
    assert.deepStrictEqual(await page.$$eval("#robot-list .tab:not([hidden]) .name", (els) => els.map((e) => e.textContent)),
      ["robot_1", "robot_2", "robot_3"]);

    // (The setup's verdict, checked once the console has shown what it can without it.)
    for (const id of ["robot_2", "robot_3"]) {
      const r = await t.waitFor(`the setup reply for ${id}`, () => replies.get(`setup-${id}`), 20000);
      assert.strictEqual(r.status, 0, `setup: ${id} teleoperated refused: ${r.reason}`);
    }

    // ---- robot_1: teleoperated via the console, then a right-click waypoint it drives to
    await page.click(".tab[data-robot='robot_1']");
    await accepted(page, "select", "selecting robot_1");
    await page.selectOption("#mode-select", String(1));
    await accepted(page, "mode", "teleoperated mode for robot_1");
    await t.waitFor("robot_1 teleoperated in its status", () => status.get("robot_1").mode === 1, 20000);
    await sleep(500);  // let it come to rest
    const p = status.get("robot_1").pose;
    const dx = 10 - p.x, dy = 10 - p.y, n = Math.hypot(dx, dy);
    const goal = { x: p.x + 0.7 * dx / n, y: p.y + 0.7 * dy / n };
    await page.evaluate(() => window.usarConsole.map.setFollow(false));
    await page.evaluate(({ x, y }) => window.usarConsole.map.view.centreOn(x, y), goal);
    const at = await page.evaluate(({ x, y }) => window.usarConsole.map.worldToClient(x, y), goal);
    await page.mouse.click(at.x, at.y, { button: "right" });
    await accepted(page, "waypoint", "the waypoint");
    const sent = await page.evaluate(() =>
      [...window.usarConsole.commands.log].reverse().find((e) => e.kind === "waypoint").message.points[0]);
    assert.ok(Math.hypot(sent.x - goal.x, sent.y - goal.y) < 0.05, `the click became ${JSON.stringify(sent)}`);
    await t.waitFor("robot_1 within 12 cm of the waypoint with an empty queue", () => {
      const s = status.get("robot_1");
      return Math.hypot(s.pose.x - sent.x, s.pose.y - sent.y) <= 0.12 && s.waypoints.length === 0;
    }, STEP_MS);

    // ---- the autonomy slider: weighted mode at the weight the operator chose, in robot_1's status
    const slider = page.locator("#autonomy-slider");
    await slider.scrollIntoViewIfNeeded();
    const box = await slider.boundingBox();
    await page.mouse.click(box.x + 8 + (box.width - 16) * 0.3, box.y + box.height / 2);
    await accepted(page, "mode", "the autonomy weight");
    const w = await page.evaluate(() =>
      [...window.usarConsole.commands.log].reverse().find((e) => e.message && e.message.action === "MODE_ACTION_SET_WEIGHT").message.autonomy_weight);
    assert.ok(Math.abs(w - 0.3) <= 0.051, `slider at 30 % sent ${w}`);
    await t.waitFor(`robot_1 weighted with autonomy ${w} in its status`, () => {
      const s = status.get("robot_1");
      return s.mode === 2 && Math.abs(s.autonomy_weight - w) < 1e-6;
    }, 20000);

    // ---- label the victim robot_3 is looking at; the registry says so
    await page.click(".tab[data-robot='robot_3']");
    await accepted(page, "select", "selecting robot_3");
    const v = await t.waitFor("victim 1 (in front of robot_3) in the registry", () =>
      [...victims.values()].find((x) => Math.hypot(x.position.x - 15, x.position.y - 7.8) < 0.5), STEP_MS);
    assert.strictEqual(v.label, 0, "not identified yet");
    await waitInPage(page, "the victim on the console's map", (id) => window.usarConsole.store.victims.has(id), v.victim_id, 20000);
    await page.evaluate(({ x, y }) => window.usarConsole.map.view.centreOn(x, y), v.position);
    await sleep(200);
    const vp = await page.evaluate((id) => {
      const r = window.usarConsole.store.victims.get(id);
      return window.usarConsole.map.worldToClient(r.position.x, r.position.y);
    }, v.victim_id);
    await page.mouse.click(vp.x, vp.y);
    await page.waitForSelector("#victim-popup:not([hidden])", { timeout: 10000 });
    await page.click("#victim-popup button.real");
    await accepted(page, "label", "the victim label");
    const labelled = await t.waitFor("victim 1 labelled real by the operator in the registry", () => {
      const r = victims.get(v.victim_id);
      return r.label === 1 && r.label_source === "operator" && r.labelled_by === "e2e" ? r : null;
    }, 20000);
    assert.strictEqual(labelled.label, 1);

    // ---- drive robot_2 into the west wall with the joystick: a stuck alert appears in the console
    await page.click(".tab[data-robot='robot_2']");
    await accepted(page, "select", "selecting robot_2");
    await page.waitForFunction(() => /Control robot_2/.test(document.getElementById("control-panel").textContent), null,
      { timeout: 10000 });
    await page.click("#override-toggle");  // operator commands unquestioned: the evaluator would slow it near the wall
    await accepted(page, "mode", "override on for robot_2");
    await t.waitFor("robot_2 override in its status", () => status.get("robot_2").override_active, 20000);
    await page.evaluate(() => window.usarConsole.map.fitArena());
    await page.click("#map-canvas", { position: { x: 5, y: 5 } });  // focus the page (keys drive the joystick)
    await page.evaluate(() => window.usarConsole.map.fitArena());  // (that click centred the map there)
    await page.keyboard.down("w");
    let stuck = null;
    try {
      stuck = await t.waitFor("a stuck alert for robot_2", () =>
        [...alerts.values()].find((a) => a.robot_id === "robot_2" && a.kind === "stuck" && a.state !== 2), STEP_MS);
      await page.waitForSelector(`#alert-list .alert[data-alert='${stuck.alert_id}']`, { timeout: 20000 });
      assert.match(await page.textContent(`#alert-list .alert[data-alert='${stuck.alert_id}']`), /stuck/);
      // The merged map the console drew: robots' maps merged by the bridge, numbered without gaps for the
      // observer although the console subscribed later (its snapshot must not cost the others a number).
      assert.ok(mapSeqs.some((s) => s.cells > 0), "the bridge published the merged map");
      for (let i = 1; i < mapSeqs.length; i++)
        assert.strictEqual(mapSeqs[i].seq, mapSeqs[i - 1].seq + 1, `merged map seq gap at sample ${i}`);
      await waitInPage(page, "the console's map in sync with cells shown", () =>
        window.usarConsole.store.map.synced && window.usarConsole.store.map.visibleCells > 0, null, 20000);
      // The bridge's searched area (rt/usar/searched_area) reached the console: the robots' cameras have swept cells.
      await waitInPage(page, "the searched area from the bridge", () => window.usarConsole.store.searched.count > 0 &&
        window.usarConsole.store.searched.info.resolution > 0.19, null, 20000);
      await sleep(2600);  // the new-alert flash is over: a calm screenshot, the alert still open (still pushing)
      await page.screenshot({ path: path.join(shots, "console_e2e.png") });
    } finally {
      await page.keyboard.up("w");
    }
    await accepted(page, "joystick", "the joystick");
    if (process.env.USAR_UPDATE_DOCS_SCREENSHOT) {
      fs.copyFileSync(path.join(shots, "console_e2e.png"), path.join(process.env.USAR_SOURCE_DIR, "docs", "console.png"));
    }
    assert.deepStrictEqual(b.errors, [], "no errors in the page");
    const st = await page.evaluate(() => window.usarConsole.stats());
    console.log(`console at 3 robots (real system, whole run): render work per frame p50 ${st.work.p50.toFixed(1)} ms, ` +
      `p95 ${st.work.p95.toFixed(1)} ms; frame interval p50 ${st.interval.p50.toFixed(1)} ms; ` +
      `${st.conn.messages} messages, ${st.longTasks} long tasks`);
    console.log("console end-to-end test passed");
  } catch (e) {
    try {
      await page.screenshot({ path: path.join(shots, "console_e2e_failure.png") });
      console.error(`screenshot: ${path.join(shots, "console_e2e_failure.png")}`);
    } catch {}
    console.error(`page errors: ${JSON.stringify(b.errors)}`);
    throw e;
  } finally {
    await b.close();
  }
}

main()
  .then(async () => { await t.stopAll(); process.exit(0); })
  .catch(async (e) => { console.error(e); t.dumpLogs(); await t.stopAll(); process.exit(1); });
