// Operator commands: building them (docs/operator-api.md), giving each a
// unique id, and matching the bridge's one reply per command so the console
// can say, for every command, whether it was accepted or why it was refused.
// No DOM and no socket here: `send` is injected, so node tests drive it directly.

import { MODE_IDL, VICTIM_LABEL_IDL, ReplyStatus } from "./enums.js";

export const TOPICS = Object.freeze({
  select: "rt/usar/operator/select",
  joystick: "rt/usar/operator/joystick",
  waypoint: "rt/usar/operator/waypoints",
  behaviour: "rt/usar/operator/behaviour",
  mode: "rt/usar/operator/mode",
  estop: "rt/usar/operator/estop",
  label: "rt/usar/operator/label",
  alert: "rt/usar/operator/alert",
});

/** DDS type names of the operator topics (advertised with the client channels). */
export const SCHEMAS = Object.freeze({
  select: "usar_msgs::msg::dds_::SelectRobot_",
  joystick: "usar_msgs::msg::dds_::JoystickCommand_",
  waypoint: "usar_msgs::msg::dds_::WaypointCommand_",
  behaviour: "usar_msgs::msg::dds_::BehaviourCommand_",
  mode: "usar_msgs::msg::dds_::ModeCommand_",
  estop: "usar_msgs::msg::dds_::EmergencyStop_",
  label: "usar_msgs::msg::dds_::VictimLabelCommand_",
  alert: "usar_msgs::msg::dds_::AlertCommand_",
});

const LOG_LIMIT = 200;

function joystickSummary(e) {
  return `joystick ${e.robot} ${e.last}: ${e.sent} sent, ${e.accepted} accepted` +
    (e.rejected ? `, ${e.rejected} refused` : "");
}

function fmt(v) {
  return Number.isFinite(v) ? String(Math.round(v * 100) / 100) : String(v);
}

/**
 * Sends operator commands and tracks their replies.
 * Entries move pending -> accepted | rejected; "no reply" after `replyTimeoutMs`
 * (a reply that still comes later replaces it).
 */
export class CommandCenter {
  /**
   * @param {object} o
   * @param {string} o.operatorId
   * @param {(topic: string, message: object) => (string|null)} o.send  returns an error text, or null once sent
   * @param {() => number} [o.now] ms clock
   * @param {number} [o.replyTimeoutMs]
   * @param {string} [o.idPrefix] unique per page load, so two tabs of one operator never reuse an id
   */
  constructor({ operatorId, send, now = () => Date.now(), replyTimeoutMs = 5000, idPrefix }) {
    this.operatorId = operatorId;
    this.send_ = send;
    this.now_ = now;
    this.replyTimeoutMs = replyTimeoutMs;
    this.prefix = idPrefix ?? `c${Math.floor(Math.random() * 36 ** 6).toString(36)}`;
    this.counter_ = 0;
    /** @type {Map<string, object>} command id -> the log entry it reports to */
    this.pending_ = new Map();
    /** Newest last; joystick messages of one deflection share one entry. */
    this.log = [];
    this.version = 0;
    this.listeners_ = new Set();
    this.joystickEntry_ = null;
  }

  /** Calls fn(entry) whenever an entry completes (accepted, rejected, no reply). Returns an unsubscribe function. */
  onComplete(fn) {
    this.listeners_.add(fn);
    return () => this.listeners_.delete(fn);
  }

  nextId() {
    return `${this.prefix}-${++this.counter_}`;
  }

  // ------------------------------------------------------------------ builders
  select(robotId) {
    return this.issue_("select", { robot_id: robotId }, `select ${robotId}`, robotId);
  }

