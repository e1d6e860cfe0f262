// The MCAP side of `./usar record`: runs usar_record_dds (the DDS side), reads its pipe frames
// and writes them with @mcap/core to an MCAP file: one schema per DDS type (`omgidl`, the IDL
// text the bridge advertises to Foxglove), one channel per topic and writer (`cdr`), each
// sample's bytes as received, in sim time. The Foxglove visualisation channels (/viz/*) are
// recorded from the bridge's own WebSocket, as the bridge publishes them (docs/recording.md).
//
//   node record.cjs --out FILE [--no-viz] [--bridge ws://HOST:PORT] [usar_record_dds flags...]
"use strict";
const { spawn } = require("child_process");
const fs = require("fs");
const path = require("path");
const { McapWriter } = require("@mcap/core");
const { FileHandleWritable } = require("@mcap/nodejs");
const { FrameDecoder } = require("./frames.cjs");

function usage(msg) {
  process.stderr.write(
    `${msg ? `record: ${msg}\n` : ""}usage: ./usar record --out FILE.mcap [--topics t1,t2] [--duration S] ` +
      `[--no-viz] [--bridge ws://HOST:PORT] [--profile P] [--set key=value]... [--domain N] [--trial-end FILE]\n`,
  );
  process.exit(msg ? 2 : 0);
}

function parseArgs(argv) {
  const o = { out: "", viz: true, bridge: "", pass: [] };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) usage(`${a} needs a value`);
      return argv[++i];
    };
    if (a === "--out") o.out = value();
    else if (a === "--no-viz") o.viz = false;
    else if (a === "--bridge") o.bridge = value();
    else if (a === "-h" || a === "--help") usage();
    else o.pass.push(a);
  }
  if (!o.out) usage("--out FILE.mcap is required");
  return o;
}

/** Runs writes to the MCAP file one at a time, in the order they were asked for. */
class Serial {
  constructor() {
    this.tail = Promise.resolve();
    this.pending = 0;
    this.error = null;
  }
  run(fn) {
    this.pending++;
    this.tail = this.tail
      .then(fn)
      .catch((e) => {
        this.error = this.error || e;
      })
      .finally(() => this.pending--);
    return this.tail;
  }
}

async function main() {
  const opts = parseArgs(process.argv.slice(2));
  const bin = process.env.USAR_BIN || path.join(__dirname, "..", "..", "build", "bin");
  const handle = await fs.promises.open(opts.out, "w");
  const writer = new McapWriter({ writable: new FileHandleWritable(handle), chunkSize: 4 * 1024 * 1024 });
  const serial = new Serial();
  await writer.start({ profile: "", library: "usar record (@mcap/core)" });

  let idl = "";
  let hello = null;
  const schemas = new Map(); // DDS type name -> MCAP schema id
  const channels = new Map(); // pipe channel id -> {mcap, topic, writer, samples, changes}
  const stats = { samples: 0, viz: 0 };
  const pace = { first: null, last: null }; // sim and wall time of the first and last clock sample

  const child = spawn(path.join(bin, "usar_record_dds"), opts.pass, { stdio: ["ignore", "pipe", "inherit"] });
  const decoder = new FrameDecoder();
  const onFrame = (f) => {
    if (f.kind === "hello") {
      hello = f.json;
      idl = f.json.idl;
      // Every recorded topic's schema, whether or not a sample comes.
      for (const type of new Set(Object.values(f.json.types || {})))
        serial.run(async () => {
          if (!schemas.has(type)) schemas.set(type, await writer.registerSchema({ name: type, encoding: "omgidl", data: Buffer.from(idl) }));
        });
    } else if (f.kind === "channel") {
      const entry = { mcap: 0, topic: f.topic, writer: f.writer, samples: 0, changes: 0 };
      channels.set(f.id, entry);
      serial.run(async () => {
        if (!schemas.has(f.type))
          schemas.set(f.type, await writer.registerSchema({ name: f.type, encoding: "omgidl", data: Buffer.from(idl) }));
        entry.mcap = await writer.registerChannel({
          topic: f.topic,
          messageEncoding: "cdr",
          schemaId: schemas.get(f.type),
          metadata: new Map([
            ["dds_type", f.type],
            ["dds_writer", f.writer],
          ]),
        });
      });
    } else if (f.kind === "sample") {
      const entry = channels.get(f.channel);
      if (entry.topic === "rt/usar/clock") {
        const wall = process.hrtime.bigint();
        if (!pace.first) pace.first = { sim: f.logTime, wall };
        pace.last = { sim: f.logTime, wall };
      }
      entry.samples++;
      stats.samples++;
      serial.run(() =>
        writer.addMessage({
          channelId: entry.mcap,
          sequence: Number(f.sequence & 0xffffffffn),
          logTime: f.logTime,
          publishTime: f.publishTime,
          data: f.cdr,
        }),
      );
    } else if (f.kind === "instance") {
      channels.get(f.channel).changes++;
    }
  };
  child.stdout.on("data", (buf) => {
    decoder.feed(buf);
    let f;
    while ((f = decoder.next()) !== null) onFrame(f);
    if (serial.pending > 2000) {
      child.stdout.pause();
      serial.tail.then(() => child.stdout.resume());
    }
  });
  const stop = () => {
    if (child.exitCode === null) child.kill("SIGTERM");
  };
  process.on("SIGINT", stop);
  process.on("SIGTERM", stop);

  // The bridge's visualisation channels, as it publishes them (its timestamps are sim time).
  let viz = null;
  const vizUrl = () => {
    if (opts.bridge) return opts.bridge;
    if (!hello || !hello.foxglove) return "";
    return hello.foxglove;
  };
  if (opts.viz) viz = startViz(vizUrl, writer, serial, schemas, stats);

  const code = await new Promise((resolve) => child.on("close", (c, sig) => resolve(c === null ? 128 : c)));
  if (viz) viz.close();
  await serial.run(async () => {
    const perChannel = {};
    for (const c of channels.values()) perChannel[`${c.topic} ${c.writer}`] = { samples: c.samples, instance_changes: c.changes };
    await writer.addMetadata({
      name: "usar.recording",
      metadata: new Map([
        ["profile", hello ? String(hello.profile) : ""],
        ["topics", JSON.stringify(hello ? hello.types : {})],
        ["time", "sim time (rt/usar/clock); samples before the first clock sample carry its time"],
        ["channels", JSON.stringify(perChannel)],
        // Sim seconds per wall second between the first and last clock sample: the recorded speed.
        ["speed", pace.first && pace.last.wall > pace.first.wall
          ? String(Number(pace.last.sim - pace.first.sim) / Number(pace.last.wall - pace.first.wall)) : ""],
      ]),
    });
    await writer.end();
  });
  await handle.close();
  if (serial.error) throw serial.error;
  if (code !== 0 && stats.samples === 0) {
    fs.unlinkSync(opts.out); // the DDS side refused to start (a bad flag, profile or topic): no file
    process.exit(code);
  }
  const size = fs.statSync(opts.out).size;
  process.stderr.write(
    `record: ${opts.out}: ${stats.samples} DDS sample(s) on ${channels.size} channel(s), ` +
      `${stats.viz} visualisation message(s), ${size} bytes\n`,
  );
  process.exit(code);
}

