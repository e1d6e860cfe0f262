// Issue 18, item 2, optional TLS: the bridge with hmi.tls.{cert_file,key_file} (a server
// certificate signed by a test CA made here with openssl) and operators' tokens.
//   - the real @foxglove/ws-protocol client connects over wss:// with its token, trusting the
//     CA, and its command is answered; over plain ws:// the same port refuses (control);
//   - a wrong token over TLS is still refused (401 with the reason);
//   - HTTPS serves the console with a token; the login cookie is Secure;
//   - a certificate without a key, or with a key that is not its own: the bridge refuses to
//     start, naming hmi.tls.key_file.
"use strict";
const assert = require("assert");
const { execFileSync } = require("child_process");
const fs = require("fs");
const https = require("https");
const os = require("os");
const path = require("path");
const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const t = require("./support.cjs");

function openssl(args, cwd) {
  execFileSync("openssl", args, { cwd, stdio: ["ignore", "ignore", "pipe"] });
}

/** A CA and a server certificate for 127.0.0.1 signed by it; a second, unrelated key. */
function makePki(dir) {
  openssl(["ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", "ca.key"], dir);
  openssl(["req", "-x509", "-new", "-key", "ca.key", "-days", "2", "-subj", "/CN=usar test CA", "-out", "ca.pem"], dir);
  openssl(["ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", "server.key"], dir);
  openssl(["req", "-new", "-key", "server.key", "-subj", "/CN=127.0.0.1", "-out", "server.csr"], dir);
  fs.writeFileSync(path.join(dir, "ext.cnf"), "subjectAltName=IP:127.0.0.1\nextendedKeyUsage=serverAuth\n");
  openssl(["x509", "-req", "-in", "server.csr", "-CA", "ca.pem", "-CAkey", "ca.key", "-CAcreateserial", "-days", "2",
    "-extfile", "ext.cnf", "-out", "server.pem"], dir);
  openssl(["ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", "other.key"], dir);
}

function httpsRequest(url, { method = "GET", headers = {}, body, ca }) {
  return new Promise((resolve, reject) => {
    const req = https.request(url, { method, headers, ca }, (res) => {
      let data = "";
      res.on("data", (d) => (data += d));
      res.on("end", () => resolve({ status: res.statusCode, headers: res.headers, body: data }));
    });
    req.on("error", reject);
    if (body) req.write(body);
    req.end();
  });
}

function upgradeOutcome(url, options) {
  return new Promise((resolve) => {
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL], options);
    ws.on("open", () => { ws.close(); resolve({ open: true }); });
    ws.on("unexpected-response", (_q, res) => {
      let body = "";
      res.on("data", (d) => (body += d));
      res.on("end", () => resolve({ status: res.statusCode, body }));
    });
    ws.on("error", (e) => resolve({ error: e.message || String(e) }));
  });
}

