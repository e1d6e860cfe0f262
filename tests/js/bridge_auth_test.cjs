// Issue 18, item 2: operators authenticated at the bridge. Each refusal has its accepted
// control case in the same run:
//   - a bridge on a non-loopback address without a token file refuses to start (naming the key);
//     with one it starts (the bridge below listens on 0.0.0.0);
//   - WebSocket without a token, with a wrong one, and with the console's cookie from another
//     origin: refused with a readable reason; with a valid token the real @foxglove/ws-protocol
//     client connects and its command is answered, as the authenticated operator;
//   - a message claiming another operator's id: refused with a status naming both; not answered,
//     counted as the authenticated operator's rejection;
//   - HTTP console without a token refused, with one served; the browser logs in and works;
//   - no token (valid or wrong) appears in the bridge's log.
"use strict";
const assert = require("assert");
const { execFileSync } = require("child_process");
const fs = require("fs");
const os = require("os");
const path = require("path");
const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const t = require("./support.cjs");
const { launch, waitInPage } = require("./browser.cjs");

const WS_URL = `ws://127.0.0.1:${t.WS_PORT}`;
const HTTP = `http://127.0.0.1:${t.HTTP_PORT}`;
const WRONG = "wrong-token-3mVq0cN8Z1xYb2aQf7kLp9sT4uWd6eRgHj5oI0";

/** Starts a program that must refuse to start: its exit code and log. */
async function refusedStart(name, args) {
  const c = t.start(name, "usar_bridge", args);
  const code = await new Promise((resolve) => c.on("exit", (code) => resolve(code)));
  return { code, log: t.log(c) };
}

/** A WebSocket upgrade the bridge must refuse: its HTTP status and body (the reason). */
function refusedUpgrade(url, headers) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL], { headers });
    ws.on("open", () => {
      ws.close();
      reject(new Error(`the bridge accepted a WebSocket with headers ${JSON.stringify(Object.keys(headers))}`));
    });
    ws.on("unexpected-response", (_req, res) => {
      let body = "";
      res.on("data", (d) => (body += d));
      res.on("end", () => resolve({ status: res.statusCode, body, auth: res.headers["www-authenticate"] }));
    });
    ws.on("error", (e) => reject(e));
  });
}

