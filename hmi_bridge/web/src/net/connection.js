// The console's link to the HMI bridge: the Foxglove WebSocket protocol
// (foxglove.websocket.v1) with @foxglove/ws-protocol's client, CDR decoding of
// the omgidl channels with @foxglove/omgidl-serialization, JSON clientPublish
// for operator commands. Reconnects by itself; subscribes to each wanted topic
// whenever the bridge advertises it (also channels added later, e.g. the
// merged map).

import { FoxgloveClient } from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const encoder = new TextEncoder();
const definitionsCache = new Map();

function definitions(schema) {
  let d = definitionsCache.get(schema);
  if (!d) {
    d = parseIDL(schema);
    definitionsCache.set(schema, d);
  }
  return d;
}

function makeDecoder(channel) {
  if (channel.encoding === "cdr" && channel.schemaEncoding === "omgidl") {
    const reader = new MessageReader(channel.schemaName, definitions(channel.schema));
    return (bytes) => reader.readMessage(bytes);
  }
  if (channel.encoding === "json") {
    const dec = new TextDecoder();
    return (bytes) => JSON.parse(dec.decode(bytes));
  }
  return null;
}

export class Connection {
  /**
   * @param {object} o
   * @param {string} o.url ws:// URL of the bridge
   * @param {(state: string, detail: string) => void} [o.onState] "connecting" | "open" | "closed"
   * @param {(status: object) => void} [o.onStatus] Foxglove status messages
   * @param {(t: bigint) => void} [o.onTime]
   */
  constructor({ url, onState = () => {}, onStatus = () => {}, onTime = () => {} }) {
    this.url = url;
    this.onState = onState;
    this.onStatus = onStatus;
    this.onTime = onTime;
    this.wanted = new Map();  // topic -> {onMessage, accept}
    this.client = null;
    this.state = "closed";
    this.channels = new Map();  // topic -> channel
    this.subs = new Map();  // subscription id -> {topic, decode, handler}
    this.subscribedTopics = new Set();
    this.clientChannels = new Map();  // topic -> client channel id
    this.retryMs = 500;
    this.stats = { messages: 0, bytes: 0, skipped: 0, handleMs: 0, decodeErrors: 0, reconnects: 0, perTopic: {} };
    this.stopped = false;
  }

  /**
   * Delivers every message of `topic`, decoded, to onMessage(message, bytes).
   * accept(bytes), if given, runs first on the raw CDR and may skip the decode.
   */
  want(topic, onMessage, accept = null) {
    this.wanted.set(topic, { onMessage, accept });
    if (this.client && this.channels.has(topic)) this.subscribe_(this.channels.get(topic));
  }

  /** True if the bridge advertises `topic` now. */
  has(topic) {
    return this.channels.has(topic);
  }

  start() {
    this.stopped = false;
    this.open_();
  }

  stop() {
    this.stopped = true;
    if (this.client) this.client.close();
  }

  /**
   * Publishes `message` as JSON on a client channel (advertised on first use).
   * Returns null once handed to the socket, or a reason it could not be sent.
   */
  publish(topic, schemaName, message) {
    if (!this.client || this.state !== "open") return "not connected to the HMI bridge";
    try {
      let id = this.clientChannels.get(topic);
      if (id === undefined) {
        id = this.client.advertise({ topic, encoding: "json", schemaName });
        this.clientChannels.set(topic, id);
      }
      this.client.sendMessage(id, encoder.encode(JSON.stringify(message)));
      return null;
    } catch (e) {
      return `could not send: ${e.message || e}`;
    }
  }

  // ------------------------------------------------------------------ internals
  open_() {
    this.setState_("connecting", this.url);
    let ws;
    try {
      ws = new WebSocket(this.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    } catch (e) {
      this.scheduleRetry_(String(e.message || e));
      return;
    }
    const client = new FoxgloveClient({ ws });
    this.client = client;
    this.channels = new Map();
    this.subs = new Map();
    this.subscribedTopics = new Set();
    this.clientChannels = new Map();
    client.on("open", () => {
      this.retryMs = 500;
      this.setState_("open", this.url);
    });
    client.on("serverInfo", (info) => (this.serverInfo = info));
    client.on("advertise", (channels) => {
      for (const ch of channels) {
        this.channels.set(ch.topic, ch);
        if (this.wanted.has(ch.topic)) this.subscribe_(ch);
      }
    });
    client.on("unadvertise", (ids) => {
      for (const [topic, ch] of this.channels) {
        if (!ids.includes(ch.id)) continue;
        this.channels.delete(topic);
        this.subscribedTopics.delete(topic);
        for (const [sid, s] of this.subs) if (s.topic === topic) this.subs.delete(sid);
      }
    });
    client.on("message", ({ subscriptionId, data }) => this.onMessage_(subscriptionId, data));
    client.on("status", (s) => this.onStatus(s));
    client.on("time", (t) => this.onTime(t.timestamp));
    client.on("error", () => {});
    client.on("close", (ev) => {
      if (this.client !== client) return;
      this.client = null;
      this.scheduleRetry_(ev && ev.reason ? ev.reason : "connection closed");
    });
  }

  scheduleRetry_(why) {
    this.setState_("closed", why);
    if (this.stopped) return;
    this.stats.reconnects++;
    setTimeout(() => this.open_(), this.retryMs);
    this.retryMs = Math.min(5000, this.retryMs * 2);
  }

  setState_(state, detail) {
    this.state = state;
    this.onState(state, detail);
  }

  subscribe_(channel) {
    if (this.subscribedTopics.has(channel.topic)) return;
    const decode = makeDecoder(channel);
    if (!decode) return;
    const w = this.wanted.get(channel.topic);
    const id = this.client.subscribe(channel.id);
    this.subs.set(id, { topic: channel.topic, decode, w });
    this.subscribedTopics.add(channel.topic);
    this.stats.perTopic[channel.topic] ??= { messages: 0, bytes: 0, decoded: 0 };
  }

  onMessage_(subscriptionId, data) {
    const s = this.subs.get(subscriptionId);
    if (!s) return;
    const t0 = performance.now();
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    const pt = this.stats.perTopic[s.topic];
    this.stats.messages++;
    this.stats.bytes += bytes.byteLength;
    pt.messages++;
    pt.bytes += bytes.byteLength;
    if (s.w.accept && !s.w.accept(bytes)) {
      this.stats.skipped++;
      this.stats.handleMs += performance.now() - t0;
      return;
    }
    let msg;
    try {
      msg = s.decode(bytes);
    } catch (e) {
      this.stats.decodeErrors++;
      if (this.stats.decodeErrors < 10) console.error(`cannot decode a message on ${s.topic}`, e);
      return;
    }
    pt.decoded++;
    try {
      s.w.onMessage(msg, bytes);
    } catch (e) {
      console.error(`handling a message on ${s.topic} failed`, e);
    }
    this.stats.handleMs += performance.now() - t0;
  }
}
