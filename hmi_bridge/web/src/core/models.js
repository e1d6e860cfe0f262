// Plain models behind the panels: alert ordering and new-alert detection, robot
// attention, virtual-list windows, travelled paths and chart series.

import { AlertState, Attention, Severity } from "./enums.js";

/** builtin_interfaces Time_ (ROS 2 DDS names: sec_, nanosec_) to seconds. */
export function seconds(t) {
  return t ? Number(t.sec_) + Number(t.nanosec_) * 1e-9 : 0;
}

/** Open alerts (raised or acknowledged), most severe first, unacknowledged first, newest first. */
export function openAlertsSorted(alerts) {
  const open = [];
  for (const a of alerts) if (a.state !== AlertState.RESOLVED) open.push(a);
  open.sort((a, b) =>
    b.severity - a.severity ||
    (a.state === AlertState.RAISED ? 0 : 1) - (b.state === AlertState.RAISED ? 0 : 1) ||
    seconds(b.raised_at) - seconds(a.raised_at) ||
    Number(b.alert_id) - Number(a.alert_id));
  return open;
}

/**
 * Remembers which alerts the console has seen so it can cue the operator for
 * new ones only: alerts that exist when the console connects (the durable
 * channel's initial values) are not "new".
 */
export class AlertTracker {
  constructor() {
    this.known = new Map();  // alert id (string) -> Alert_
    this.live = false;
  }

  /** After this, alerts never seen before count as new. */
  goLive() {
    this.live = true;
  }

  /** Stores an Alert_; returns true if it is a newly raised alert the operator should hear about. */
  ingest(alert) {
    const id = String(alert.alert_id);
    const before = this.known.get(id);
    this.known.set(id, alert);
    if (!this.live) return false;
    if (!before) return alert.state !== AlertState.RESOLVED;
    // Escalated severity (operator neglect) deserves a cue too.
    return alert.state !== AlertState.RESOLVED && alert.severity > before.severity;
  }

  /** The robot's most severe open alert, or null. */
  topFor(robotId) {
    let top = null;
    for (const a of this.known.values()) {
      if (a.robot_id !== robotId || a.state === AlertState.RESOLVED) continue;
      if (!top || a.severity > top.severity || (a.severity === top.severity && a.state < top.state)) top = a;
    }
    return top;
  }
}

/** ServiceStateKind_ SERVICE_RUNNING (idl/usar_msgs/launch.idl). */
export const SERVICE_RUNNING = 0;

/**
 * A robot's tab state: the intervention service's attention, refined by what
 * the console knows (controller offline = no status for `staleMs`) and by the
 * launcher's state of its controller process ("controller restarting (2nd time,
 * last exit: signal 9)" while it is not running).
 * Returns {level, message, severity}.
 */
export function tabState(robot, nowMs, staleMs = 2000) {
  const a = robot.attention;
  let level = a ? a.level : Attention.OK;
  let message = a ? a.message : "";
  const severity = a && a.open_alerts > 0 ? a.top_severity : -1;
  const stale = !robot.statusAt || nowMs - robot.statusAt > staleMs;
  const svc = robot.service;
  if (svc && svc.state !== SERVICE_RUNNING && svc.text) {
    level = Attention.OFFLINE;
    message = svc.text;
  } else if (stale && level !== Attention.OFFLINE) {
    level = Attention.OFFLINE;
    message = robot.statusAt ? "no status from the controller" : "waiting for the controller";
  }
  return { level, message, severity };
}

/** CSS class for an attention level and the severity of its top alert. */
export function attentionClass(level, severity) {
  if (level === Attention.OFFLINE) return "att-offline";
  if (level === Attention.NEEDS_ATTENTION) return severity >= Severity.CRITICAL ? "att-critical" : "att-needs";
  if (level === Attention.OPERATOR_IN_CONTROL) return "att-operator";
  return "att-ok";
}

/**
 * Rows of a virtual list to render: [first, last) for a viewport scrolled to
 * `scrollTop` of height `viewport` (px), rows of `rowHeight`, `overscan` rows
 * either side.
 */
export function visibleRange(scrollTop, viewport, rowHeight, count, overscan = 4) {
  const first = Math.max(0, Math.floor(scrollTop / rowHeight) - overscan);
  const last = Math.min(count, Math.ceil((scrollTop + viewport) / rowHeight) + overscan);
  return [first, Math.max(first, last)];
}

/**
 * The path a robot travelled, as it appeared in its status: a point when it
 * moved `minStep` m; beyond `maxPoints` every other point is dropped (so long
 * missions keep their shape at bounded cost).
 */
export class PathTrack {
  constructor(minStep = 0.05, maxPoints = 8192) {
    this.minStep = minStep;
    this.maxPoints = maxPoints;
    this.xy = new Float64Array(2 * maxPoints);
    this.n = 0;
    this.version = 0;
  }

  add(x, y) {
    if (!Number.isFinite(x) || !Number.isFinite(y)) return false;
    if (this.n > 0) {
      const lx = this.xy[2 * this.n - 2];
      const ly = this.xy[2 * this.n - 1];
      if (Math.hypot(x - lx, y - ly) < this.minStep) return false;
    }
    if (this.n === this.maxPoints) {
      const half = this.n >> 1;
      for (let i = 0; i < half; i++) {
        this.xy[2 * i] = this.xy[4 * i];
        this.xy[2 * i + 1] = this.xy[4 * i + 1];
      }
      this.n = half;
    }
    this.xy[2 * this.n] = x;
    this.xy[2 * this.n + 1] = y;
    this.n++;
    this.version++;
    return true;
  }
}

/**
 * Samples for a chart: x (s) and one array per series; beyond `maxPoints`
 * every other sample is dropped.
 */
export class Series {
  constructor(names, maxPoints = 2000) {
    this.names = names;
    this.maxPoints = maxPoints;
    this.x = [];
    this.ys = names.map(() => []);
    this.version = 0;
  }

  push(x, values) {
    if (this.x.length && x <= this.x[this.x.length - 1]) return;
    this.x.push(x);
    values.forEach((v, i) => this.ys[i].push(v));
    if (this.x.length > this.maxPoints) {
      const lastIndex = this.x.length - 1;
      const keep = (_, i) => i % 2 === 0 || i === lastIndex;
      this.x = this.x.filter(keep);
      this.ys = this.ys.map((y) => y.filter(keep));
    }
    this.version++;
  }

  /** [x, ...ys] as uPlot wants it. */
  data() {
    return [this.x, ...this.ys];
  }
}
