// The console with 100 robots (issue 7: "stays responsive with 100"), driven
// by a scripted bridge at the real system's rates: 100 statuses and 100 sensor
// frames at 10 Hz, a 100 m x 100 m merged map (5000 x 5000 cells) growing by
// incremental updates at 10 Hz, 40 open alerts, 150 victims. It checks what
// keeps the console usable at that size (virtual lists, a tab far down the
// list still selects, every robot on the map, the map grows by increments) and
// reports what frames cost; as the house rule says, it asserts no timings.
//
//   node console_scale_test.cjs [--seconds S] [--robots N]   (defaults 10, 100)
//   node console_scale_test.cjs --system [--seconds S] [--robots N]
//     the same measurement against the real system instead (sim, one controller
//     process hosting every robot, intervention, bridge; a generated
//     100 m x 100 m world) on USAR_DOMAIN; by hand, not in ctest (minutes of CPU).
"use strict";
const assert = require("assert");
const path = require("path");
const fx = require("./fake_bridge.cjs");
const { launch, screenshotDir, waitInPage } = require("./browser.cjs");

const argv = process.argv.slice(2);
const opt = (name, def) => {
  const i = argv.indexOf(`--${name}`);
  return i >= 0 ? Number(argv[i + 1]) : def;
};
const SECONDS = opt("seconds", 10);
const SYSTEM = argv.includes("--system");
const N = opt("robots", 100);
const ARENA = 100;
const CELLS = 5000;
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** The scripted bridge at the real system's rates; returns {port, stop, waitForSelect}. */
async function fakeSource(ids) {
  const robots = ids.map((id, i) => ({ id, cx: 5 + (i % 10) * 10, cy: 5 + Math.floor(i / 10) * 10, phase: i }));
  const bridge = new fx.FakeBridge({ config: { profile: "scale", robots: ids, ws_path: "/ws", identify_range_m: 3,
    camera_fov_rad: Math.PI / 2, robot_size_m: 0.4, max_linear: 0.5, max_angular: 1.75 } });
  const port = await bridge.start(0);
  bridge.publish("rt/usar/world", fx.world({ width: ARENA, height: ARENA, robots: robots.map((r) => ({ id: r.id, x: r.cx, y: r.cy })) }));
  for (const r of robots) {
    bridge.publish("rt/usar/behaviours", fx.behaviourSet(r.id));
    bridge.publish("rt/usar/attention", fx.attention(r.id, r.phase % 5 === 0 ? 1 : 0, r.phase % 5 === 0 ? "stuck" : ""));
  }
  for (let k = 0; k < 40; k++) {
    bridge.publish("rt/usar/alerts", fx.alert(1000 + k, ids[(k * 7) % ids.length], { severity: k % 3,
      kind: k % 2 ? "stuck" : "confused", message: `alert ${k}` }));
  }
  for (let k = 0; k < 150; k++) bridge.publish("rt/usar/victim_registry", fx.victim(k + 1, 2 + (k * 37) % 96, 2 + (k * 53) % 96, k % 3));
  let tick = 0;
  let seq = 0;
  const pose = (r, t) => {
    const a = t * 0.02 + r.phase;
    return { x: r.cx + 3 * Math.cos(a), y: r.cy + 3 * Math.sin(a), theta: a + Math.PI / 2 };
  };
  const feed = setInterval(() => {
    tick++;
    bridge.publish("rt/usar/clock", fx.clock(tick));
    const cells = [];
    for (const r of robots) {
      const p = pose(r, tick);
      bridge.publish("rt/usar/status", fx.status(r.id, { tick, ...p, waypoints: r.phase % 4 ? [] :
        [{ x: r.cx, y: r.cy }, { x: r.cx + 1, y: r.cy + 1 }] }));
      bridge.publish("rt/usar/sensors", fx.sensors(r.id, { tick, ...p }));
      // Five laser returns per robot per tick on a ring of "walls" around its circle.
      for (let k = 0; k < 5; k++) {
        const a = (tick * 5 + k) * 0.013 + r.phase;
        const ix = Math.floor((r.cx + 4.5 * Math.cos(a)) / 0.02);
        const iy = Math.floor((r.cy + 4.5 * Math.sin(a)) / 0.02);
        if (ix >= 0 && iy >= 0 && ix < CELLS && iy < CELLS) cells.push([ix, iy, k === 0 ? 5 : 21]);
      }
    }
    bridge.publish("rt/usar/merged_map", fx.mapUpdate(seq++, tick, cells, { snapshot: seq === 1, width: CELLS, height: CELLS }));
  }, 100);
  return {
    port,
    fake: true,
    waitForSelect: (id) => bridge.waitForCommand("select", (m) => m.robot_id === id, 20000),
    stop: async () => {
      clearInterval(feed);
      await bridge.stop();
    },
  };
}

