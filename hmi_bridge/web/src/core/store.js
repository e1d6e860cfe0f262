// Everything the console knows, fed by decoded bridge messages. Panels read it
// and compare version counters to decide whether to redraw; nothing here
// touches the DOM.

import { OccupancyMap } from "./occupancy.js";
import { SearchedArea } from "./searched.js";
import { AlertTracker, PathTrack, Series, seconds } from "./models.js";

function naturalCompare(a, b) {
  return a.localeCompare(b, undefined, { numeric: true });
}

export class Store {
  /** @param {object} config /api/config.json */
  constructor(config) {
    this.config = config;
    this.robots = new Map();
    this.robotIds = [];
    this.controlled = null;
    this.clock = null;
    this.world = null;
    this.fleet = null;
    this.alerts = new AlertTracker();
    this.victims = new Map();  // victim id -> VictimRecord_
    this.interactions = new Map();  // operator id -> InteractionCounts_
    this.map = new OccupancyMap();
    this.searched = new SearchedArea();
    this.series = new Series(["interactions", "refused", "mapped (ever)", "mapped (now)"]);
    this.lastSampleSec = -Infinity;
    this.sampleEverySec = 2;
    this.v = { robots: 0, status: 0, attention: 0, alerts: 0, victims: 0, behaviours: 0, interactions: 0, sensors: 0,
      world: 0, clock: 0, controlled: 0, sim: 0 };
    this.onNewAlert = () => {};
    for (const id of config.robots || []) this.robot(id);
  }

  /** The robot entry for `id`, created on first mention. */
  robot(id) {
    let r = this.robots.get(id);
    if (!r) {
      r = { id, status: null, statusAt: 0, attention: null, fleet: null, behaviours: null, sensors: null, sensorsAt: 0,
        sim: null, info: null, service: null, path: new PathTrack() };
      this.robots.set(id, r);
      this.robotIds.push(id);
      this.robotIds.sort(naturalCompare);
      this.v.robots++;
    }
    return r;
  }

  setControlled(id) {
    if (this.controlled === id) return;
    this.controlled = id;
    this.v.controlled++;
  }

  controlledRobot() {
    return this.controlled ? this.robots.get(this.controlled) ?? null : null;
  }

  // ------------------------------------------------------------------ ingest
  onStatus(s, nowMs) {
    const r = this.robot(s.robot_id);
    r.status = s;
    r.statusAt = nowMs;
    r.path.add(s.pose.x, s.pose.y);
    this.v.status++;
  }

  onSensors(f, nowMs) {
    const r = this.robot(f.robot_id);
    r.sensors = f;
    r.sensorsAt = nowMs;
    this.v.sensors++;
  }

  onSimState(m) {
    this.robot(m.robot_id).sim = m;
    this.v.sim++;
  }

  onAttention(a) {
    this.robot(a.robot_id).attention = a;
    this.v.attention++;
  }

  /** The launcher's state of a process (rt/usar/launch/services): kept on the robots it hosts. */
  onService(m) {
    for (const id of m.robots) this.robot(id).service = m;
    this.v.attention++;
  }

  onBehaviours(b) {
    this.robot(b.robot_id).behaviours = b;
    this.v.behaviours++;
  }

  onAlert(a) {
    const isNew = this.alerts.ingest(a);
    if (a.robot_id) this.robot(a.robot_id);
    this.v.alerts++;
    if (isNew) this.onNewAlert(a);
  }

  onVictim(v) {
    this.victims.set(v.victim_id, v);
    this.v.victims++;
  }

  onFleet(f) {
    this.fleet = f;
    for (const fr of f.robots) this.robot(fr.robot_id).fleet = fr;
    this.v.attention++;
  }

  onWorld(w) {
    this.world = w;
    for (const ri of w.robots) this.robot(ri.robot_id).info = ri;
    this.v.world++;
  }

  onInteractions(c) {
    this.interactions.set(c.operator_id, c);
    this.v.interactions++;
  }

  onMapUpdate(u) {
    this.map.apply(u);
  }

  onSearchedUpdate(u) {
    this.searched.apply(u);
  }

  onClock(c) {
    this.clock = c;
    this.map.advance(c.tick);
    this.v.clock++;
    const t = seconds(c.stamp);
    if (t - this.lastSampleSec >= this.sampleEverySec) {
      this.lastSampleSec = t;
      this.sample(t);
    }
  }

  /** Adds a chart sample at sim time t (s): this operator's interactions and the mapped area. */
  sample(t) {
    const mine = this.interactions.get(this.config.operatorId);
    this.series.push(t, [mine ? Number(mine.total) : 0, mine ? Number(mine.rejected) : 0, this.map.everShownArea(),
      this.map.visibleArea()]);
  }

  /** Sim time now, s (0 before the first clock message). */
  simTime() {
    return this.clock ? seconds(this.clock.stamp) : 0;
  }

  /** Camera field of view of a robot (rad): its RobotInfo_, else the profile's. */
  cameraFov(id) {
    const r = this.robots.get(id);
    if (r && r.info && r.info.camera_fov > 0) return r.info.camera_fov;
    return this.config.camera_fov_rad || Math.PI / 3;
  }

  robotSize(id) {
    const r = this.robots.get(id);
    if (r && r.info && r.info.size > 0) return r.info.size;
    return this.config.robot_size_m || 0.4;
  }
}