async function main() {
  for (const p of ["usar_sim", "usar_bridge", "usar_bridge_token"])
    assert.ok(fs.existsSync(path.join(t.BUILD, "bin", p)), `build ${p} first`);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "usar-tls-"));
  makePki(dir);
  const ca = fs.readFileSync(path.join(dir, "ca.pem"));
  const tokensFile = path.join(dir, "tokens.yaml");
  const token = execFileSync(path.join(t.BUILD, "bin", "usar_bridge_token"), ["add", tokensFile, "alice"],
    { stdio: ["ignore", "pipe", "ignore"] }).toString().trim();
  const common = ["--profile", "default", ...t.portOverrides()];
  const auth = [...common, "--set", `hmi.auth.tokens_file=${tokensFile}`];

  // A certificate without its key: the profile is refused, naming the missing key.
  const half = t.start("tls_no_key", "usar_bridge", [...auth, "--set", `hmi.tls.cert_file=${path.join(dir, "server.pem")}`]);
  assert.notStrictEqual(await new Promise((resolve) => half.on("exit", (c) => resolve(c))), 0);
  assert.match(t.log(half), /hmi\.tls\.key_file: TLS needs both cert_file and key_file/, t.log(half));

  // A key that does not belong to the certificate: refused at start, naming the key.
  const bad = t.start("tls_bad_key", "usar_bridge", [...auth, "--set", `hmi.tls.cert_file=${path.join(dir, "server.pem")}`,
    "--set", `hmi.tls.key_file=${path.join(dir, "other.key")}`]);
  const code = await new Promise((resolve) => bad.on("exit", (c) => resolve(c)));
  assert.notStrictEqual(code, 0, "a bridge with a mismatched key must not start");
  assert.match(t.log(bad), /hmi\.tls\.key_file: cannot use '.*other\.key'/, t.log(bad));

  t.start("tls_sim", "usar_sim", common);
  const bridge = t.start("tls_bridge", "usar_bridge", [...auth, "--set", `hmi.tls.cert_file=${path.join(dir, "server.pem")}`,
    "--set", `hmi.tls.key_file=${path.join(dir, "server.key")}`]);
  await t.waitFor("the bridge listening with TLS", () => /Foxglove WebSocket on wss:\/\/.*console on https:\/\//.test(t.log(bridge)),
    30000);
  const WSS = `wss://127.0.0.1:${t.WS_PORT}`;

  // Control: plain WebSocket to the TLS port gets no WebSocket.
  const plain = await upgradeOutcome(`ws://127.0.0.1:${t.WS_PORT}`, { headers: { Authorization: `Bearer ${token}` } });
  assert.ok(!plain.open && plain.status === undefined, `plain ws:// to the TLS port: ${JSON.stringify(plain)}`);
  // An untrusting client (no CA) refuses the server: the certificate is really checked.
  const untrusted = await upgradeOutcome(WSS, { headers: { Authorization: `Bearer ${token}` } });
  assert.ok(untrusted.error && /self[- ]signed|unable to verify|certificate/i.test(untrusted.error), JSON.stringify(untrusted));
  // Wrong token over TLS: still 401 with the reason.
  const wrong = await upgradeOutcome(WSS, { headers: { Authorization: "Bearer not-a-token" }, ca });
  assert.strictEqual(wrong.status, 401);
  assert.match(wrong.body, /token not accepted/);

  // The real Foxglove client over wss:// with its token, answered.
  const fx = await t.connect(WSS, 20000, { headers: { Authorization: `Bearer ${token}` }, ca });
  const replies = new Map();
  t.subscribe(fx, "rt/usar/operator/replies", (r) => replies.set(r.command_id, r));
  let world = null;
  t.subscribe(fx, "rt/usar/world", (w) => (world = w));
  await t.waitFor("the world over TLS", () => world, 30000);
  t.publisher(fx, "rt/usar/operator/select", "usar_msgs::msg::dds_::SelectRobot_")(
    { command_id: "tls-sel-1", operator_id: "", robot_id: "robot_1" });
  const r = await t.waitFor("the reply over TLS", () => replies.get("tls-sel-1"), 20000);
  assert.strictEqual(r.status, 0, r.reason);
  assert.strictEqual(r.operator_id, "alice");

  // HTTPS: refused without a token, served with one; the login cookie is Secure.
  const HTTPS = `https://127.0.0.1:${t.HTTP_PORT}`;
  assert.strictEqual((await httpsRequest(`${HTTPS}/`, { ca })).status, 401);
  const page = await httpsRequest(`${HTTPS}/`, { ca, headers: { Authorization: `Bearer ${token}` } });
  assert.strictEqual(page.status, 200);
  assert.match(page.body, /USAR operator console/);
  const login = await httpsRequest(`${HTTPS}/api/login`, { method: "POST", ca, body: JSON.stringify({ token }) });
  assert.strictEqual(login.status, 200);
  const cookie = (login.headers["set-cookie"] || []).join(";");
  assert.match(cookie, /HttpOnly/);
  assert.match(cookie, /Secure/);
  assert.ok(!t.log(bridge).includes(token), "no token in the log");
  fs.rmSync(dir, { recursive: true, force: true });
  console.log("bridge TLS test passed");
}

main()
  .then(async () => { await t.stopAll(); process.exit(0); })
  .catch(async (e) => { console.error(e); t.dumpLogs(); await t.stopAll(); process.exit(1); });