/** The real system with N robots in a 100 m x 100 m generated world. */
async function systemSource(ids) {
  const t = require("./support.cjs");
  const common = ["--profile", "default", "--set", `world.robots=${ids.length}`, "--set", `world.generator.width_m=${ARENA}`,
    "--set", `world.generator.height_m=${ARENA}`, "--set", `world.generator.real_victims=${Math.round(ids.length * 1.5)}`,
    ...t.portOverrides()];
  t.start("scale_sim", "usar_sim", common);
  t.start("scale_controller", "usar_controller", [...common, "--robots", ids.join(",")]);
  t.start("scale_intervention", "usar_intervention", common);
  t.start("scale_bridge", "usar_bridge", common);
  const obs = await t.connect(undefined, 60000);
  const replies = [];
  t.subscribe(obs, "rt/usar/operator/replies", (m) => replies.push(m));
  return {
    port: t.HTTP_PORT,
    fake: false,
    waitForSelect: (id) => t.waitFor(`the select reply for ${id}`, () =>
      replies.find((r) => r.command_kind === "select" && r.robot_id === id), 30000),
    stop: async () => t.stopAll(),
  };
}

async function main() {
  const ids = Array.from({ length: N }, (_, i) => `robot_${i + 1}`);
  const src = SYSTEM ? await systemSource(ids) : await fakeSource(ids);
  const port = src.port;
  const b = await launch({ width: 1400, height: 860 });
  const { page } = b;
  try {
    await page.goto(`http://127.0.0.1:${port}/?operator=scale`);
    await page.waitForSelector("body[data-ready='1']", { timeout: 30000 });
    await waitInPage(page, `${N} robots with status`, (n) =>
      [...window.usarConsole.store.robots.values()].filter((r) => r.status).length === n, N, SYSTEM ? 120000 : 30000);
    await page.click(".tab[data-robot='robot_1']");
    await src.waitForSelect("robot_1");
    await sleep(3000);  // warm-up
    await page.evaluate(() => window.usarConsole.resetStats());
    const t0 = Date.now();
    await sleep(SECONDS * 1000);
    const stats = await page.evaluate(() => window.usarConsole.stats());
    const wall = (Date.now() - t0) / 1000;
    const hits = await page.evaluate(() => window.usarConsole.map.hits.robots.length);

    // Usable at this size: virtual lists, every robot drawn, the far end of the list reachable.
    assert.ok(stats.domRobotRows < 40, `${stats.domRobotRows} robot rows in the DOM for ${N} robots (virtualised)`);
    assert.ok(stats.domAlertRows < 20, `${stats.domAlertRows} alert rows in the DOM`);
    await page.evaluate(() => window.usarConsole.map.fitArena());
    // Drawn at the next frame after the fit: wait for the drawing, not for time.
    await waitInPage(page, "every robot on the map", (n) => window.usarConsole.map.hits.robots.length === n, N, 20000);
    assert.strictEqual(await page.evaluate(() => window.usarConsole.map.hits.robots.length), N, "every robot on the map");
    await page.locator("#robot-list").evaluate((el) => (el.scrollTop = el.scrollHeight));
    const last = `robot_${N}`;
    await page.click(`.tab[data-robot='${last}']`, { timeout: 20000 });
    await src.waitForSelect(last);
    const map = await page.evaluate(() => ({ cells: window.usarConsole.store.map.everShownCells,
      updates: window.usarConsole.store.map.stats.updates, tiles: window.usarConsole.store.map.tiles.size }));
    if (src.fake) {
      assert.ok(map.updates > SECONDS * 5, `${map.updates} merged-map updates applied`);
      assert.ok(map.cells > 1000, `${map.cells} map cells shown`);
    }
    await page.screenshot({ path: path.join(screenshotDir(), `console_scale${src.fake ? "" : "_system"}.png`) });
    assert.deepStrictEqual(b.errors, [], "no errors in the page");

    const f = (x) => x.toFixed(1);
    console.log(`console at ${N} robots, ${src.fake ? "scripted bridge" : "real system"} (${wall.toFixed(1)} s, ${stats.conn.messages} messages = ` +
      `${(stats.conn.messages / wall).toFixed(0)}/s, ${(stats.conn.bytes / wall / 1e6).toFixed(2)} MB/s; ` +
      `map ${CELLS}x${CELLS} cells, ${map.tiles} tiles, ${map.cells} cells shown; ${hits} robots drawn):`);
    console.log(`  render work per frame: p50 ${f(stats.work.p50)} ms, p95 ${f(stats.work.p95)} ms, ` +
      `p99 ${f(stats.work.p99)} ms, max ${f(stats.work.max)} ms (${stats.work.n} frames)`);
    console.log(`  frame interval: p50 ${f(stats.interval.p50)} ms, p95 ${f(stats.interval.p95)} ms, ` +
      `max ${f(stats.interval.max)} ms`);
    console.log(`  message handling (decode + store): ${f(stats.conn.handleMs / wall)} ms per second ` +
      `(${stats.conn.skipped} frames of other robots skipped undecoded)`);
    console.log(`  long tasks (> 50 ms): ${stats.longTasks}, ${f(stats.longTaskMs)} ms in total`);
    console.log(`  per panel mean ms: ${Object.entries(stats.tasks).map(([k, v]) => `${k} ${v.meanMs.toFixed(2)}`).join(", ")}`);
    console.log("console scale test passed");
  } finally {
    await b.close();
    await src.stop();
  }
}

main().then(() => process.exit(0)).catch((e) => {
  console.error(e);
  process.exit(1);
});
