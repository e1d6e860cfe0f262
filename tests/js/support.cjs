// Shared helpers for the JavaScript tests: start the system's processes on this
// test's DDS domain and ports, talk to the bridge with the real Foxglove client.
"use strict";
const { spawn } = require("child_process");
const fs = require("fs");
const path = require("path");
const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader, MessageWriter } = require("@foxglove/omgidl-serialization");

const BUILD = process.env.USAR_BUILD_DIR;
const DOMAIN = Number(process.env.USAR_DOMAIN || 170);
const WS_PORT = 20000 + 2 * DOMAIN;
const HTTP_PORT = WS_PORT + 1;
const children = [];

function portOverrides() {
  return ["--set", `hmi.foxglove.port=${WS_PORT}`, "--set", `hmi.http.port=${HTTP_PORT}`];
}

function start(name, program, args) {
  const logDir = path.join(BUILD, "tests", "logs");
  fs.mkdirSync(logDir, { recursive: true });
  const logPath = path.join(logDir, `${name}.${process.pid}.log`);
  const out = fs.openSync(logPath, "w");
  // One working directory per test program (as tests/support/process.cpp per case): what the
  // services keep under run/ (journals, mission.json) is never shared with another test.
  const stateDir = path.join(BUILD, "tests", "state", `js_${process.pid}`);
  fs.mkdirSync(stateDir, { recursive: true });
  const child = spawn(path.join(BUILD, "bin", program), args, {
    cwd: stateDir,
    stdio: ["ignore", out, out],
    env: { ...process.env, USAR_DOMAIN: String(DOMAIN) },
    detached: true,
  });
  child.logPath = logPath;
  child.label = name;
  children.push(child);
  return child;
}

function log(child) {
  try {
    return fs.readFileSync(child.logPath, "utf8");
  } catch {
    return "";
  }
}

async function stopAll() {
  for (const c of children.reverse()) {
    if (c.exitCode === null && c.signalCode === null) {
      try {
        process.kill(-c.pid, "SIGTERM");
      } catch {}
    }
  }
  await sleep(300);
  for (const c of children) {
    if (c.exitCode === null && c.signalCode === null) {
      try {
        process.kill(-c.pid, "SIGKILL");
      } catch {}
    }
  }
}

function dumpLogs() {
  for (const c of children) console.error(`----- ${c.label} -----\n${log(c)}`);
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function waitFor(what, pred, timeoutMs) {
  const end = Date.now() + timeoutMs;
  while (Date.now() < end) {
    const v = await pred();
    if (v) return v;
    await sleep(50);
  }
  throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}`);
}

// Connects a real Foxglove client, retrying until the bridge listens. `wsOptions` go to the
// `ws` package (e.g. { headers: { Authorization: "Bearer ..." } } for an authenticating bridge).
async function connect(url = `ws://127.0.0.1:${WS_PORT}`, timeoutMs = 20000, wsOptions = undefined) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    try {
      return await new Promise((resolve, reject) => {
        const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL], wsOptions);
        const client = new FoxgloveClient({ ws });
        const state = { client, channels: new Map(), serverInfo: null, statuses: [], handlers: new Map() };
        client.on("serverInfo", (i) => (state.serverInfo = i));
        client.on("status", (s) => state.statuses.push(s));
        client.on("advertise", (chs) => {
          for (const c of chs) state.channels.set(c.topic, c);
          resolve(state);
        });
        client.on("message", ({ subscriptionId, data }) => {
          const h = state.handlers.get(subscriptionId);
          if (h) h(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
        });
        client.on("error", reject);
        ws.on("error", reject);
      });
    } catch (e) {
      if (Date.now() > end) throw new Error(`cannot connect to ${url}: ${e.message || e}`);
      await sleep(200);
    }
  }
}

const schemaCache = new Map();
function definitions(schema) {
  if (!schemaCache.has(schema)) schemaCache.set(schema, parseIDL(schema));
  return schemaCache.get(schema);
}

// Subscribes to a topic and decodes every message (CDR via omgidl, or JSON).
function subscribe(state, topic, onMessage) {
  const ch = state.channels.get(topic);
  if (!ch) throw new Error(`no channel ${topic}; channels: ${[...state.channels.keys()].join(", ")}`);
  const decode =
    ch.encoding === "cdr"
      ? ((r) => (bytes) => r.readMessage(bytes))(new MessageReader(ch.schemaName, definitions(ch.schema)))
      : (bytes) => JSON.parse(Buffer.from(bytes).toString("utf8"));
  const id = state.client.subscribe(ch.id);
  state.handlers.set(id, (bytes) => onMessage(decode(bytes)));
  return id;
}

// Advertises a client channel and returns a publish(object) function (JSON encoding).
function publisher(state, topic, schemaName) {
  const id = state.client.advertise({ topic, encoding: "json", schemaName });
  return (obj) => state.client.sendMessage(id, new TextEncoder().encode(JSON.stringify(obj)));
}

// A CDR publisher for an operator topic, encoding with the server's own schema.
function cdrPublisher(state, topic, schemaName) {
  const ch = [...state.channels.values()].find((c) => c.encoding === "cdr");
  const writer = new MessageWriter(schemaName, definitions(ch.schema), { kind: 0x01 });
  const id = state.client.advertise({ topic, encoding: "cdr", schemaName });
  return (obj) => state.client.sendMessage(id, writer.writeMessage(obj));
}

module.exports = {
  BUILD, DOMAIN, WS_PORT, HTTP_PORT, portOverrides, start, log, stopAll, dumpLogs, sleep, waitFor, connect,
  subscribe, publisher, cdrPublisher,
};