/** Subscribes to the bridge's /viz/* channels and records each message; reconnects until closed. */
function startViz(urlOf, writer, serial, schemas, stats) {
  const { FoxgloveClient } = require("@foxglove/ws-protocol");
  const WebSocket = require("ws");
  let closed = false;
  let client = null;
  const mcapChannels = new Map(); // "topic|schemaName" -> mcap channel id (kept across reconnects)
  const connect = () => {
    if (closed) return;
    const url = urlOf();
    if (!url) return void setTimeout(connect, 500);
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    client = new FoxgloveClient({ ws });
    const subs = new Map(); // subscription id -> key
    client.on("advertise", (chans) => {
      for (const ch of chans) {
        if (!ch.topic.startsWith("/viz/")) continue;
        const key = `${ch.topic}|${ch.schemaName}`;
        if (!mcapChannels.has(key)) {
          mcapChannels.set(key, null);
          serial.run(async () => {
            const sk = `viz:${ch.schemaName}`;
            if (!schemas.has(sk))
              schemas.set(
                sk,
                await writer.registerSchema({
                  name: ch.schemaName,
                  encoding: ch.schemaEncoding || "jsonschema",
                  data: Buffer.from(ch.schema),
                }),
              );
            mcapChannels.set(
              key,
              await writer.registerChannel({ topic: ch.topic, messageEncoding: ch.encoding, schemaId: schemas.get(sk), metadata: new Map() }),
            );
          });
        }
        subs.set(client.subscribe(ch.id), key);
      }
    });
    client.on("message", ({ subscriptionId, timestamp, data }) => {
      const key = subs.get(subscriptionId);
      if (key === undefined) return;
      const bytes = Buffer.from(data.buffer, data.byteOffset, data.byteLength);
      stats.viz++;
      serial.run(() =>
        writer.addMessage({ channelId: mcapChannels.get(key), sequence: 0, logTime: timestamp, publishTime: timestamp, data: bytes }),
      );
    });
    client.on("error", () => {});
    client.on("close", () => {
      if (!closed) setTimeout(connect, 500);
    });
  };
  connect();
  return {
    close() {
      closed = true;
      if (client) client.close();
    },
  };
}

main().catch((e) => {
  process.stderr.write(`record: ${e.message || e}\n`);
  process.exit(1);
});
