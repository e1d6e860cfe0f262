// The MCAP side of `./usar replay`: reads an MCAP recording with @mcap/core and feeds its DDS
// channels (message encoding `cdr`, metadata dds_type) to usar_replay_dds, which publishes the
// bytes unchanged; paced by the recording's log times (sim time) at R times the speed it was
// recorded at (--rate R; measured by the recorder on the clock topic), or --rate max.
// The /viz/* channels are not replayed: a bridge on the replayed bus draws them again.
//
//   node replay.cjs FILE.mcap [--rate 1|R|max] [--topics t1,t2] [--exclude t1,t2] [usar_replay_dds flags...]
"use strict";
const { spawn } = require("child_process");
const fs = require("fs");
const path = require("path");
const { McapIndexedReader } = require("@mcap/core");
const { FileHandleReadable } = require("@mcap/nodejs");
const { encodeChannel, encodeSample, encodeGo } = require("./frames.cjs");

function usage(msg) {
  process.stderr.write(
    `${msg ? `replay: ${msg}\n` : ""}usage: ./usar replay FILE.mcap [--rate 1|R|max] [--topics t1,t2] ` +
      `[--exclude t1,t2] [--wait-for TOPIC]... [--profile P] [--set key=value]... [--domain N]\n`,
  );
  process.exit(msg ? 2 : 0);
}

function parseArgs(argv) {
  const o = { file: "", rate: 1, topics: null, exclude: new Set(), pass: [] };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) usage(`${a} needs a value`);
      return argv[++i];
    };
    if (a === "--rate") {
      const v = value();
      o.rate = v === "max" ? Infinity : Number(v);
      if (!(o.rate > 0)) usage(`--rate '${v}': allowed a number > 0 (1: the recorded speed) or max`);
    } else if (a === "--topics") o.topics = new Set(value().split(","));
    else if (a === "--exclude") for (const t of value().split(",")) o.exclude.add(t);
    else if (a === "-h" || a === "--help") usage();
    else if (!a.startsWith("-") && !o.file) o.file = a;
    else {
      o.pass.push(a);
      if (["--profile", "--set", "--domain", "--wait-for", "--wait-timeout"].includes(a)) o.pass.push(value());
    }
  }
  if (!o.file) usage("a recording (FILE.mcap) is required");
  return o;
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** Sim seconds per wall second the recording was made at (its usar.recording metadata); 1 if it does not say. */
async function recordedSpeed(reader) {
  for await (const m of reader.readMetadata({ name: "usar.recording" })) {
    const speed = Number(m.metadata.get("speed"));
    if (speed > 0) return speed;
  }
  return 1;
}

async function main() {
  const opts = parseArgs(process.argv.slice(2));
  const bin = process.env.USAR_BIN || path.join(__dirname, "..", "..", "build", "bin");
  const handle = await fs.promises.open(opts.file, "r");
  const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle) });
  const wanted = [];
  for (const ch of reader.channelsById.values()) {
    if (ch.messageEncoding !== "cdr" || !ch.metadata.get("dds_type")) continue;
    if (opts.topics && !opts.topics.has(ch.topic)) continue;
    if (opts.exclude.has(ch.topic)) continue;
    wanted.push(ch);
  }
  if (wanted.length === 0) throw new Error(`${opts.file}: no DDS channel to replay`);
  const speed = await recordedSpeed(reader);
  const pace = opts.rate * speed; // sim seconds per wall second
  process.stderr.write(
    `replay: recorded at ${speed.toFixed(2)}x real time; replaying ${opts.rate === Infinity ? "as fast as possible" : `at ${pace.toFixed(2)}x`}\n`,
  );

  const child = spawn(path.join(bin, "usar_replay_dds"), opts.pass, { stdio: ["pipe", "pipe", "inherit"] });
  const exited = new Promise((resolve) => child.on("close", (c) => resolve(c === null ? 128 : c)));
  const ready = new Promise((resolve) => child.stdout.once("data", resolve));
  let stopping = false;
  process.on("SIGINT", () => (stopping = true));
  process.on("SIGTERM", () => (stopping = true));
  const send = async (buf) => {
    if (!child.stdin.write(buf)) await new Promise((r) => child.stdin.once("drain", r));
  };
  for (const ch of wanted) await send(encodeChannel(ch.id, ch.topic, ch.metadata.get("dds_type")));
  await send(encodeGo());
  const go = await Promise.race([ready.then(() => true), exited.then(() => false)]);
  if (!go) process.exit(await exited);

  const ids = new Set(wanted.map((c) => c.id));
  let t0 = null;
  const wall0 = process.hrtime.bigint();
  let n = 0;
  for await (const m of reader.readMessages({ topics: [...new Set(wanted.map((c) => c.topic))] })) {
    if (stopping) break;
    if (!ids.has(m.channelId)) continue;
    if (t0 === null) t0 = m.logTime;
    if (opts.rate !== Infinity) {
      const dueNs = Number(m.logTime - t0) / pace;
      const aheadMs = (dueNs - Number(process.hrtime.bigint() - wall0)) / 1e6;
      if (aheadMs > 1) await sleep(aheadMs);
    }
    await send(encodeSample(m.channelId, m.sequence, m.logTime, m.publishTime, Buffer.from(m.data)));
    n++;
  }
  child.stdin.end();
  const code = await exited;
  await handle.close();
  process.stderr.write(`replay: ${n} sample(s) sent from ${opts.file}\n`);
  process.exit(code);
}

main().catch((e) => {
  process.stderr.write(`replay: ${e.message || e}\n`);
  process.exit(1);
});
