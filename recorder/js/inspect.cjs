// Opens a recording with @mcap/core and checks it as a Foxglove user's tools would: every
// channel has a schema, so does every topic the recorder read (usar.recording metadata), every `cdr` message decodes with @foxglove/omgidl-serialization against
// its `omgidl` schema, every json message parses; per DDS writer, counts samples and sequence
// gaps (a change without data, recorded in the usar.recording metadata, is not a gap) and the
// serialized bytes of its DDS samples (cdr_bytes: CDR with its encapsulation, as received).
// Prints one JSON summary; --dump FILE writes one JSON line per DDS sample (topic, writer,
// sequence, log time, the CDR bytes in hex and the decoded message), for tests.
//
//   node inspect.cjs FILE.mcap [--dump OUT.jsonl]
"use strict";
const fs = require("fs");
const { McapIndexedReader } = require("@mcap/core");
const { FileHandleReadable } = require("@mcap/nodejs");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

const plain = (_k, v) => (typeof v === "bigint" ? v.toString() : ArrayBuffer.isView(v) ? Array.from(v) : v);

async function main() {
  const [file, ...rest] = process.argv.slice(2);
  if (!file) throw new Error("usage: node inspect.cjs FILE.mcap [--dump OUT.jsonl]");
  const dumpPath = rest[0] === "--dump" ? rest[1] : "";
  const dump = dumpPath ? fs.openSync(dumpPath, "w") : null;
  const handle = await fs.promises.open(file, "r");
  const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle) });
  const parsed = new Map();
  const readers = new Map(); // channel id -> decode(bytes)
  const problems = [];
  const topics = {};
  for (const ch of reader.channelsById.values()) {
    const schema = reader.schemasById.get(ch.schemaId);
    if (!schema) {
      problems.push(`channel ${ch.topic} has no schema`);
      continue;
    }
    topics[ch.topic] = topics[ch.topic] || { schema: schema.name, encoding: schema.encoding, messages: 0, writers: 0, gaps: 0, cdr_bytes: 0 };
    if (ch.messageEncoding === "cdr") {
      topics[ch.topic].writers++;
      const text = Buffer.from(schema.data).toString("utf8");
      if (!parsed.has(text)) parsed.set(text, parseIDL(text));
      const r = new MessageReader(schema.name, parsed.get(text));
      readers.set(ch.id, (b) => r.readMessage(b));
    } else {
      readers.set(ch.id, (b) => JSON.parse(Buffer.from(b).toString("utf8")));
    }
  }
  let changes = {};
  let recordedTypes = {};
  for await (const m of reader.readMetadata({ name: "usar.recording" })) {
    changes = JSON.parse(m.metadata.get("channels") || "{}");
    recordedTypes = JSON.parse(m.metadata.get("topics") || "{}");
  }
  // Every topic the recorder read has its type's schema in the file, samples or not.
  const schemaNames = new Set([...reader.schemasById.values()].map((s) => s.name));
  for (const [topic, type] of Object.entries(recordedTypes))
    if (!schemaNames.has(type)) problems.push(`topic ${topic}: no schema ${type}`);

  const seqs = new Map(); // channel id -> sequence numbers seen
  let total = 0;
  let minT = null;
  let maxT = null;
  for await (const m of reader.readMessages()) {
    const ch = reader.channelsById.get(m.channelId);
    total++;
    if (minT === null || m.logTime < minT) minT = m.logTime;
    if (maxT === null || m.logTime > maxT) maxT = m.logTime;
    let decoded;
    try {
      decoded = readers.get(m.channelId)(m.data);
    } catch (e) {
      problems.push(`${ch.topic} message ${m.sequence}: ${e.message}`);
      continue;
    }
    topics[ch.topic].messages++;
    if (ch.messageEncoding !== "cdr") continue;
    topics[ch.topic].cdr_bytes += m.data.byteLength;
    if (!seqs.has(m.channelId)) seqs.set(m.channelId, []);
    seqs.get(m.channelId).push(m.sequence);
    if (dump) {
      const line = {
        topic: ch.topic,
        writer: ch.metadata.get("dds_writer"),
        sequence: m.sequence,
        log_time: m.logTime.toString(),
        cdr_hex: Buffer.from(m.data).toString("hex"),
        message: decoded,
      };
      fs.writeSync(dump, JSON.stringify(line, plain) + "\n");
    }
  }
  for (const [id, list] of seqs) {
    const ch = reader.channelsById.get(id);
    list.sort((a, b) => a - b);
    const span = list[list.length - 1] - list[0] + 1;
    const known = changes[`${ch.topic} ${ch.metadata.get("dds_writer")}`] || { instance_changes: 0 };
    topics[ch.topic].gaps += Math.max(0, span - list.length - known.instance_changes);
    // > 1: the recorder matched this writer after its first samples (volatile ones are then not
    // in the file) or the writer's history no longer held them.
    topics[ch.topic].first_sequence = Math.max(topics[ch.topic].first_sequence || 0, list[0]);
  }
  if (dump) fs.closeSync(dump);
  await handle.close();
  const out = {
    file,
    bytes: fs.statSync(file).size,
    messages: total,
    channels: reader.channelsById.size,
    schemas: reader.schemasById.size,
    recorded_topics: Object.keys(recordedTypes).length,
    sim_seconds: minT === null ? 0 : Number(maxT - minT) / 1e9,
    problems,
    topics,
  };
  process.stdout.write(JSON.stringify(out, null, 1) + "\n");
  process.exit(problems.length ? 1 : 0);
}

main().catch((e) => {
  process.stderr.write(`inspect: ${e.message || e}\n`);
  process.exit(1);
});