async function main() {
  for (const p of ["usar_sim", "usar_bridge", "usar_bridge_token"])  // before anything starts: no orphan on a missing one
    assert.ok(fs.existsSync(path.join(t.BUILD, "bin", p)), `build ${p} first`);
  const common = ["--profile", "default", ...t.portOverrides()];

  // ---- non-loopback without authentication: refuses to start, naming the key
  for (const key of ["hmi.http.host", "hmi.foxglove.host"]) {
    const r = await refusedStart(`auth_exposed_${key}`, [...common, "--set", `${key}=0.0.0.0`]);
    assert.notStrictEqual(r.code, 0, `a bridge on ${key}=0.0.0.0 without tokens must not start`);
    assert.match(r.log, new RegExp(`${key.replace(/\./g, "\\.")}: '0\\.0\\.0\\.0' is not a loopback address`), r.log);
    assert.match(r.log, /set hmi\.auth\.tokens_file/, r.log);
  }

  // ---- the token file, made by the tool operators use
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "usar-auth-"));
  const tokensFile = path.join(dir, "tokens.yaml");
  const tool = path.join(t.BUILD, "bin", "usar_bridge_token");
  const token = {};
  for (const op of ["alice", "bob"])
    token[op] = execFileSync(tool, ["add", tokensFile, op], { stdio: ["ignore", "pipe", "ignore"] }).toString().trim();
  assert.match(token.alice, /^[A-Za-z0-9_-]{43}$/);
  assert.ok(!fs.readFileSync(tokensFile, "utf8").includes(token.alice), "the token file holds digests, not tokens");

  // The control of the refusal above: with tokens the bridge listens on every interface.
  const auth = [...common, "--set", `hmi.auth.tokens_file=${tokensFile}`, "--set", "hmi.http.host=0.0.0.0",
    "--set", "hmi.foxglove.host=0.0.0.0"];
  t.start("auth_sim", "usar_sim", common);
  const bridge = t.start("auth_bridge", "usar_bridge", auth);
  await t.waitFor("the bridge listening", () => /operators authenticated by token; Foxglove WebSocket/.test(t.log(bridge)),
    30000);

  // ---- WebSocket refusals, each with a readable reason
  const none = await refusedUpgrade(WS_URL, {});
  assert.strictEqual(none.status, 401);
  assert.match(none.body, /authentication required: send 'Authorization: Bearer <token>'/);
  assert.match(none.auth || "", /^Bearer/);
  const wrong = await refusedUpgrade(WS_URL, { Authorization: `Bearer ${WRONG}` });
  assert.strictEqual(wrong.status, 401);
  assert.match(wrong.body, /token not accepted/);
  const basic = await refusedUpgrade(WS_URL, { Authorization: `Basic ${token.alice}` });
  assert.match(basic.body, /must be 'Bearer <token>'/);
  // A page of another origin (the browser would send the console's cookie along): refused.
  const foreign = await refusedUpgrade(`${HTTP.replace("http", "ws")}/ws`,
    { Cookie: `usar_token=${token.alice}`, Origin: "http://127.0.0.1:9" });
  assert.strictEqual(foreign.status, 401);
  assert.match(foreign.body, /accepted only from the console's own page/);

  // ---- the valid case: the real Foxglove client with alice's token
  const fx = await t.connect(WS_URL, 20000, { headers: { Authorization: `Bearer ${token.alice}` } });
  const replies = new Map();
  t.subscribe(fx, "rt/usar/operator/replies", (r) => replies.set(r.command_id, r));
  const counts = new Map();
  t.subscribe(fx, "rt/usar/interactions", (c) => counts.set(c.operator_id, c));
  let world = null;
  t.subscribe(fx, "rt/usar/world", (w) => (world = w));
  await t.waitFor("the world (robots known to the bridge)", () => world, 30000);
  const select = t.publisher(fx, "rt/usar/operator/select", "usar_msgs::msg::dds_::SelectRobot_");
  select({ command_id: "auth-sel-1", operator_id: "", robot_id: "robot_1" });
  const r1 = await t.waitFor("the reply to alice's select", () => replies.get("auth-sel-1"), 20000);
  assert.strictEqual(r1.status, 0, `select accepted (${r1.reason})`);
  assert.strictEqual(r1.operator_id, "alice", "an empty operator_id is the authenticated operator's");
  select({ command_id: "auth-sel-2", operator_id: "alice", robot_id: "robot_2" });
  const r2 = await t.waitFor("the reply to alice's own-id select", () => replies.get("auth-sel-2"), 20000);
  assert.strictEqual(r2.status, 0, `select accepted (${r2.reason})`);

  // ---- a message claiming another operator: refused with both names, never answered
  const before = fx.statuses.length;
  select({ command_id: "auth-sel-bob", operator_id: "bob", robot_id: "robot_3" });
  const refusal = await t.waitFor("the status refusing the claim", () =>
    fx.statuses.slice(before).find((s) => /claims operator_id 'bob'/.test(s.message)), 20000);
  assert.match(refusal.message, /authenticated as 'alice'/);
  select({ command_id: "auth-sel-3", operator_id: "", robot_id: "robot_1" });  // answered after the refused one
  await t.waitFor("the reply to the select after the refused one", () => replies.get("auth-sel-3"), 20000);
  assert.ok(!replies.has("auth-sel-bob"), "the message claiming bob's id was not executed");
  const aliceCounts = await t.waitFor("alice's counts with the refusal", () => {
    const c = counts.get("alice");
    return c && Number(c.rejected) >= 1 ? c : null;
  }, 30000);
  assert.strictEqual(Number(aliceCounts.rejected), 1, "the claim counted as alice's one rejection");
  assert.ok(!counts.has("bob"), "nothing was counted for bob");

  // bob, with his own token, is bob.
  const fxBob = await t.connect(WS_URL, 20000, { headers: { Authorization: `Bearer ${token.bob}` } });
  const bobReplies = new Map();
  t.subscribe(fxBob, "rt/usar/operator/replies", (r) => bobReplies.set(r.command_id, r));
  t.publisher(fxBob, "rt/usar/operator/select", "usar_msgs::msg::dds_::SelectRobot_")(
    { command_id: "auth-bob-1", operator_id: "", robot_id: "robot_3" });
  const rb = await t.waitFor("the reply to bob's select", () => bobReplies.get("auth-bob-1"), 20000);
  assert.strictEqual(rb.operator_id, "bob");

  // ---- HTTP: the console without a token is refused, with one served
  const bare = await fetch(`${HTTP}/`);
  assert.strictEqual(bare.status, 401);
  assert.match(await bare.text(), /authentication required/);
  const config = await fetch(`${HTTP}/api/config.json`);
  assert.strictEqual(config.status, 401);
  const browserish = await fetch(`${HTTP}/`, { headers: { Accept: "text/html" }, redirect: "manual" });
  assert.strictEqual(browserish.status, 303);
  assert.strictEqual(browserish.headers.get("location"), "/login.html");
  const served = await fetch(`${HTTP}/`, { headers: { Authorization: `Bearer ${token.alice}` } });
  assert.strictEqual(served.status, 200);
  assert.match(await served.text(), /USAR operator console/);
  // A path the file system cannot look up (a name longer than NAME_MAX) is "not found", and the
  // server keeps serving (it used to throw out of the request handler and leave the client waiting).
  const tooLong = await fetch(`${HTTP}/${"a".repeat(300)}.html`, { headers: { Authorization: `Bearer ${token.alice}` } });
  assert.strictEqual(tooLong.status, 404);
  assert.match(await tooLong.text(), /not found/);
  const cfg = await (await fetch(`${HTTP}/api/config.json`, { headers: { Authorization: `Bearer ${token.bob}` } })).json();
  assert.strictEqual(cfg.operator_id, "bob");
  const badLogin = await fetch(`${HTTP}/api/login`, { method: "POST", body: JSON.stringify({ token: WRONG }) });
  assert.strictEqual(badLogin.status, 401);
  assert.strictEqual((await badLogin.json()).error, "token not accepted");

  // ---- the browser: login page, wrong token refused, right token -> the console works as alice
  const b = await launch({ width: 1280, height: 800 });
  try {
    const { page } = b;
    await page.goto(`${HTTP}/`);
    await page.waitForSelector("#login-form", { timeout: 20000 });
    await page.fill("#token", WRONG);
    await page.click("#login-button");
    await page.waitForFunction(() => document.getElementById("login-error").textContent.includes("token not accepted"),
      null, { timeout: 20000 });
    await page.fill("#token", token.alice);
    await page.click("#login-button");
    await page.waitForSelector("body[data-ready='1']", { timeout: 30000 });
    assert.match(await page.textContent("#operator"), /alice/);
    const cookies = await b.context.cookies(HTTP);
    const session = cookies.find((c) => c.name === "usar_token");
    assert.ok(session && session.httpOnly && session.sameSite === "Strict", `session cookie ${JSON.stringify(session)}`);
    await waitInPage(page, "the console connected", () => document.getElementById("conn").textContent === "connected",
      null, 30000);
    await page.click(".tab[data-robot='robot_3']");
    const r = await waitInPage(page, "the reply to the console's select", () => {
      const e = [...window.usarConsole.commands.log].reverse().find((x) => x.kind === "select");
      return e && e.state !== "pending" ? { state: e.state, reason: e.reason } : null;
    }, null, 20000);
    assert.strictEqual(r.state, "accepted", `the console's select: ${r.reason}`);
    // The reply as every client sees it: the console's command went out as alice.
    const fromConsole = await t.waitFor("the console's select on the replies channel", () =>
      [...replies.values()].find((x) => x.command_kind === "select" && x.robot_id === "robot_3" &&
        !x.command_id.startsWith("auth-")), 20000);
    assert.strictEqual(fromConsole.operator_id, "alice");
    // Page errors are allowed only for the deliberately refused login (the 401 of POST /api/login).
    const unexpected = b.errors.filter((e) => !/401/.test(e));
    assert.deepStrictEqual(unexpected, [], "no page errors");
  } finally {
    await b.close();
  }

  // ---- no token in the log, neither a valid one nor a wrong one
  const logText = t.log(bridge);
  assert.match(logText, /refused: token not accepted/, "refusals are logged (the log is the one checked)");
  for (const [name, tok] of Object.entries({ alice: token.alice, bob: token.bob, wrong: WRONG }))
    assert.ok(!logText.includes(tok), `the bridge log contains ${name}'s token`);
  fs.rmSync(dir, { recursive: true, force: true });
  console.log("bridge auth test passed");
}

main()
  .then(async () => { await t.stopAll(); process.exit(0); })
  .catch(async (e) => { console.error(e); t.dumpLogs(); await t.stopAll(); process.exit(1); });
