// The recorder pipe between the DDS programs (usar_record_dds, usar_replay_dds) and the MCAP
// side: [u32 length of what follows][u8 kind][body], little-endian. The C++ end is
// recorder/core/frames.h; docs/recording.md describes both.
"use strict";

const MAX_FRAME = 256 * 1024 * 1024;

/** Decodes frames from a byte stream fed in pieces of any size. */
class FrameDecoder {
  constructor() {
    this.chunks = [];
    this.size = 0;
  }
  feed(buf) {
    this.chunks.push(buf);
    this.size += buf.length;
  }
  /** The next whole frame ({kind: "hello"|"channel"|"sample"|"instance"|"go", ...}) or null. */
  next() {
    if (this.size < 4) return null;
    if (this.chunks.length > 1) this.chunks = [Buffer.concat(this.chunks)];
    const b = this.chunks[0];
    const len = b.readUInt32LE(0);
    if (len === 0 || len > MAX_FRAME) throw new Error(`recorder pipe: frame length ${len} (allowed 1..${MAX_FRAME})`);
    if (b.length < 4 + len) return null;
    const body = b.subarray(5, 4 + len);
    const kind = String.fromCharCode(b[4]);
    const rest = b.subarray(4 + len);
    this.chunks = rest.length ? [rest] : [];
    this.size = rest.length;
    return parse(kind, body);
  }
}

function str16(body, at) {
  const n = body.readUInt16LE(at);
  return [body.toString("utf8", at + 2, at + 2 + n), at + 2 + n];
}

function parse(kind, body) {
  switch (kind) {
    case "H":
      return { kind: "hello", json: JSON.parse(body.toString("utf8")) };
    case "C": {
      const id = body.readUInt32LE(0);
      let at = 4;
      let topic, type, writer;
      [topic, at] = str16(body, at);
      [type, at] = str16(body, at);
      [writer, at] = str16(body, at);
      return { kind: "channel", id, topic, type, writer };
    }
    case "M":
      return {
        kind: "sample",
        channel: body.readUInt32LE(0),
        sequence: body.readBigUInt64LE(4),
        logTime: body.readBigUInt64LE(12),
        publishTime: body.readBigUInt64LE(20),
        cdr: Buffer.from(body.subarray(28)),
      };
    case "I":
      return { kind: "instance", channel: body.readUInt32LE(0), sequence: body.readBigUInt64LE(4) };
    case "G":
      return { kind: "go" };
    default:
      throw new Error(`recorder pipe: unknown frame kind '${kind}' (allowed: H, C, M, I, G)`);
  }
}

function frame(kind, body) {
  const head = Buffer.alloc(5);
  head.writeUInt32LE(body.length + 1, 0);
  head[4] = kind.charCodeAt(0);
  return Buffer.concat([head, body]);
}

function s16(s) {
  const b = Buffer.from(s, "utf8");
  const n = Buffer.alloc(2);
  n.writeUInt16LE(b.length, 0);
  return Buffer.concat([n, b]);
}

function encodeChannel(id, topic, type, writer = "") {
  const idb = Buffer.alloc(4);
  idb.writeUInt32LE(id, 0);
  return frame("C", Buffer.concat([idb, s16(topic), s16(type), s16(writer)]));
}

function encodeSample(channel, sequence, logTime, publishTime, cdr) {
  const h = Buffer.alloc(28);
  h.writeUInt32LE(channel, 0);
  h.writeBigUInt64LE(BigInt(sequence), 4);
  h.writeBigUInt64LE(BigInt(logTime), 12);
  h.writeBigUInt64LE(BigInt(publishTime), 20);
  return frame("M", Buffer.concat([h, cdr]));
}

function encodeGo() {
  return frame("G", Buffer.alloc(0));
}

module.exports = { FrameDecoder, encodeChannel, encodeSample, encodeGo };