  /** forward, left in [-1, 1] within the unit disc; released = the operator let go. */
  joystick(robotId, forward, left, released = false) {
    const msg = { robot_id: robotId, forward, left, released };
    const id = this.nextId();
    const full = { command_id: id, operator_id: this.operatorId, ...msg };
    let entry = this.joystickEntry_;
    if (!entry || entry.closed || entry.robot !== robotId) {
      entry = this.newEntry_("joystick", `joystick ${robotId}`, robotId);
      entry.sent = 0;
      entry.accepted = 0;
      entry.rejected = 0;
      entry.open = 0;
      this.joystickEntry_ = entry;
      this.append_(entry);
    }
    if (released) entry.closed = true;
    const err = this.send_(TOPICS.joystick, full);
    entry.sent++;
    entry.last = released ? "released" : `(${fmt(forward)}, ${fmt(left)})`;
    entry.summary = joystickSummary(entry);
    if (err) {
      entry.rejected++;
      entry.reason = err;
      entry.state = "rejected";
      this.changed_();
      this.complete_(entry);
      return entry;
    }
    entry.open++;
    this.pending_.set(id, { entry, sentAt: this.now_() });
    this.changed_();
    return entry;
  }

  waypointAdd(robotId, points) {
    const text = points.map((p) => `(${fmt(p.x)}, ${fmt(p.y)})`).join(" ");
    return this.issue_("waypoint", { robot_id: robotId, action: "WAYPOINT_ADD", points, gain: 0 },
      `waypoint ${robotId} ${text}`, robotId);
  }
  waypointClear(robotId) {
    return this.issue_("waypoint", { robot_id: robotId, action: "WAYPOINT_CLEAR", points: [], gain: 0 },
      `clear waypoints ${robotId}`, robotId);
  }
  waypointGain(robotId, gain) {
    return this.issue_("waypoint", { robot_id: robotId, action: "WAYPOINT_SET_GAIN", points: [], gain },
      `waypoint gain ${robotId} = ${fmt(gain)}`, robotId);
  }

  /** action: SWITCH, ADD, REMOVE, ADD_SCHEMA, REMOVE_SCHEMA, SET_PARAM, SAVE, LOAD. */
  behaviour(robotId, action, fields = {}) {
    const msg = { robot_id: robotId, action: `BEHAVIOUR_${action}`, behaviour: "", schema: "", schema_type: "", param: "",
      value: 0, document: "", ...fields };
    let what = `${action.toLowerCase()}`;
    if (msg.behaviour) what += ` ${msg.behaviour}`;
    if (msg.schema) what += `/${msg.schema}`;
    if (msg.schema_type) what += ` (${msg.schema_type})`;
    if (action === "SET_PARAM") what += ` ${msg.param} = ${fmt(msg.value)}`;
    return this.issue_("behaviour", msg, `behaviour ${robotId}: ${what}`, robotId);
  }

  /** mode: a Mode value (number). */
  mode(robotId, mode) {
    return this.issue_("mode", { robot_id: robotId, action: "MODE_ACTION_SET_MODE", mode: MODE_IDL[mode],
      autonomy_weight: 0, override_on: false }, `mode ${robotId} = ${MODE_IDL[mode]}`, robotId);
  }
  weight(robotId, w) {
    return this.issue_("mode", { robot_id: robotId, action: "MODE_ACTION_SET_WEIGHT", mode: "MODE_AUTONOMOUS",
      autonomy_weight: w, override_on: false }, `autonomy weight ${robotId} = ${fmt(w)}`, robotId);
  }
  override(robotId, on) {
    return this.issue_("mode", { robot_id: robotId, action: "MODE_ACTION_SET_OVERRIDE", mode: "MODE_AUTONOMOUS",
      autonomy_weight: 0, override_on: on }, `override ${robotId} ${on ? "on" : "off"}`, robotId);
  }

  /** robotId "*" = every robot. */
  estop(robotId, engage) {
    const who = robotId === "*" ? "ALL robots" : robotId;
    return this.issue_("estop", { robot_id: robotId, action: engage ? "STOP_ENGAGE" : "STOP_RELEASE" },
      `${engage ? "EMERGENCY STOP" : "release stop"} ${who}`, robotId);
  }

  /** label: a VictimLabel value (REAL or NEGATIVE). */
  label(victimId, label) {
    return this.issue_("label", { victim_id: victimId, label: VICTIM_LABEL_IDL[label] },
      `label victim ${victimId} ${VICTIM_LABEL_IDL[label]}`, "");
  }

  /** action: "ACKNOWLEDGE" or "RESOLVE". */
  alert(alertId, action, note = "") {
    return this.issue_("alert", { alert_id: Number(alertId), action: `ALERT_${action}`, note },
      `${action.toLowerCase()} alert ${alertId}`, "");
  }

  // ------------------------------------------------------------------ replies
  /** Feeds a decoded CommandReply_; replies to other operators are ignored. Returns true if it was ours. */
  onReply(reply) {
    if (reply.operator_id !== this.operatorId) return false;
    const p = this.pending_.get(reply.command_id);
    if (!p) return false;
    this.pending_.delete(reply.command_id);
    const e = p.entry;
    const accepted = reply.status === ReplyStatus.ACCEPTED;
    if (e.kind === "joystick") {
      e.open--;
      if (accepted) e.accepted++;
      else {
        e.rejected++;
        e.reason = reply.reason;
      }
      e.state = e.rejected > 0 ? "rejected" : e.open > 0 && !e.closed ? "pending" : "accepted";
      e.summary = joystickSummary(e);
      e.doneAt = this.now_();
      this.changed_();
      if (!accepted && e.rejected === 1) this.complete_(e);
      return true;
    }
    e.state = accepted ? "accepted" : "rejected";
    e.reason = reply.reason;
    e.detail = reply.detail;
    e.doneAt = this.now_();
    this.changed_();
    this.complete_(e);
    return true;
  }

  /** Marks commands without a reply after replyTimeoutMs. Call periodically. */
  expire() {
    const now = this.now_();
    for (const p of this.pending_.values()) {
      if (now - p.sentAt < this.replyTimeoutMs) continue;
      const e = p.entry;
      if (e.kind === "joystick") {
        // Keep waiting for the reply of the deflection's commands, but say so once.
        if (e.state !== "no reply") {
          e.state = "no reply";
          e.reason = `no reply within ${this.replyTimeoutMs / 1000} s`;
          this.changed_();
        }
        continue;
      }
      if (e.state === "pending") {
        e.state = "no reply";
        e.reason = `no reply within ${this.replyTimeoutMs / 1000} s (still waiting)`;
        this.changed_();
        this.complete_(e);
      }
    }
  }

  /** Number of commands still waiting for a reply. */
  pendingCount() {
    return this.pending_.size;
  }

  // ------------------------------------------------------------------ internals
  newEntry_(kind, summary, robot) {
    let resolve;
    const done = new Promise((r) => (resolve = r));
    return { kind, summary, robot, state: "pending", reason: "", detail: "", sentAt: this.now_(), doneAt: 0, done,
      resolve_: resolve, seq: this.counter_ };
  }

  issue_(kind, fields, summary, robot) {
    const id = this.nextId();
    const msg = { command_id: id, operator_id: this.operatorId, ...fields };
    const entry = this.newEntry_(kind, summary, robot);
    entry.id = id;
    entry.message = msg;
    this.append_(entry);
    const err = this.send_(TOPICS[kind], msg);
    if (err) {
      entry.state = "rejected";
      entry.reason = err;
      entry.doneAt = this.now_();
      this.changed_();
      this.complete_(entry);
      return entry;
    }
    this.pending_.set(id, { entry, sentAt: this.now_() });
    this.changed_();
    return entry;
  }

  append_(entry) {
    this.log.push(entry);
    if (this.log.length > LOG_LIMIT) this.log.splice(0, this.log.length - LOG_LIMIT);
  }

  complete_(entry) {
    entry.resolve_(entry);
    for (const fn of this.listeners_) fn(entry);
  }

  changed_() {
    this.version++;
  }
}
