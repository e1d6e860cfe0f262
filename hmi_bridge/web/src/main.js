// The operator console: wires the bridge connection, the store, the command
// centre and the panels, and runs one render loop. Served by the HMI bridge
// from the build tree (no build server, no network at run time).

import "uplot/dist/uPlot.min.css";
import "./styles.css";

import { Connection } from "./net/connection.js";
import { Store } from "./core/store.js";
import { CommandCenter, SCHEMAS, TOPICS } from "./core/commands.js";
import { peekKeyString } from "./core/cdr_peek.js";
import { Attention, SEVERITY_LABEL } from "./core/enums.js";
import { openAlertsSorted, tabState } from "./core/models.js";
import { Scheduler } from "./ui/scheduler.js";
import { RobotTabs } from "./ui/robot_tabs.js";
import { AlertsPanel } from "./ui/alerts_panel.js";
import { AlertSound } from "./ui/sound.js";
import { MapPanel } from "./ui/map_panel.js";
import { VisionPanel } from "./ui/vision_panel.js";
import { JoystickPad } from "./ui/joystick_pad.js";
import { ControlPanel } from "./ui/control_panel.js";
import { BehaviourPanel } from "./ui/behaviour_panel.js";
import { CommandLog, Toasts } from "./ui/command_log.js";
import { ChartsPanel } from "./ui/charts_panel.js";
import { Keyboard, helpContent } from "./ui/keyboard.js";
import { StatusBar } from "./ui/status_bar.js";

const SCHEMA_OF_TOPIC = Object.fromEntries(Object.entries(TOPICS).map(([k, t]) => [t, SCHEMAS[k]]));

async function loadConfig() {
  try {
    const r = await fetch("/api/config.json", { cache: "no-store" });
    if (r.status === 401) {
      location.assign("/login.html");  // the bridge authenticates operators: log in first
      return new Promise(() => {});
    }
    if (r.ok) return await r.json();
  } catch {
    // Served from elsewhere (file, dev server): defaults below, ?ws= names the bridge.
  }
  return { profile: "?", robots: [], ws_path: "/ws" };
}

function operatorId(config) {
  if (config.operator_id) return config.operator_id;  // authenticated: the bridge says who we are
  const q = new URLSearchParams(location.search).get("operator");
  if (q) {
    localStorage.setItem("usar.operator", q);
    return q;
  }
  return localStorage.getItem("usar.operator") || "operator";
}

function wsUrl(config) {
  const q = new URLSearchParams(location.search).get("ws");
  if (q) return q;
  const proto = location.protocol === "https:" ? "wss" : "ws";
  return `${proto}://${location.host}${config.ws_path || "/ws"}`;
}

async function main() {
  const config = await loadConfig();
  config.operatorId = operatorId(config);
  const store = new Store(config);
  const scheduler = new Scheduler();
  const toasts = new Toasts();
  const toast = (t) => toasts.show(t);
  const sound = new AlertSound();

  let conn = null;
  const commands = new CommandCenter({
    operatorId: config.operatorId,
    send: (topic, msg) => (conn ? conn.publish(topic, SCHEMA_OF_TOPIC[topic], msg) : "not connected to the HMI bridge"),
  });

  let map = null;
  let tabs = null;
  let joystick = null;
  const selectRobot = (id, { send = true } = {}) => {
    if (!id || !store.robots.has(id)) return;
    const changed = store.controlled !== id;
    store.setControlled(id);
    if (changed && joystick) joystick.releaseAll();
    // Clicking the robot already controlled only refocuses the map (no command, no interaction counted).
    if (send && changed) commands.select(id);
    if (map) map.focusRobot(id);
    if (tabs) {
      const i = tabs.indexOf(id);
      if (i >= 0) tabs.list.reveal(i);
    }
  };

  tabs = new RobotTabs({ store, onSelect: (id) => selectRobot(id) });
  const alerts = new AlertsPanel({ store, commands, onSelectRobot: (id) => selectRobot(id) });
  map = new MapPanel({ store, commands, onSelectRobot: (id) => selectRobot(id), toast });
  const vision = new VisionPanel({ store });
  joystick = new JoystickPad({ store, commands });
  const control = new ControlPanel({ store, commands, joystick });
  const behaviours = new BehaviourPanel({ store, commands, toast });
  const log = new CommandLog({ store, commands, toast });
  const charts = new ChartsPanel({ store });
  const bar = new StatusBar({ store, commands, sound });

  store.onNewAlert = (a) => {
    sound.play(a.severity);
    alerts.flash();
    if (a.robot_id) tabs.flash(a.robot_id);
    toast({ title: `New ${SEVERITY_LABEL[a.severity] ?? ""} alert: ${a.robot_id || "fleet"} ${a.kind}`, text: a.message,
      cls: `sev-${a.severity}`, ms: 9000, onClick: () => selectRobot(a.robot_id) });
  };

  // ------------------------------------------------------------------ the bridge
  let wentLive = false;
  conn = new Connection({
    url: wsUrl(config),
    onState: (state, detail) => {
      bar.setConnection(state, detail);
      if (state === "open" && !wentLive) {
        wentLive = true;
        // Alerts already open when we connect arrive first (durable channel): not "new".
        setTimeout(() => store.alerts.goLive(), 1500);
      }
    },
    onStatus: (s) => {
      // Refusals of our own commands come back as replies too; show the others.
      if (!s.message.includes(`'${commands.prefix}-`)) toast({ title: "Bridge", text: s.message, cls: s.level >= 1 ? "rejected" : "" });
    },
  });
  const isControlled = (bytes) => peekKeyString(bytes) === store.controlled;
  conn.want("rt/usar/clock", (m) => store.onClock(m));
  conn.want("rt/usar/world", (m) => store.onWorld(m));
  conn.want("rt/usar/status", (m) => store.onStatus(m, Date.now()));
  conn.want("rt/usar/sensors", (m) => store.onSensors(m, Date.now()), isControlled);
  conn.want("rt/usar/sim_robot_state", (m) => store.onSimState(m), isControlled);
  conn.want("rt/usar/alerts", (m) => store.onAlert(m));
  conn.want("rt/usar/attention", (m) => store.onAttention(m));
  conn.want("rt/usar/behaviours", (m) => store.onBehaviours(m));
  conn.want("rt/usar/victim_registry", (m) => store.onVictim(m));
  conn.want("rt/usar/fleet", (m) => store.onFleet(m));
  conn.want("rt/usar/interactions", (m) => store.onInteractions(m));
  conn.want("rt/usar/operator/replies", (m) => commands.onReply(m));
  conn.want("rt/usar/merged_map", (m) => store.onMapUpdate(m));
  conn.want("rt/usar/searched_area", (m) => store.onSearchedUpdate(m));
  conn.want("rt/usar/launch/services", (m) => store.onService(m));
  conn.start();

  // ------------------------------------------------------------------ keyboard
  const help = document.getElementById("help");
  const toggleHelp = () => {
    help.hidden = !help.hidden;
    if (!help.hidden) help.replaceChildren(helpContent());
  };
  help.addEventListener("click", () => (help.hidden = true));
  document.getElementById("help-button").addEventListener("click", toggleHelp);
  const estopAll = () => commands.estop("*", true);
  document.getElementById("estop-all").addEventListener("click", estopAll);
  document.getElementById("release-all").addEventListener("click", () => commands.estop("*", false));
  new Keyboard({
    estopAll,
    joystickKeys: (held, fine) => joystick.setKeys(held, fine),
    selectIndex: (i) => selectRobot(tabs.order()[i]),
    selectStep: (d) => {
      const order = tabs.order();
      if (!order.length) return;
      const i = order.indexOf(store.controlled);
      selectRobot(order[(i + d + order.length) % order.length]);
    },
    nextAttention: () => {
      const now = Date.now();
      const top = openAlertsSorted(store.alerts.known.values()).find((a) => a.robot_id && a.robot_id !== store.controlled);
      if (top) return selectRobot(top.robot_id);
      const needing = store.robotIds.find((id) => id !== store.controlled &&
        tabState(store.robots.get(id), now).level === Attention.NEEDS_ATTENTION);
      if (needing) selectRobot(needing);
    },
    ackTop: () => {
      const a = store.controlled && store.alerts.topFor(store.controlled);
      if (a && a.state === 0) commands.alert(a.alert_id, "ACKNOWLEDGE");
    },
    clearWaypoints: () => store.controlled && commands.waypointClear(store.controlled),
    toggleFollow: () => map.setFollow(!map.follow),
    fit: () => map.fitArena(),
    zoom: (f) => map.zoom(f),
    layers: () => map.toggleLayersMenu(),
    mute: () => bar.toggleMute(),
    popupKey: (k) => map.popupKey(k),
    closeAll: () => {
      map.closePopup();
      help.hidden = true;
      document.getElementById("layers-menu").hidden = true;
    },
    help: toggleHelp,
  });

  // ------------------------------------------------------------------ rendering
  scheduler.every("map", 33, (now) => map.render(now));
  scheduler.every("vision", 50, () => vision.render());
  scheduler.every("tabs", 150, (now) => tabs.render(now));
  scheduler.every("alerts", 200, (now) => alerts.render(now));
  scheduler.every("control", 150, () => control.render());
  scheduler.every("behaviours", 250, () => behaviours.render());
  scheduler.every("log", 200, () => log.render());
  scheduler.every("charts", 1000, () => charts.render());
  scheduler.every("bar", 250, () => bar.render());
  scheduler.start();
  setInterval(() => commands.expire(), 500);

  let longTasks = 0;
  let longTaskMs = 0;
  try {
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) {
        longTasks++;
        longTaskMs += e.duration;
      }
    }).observe({ type: "longtask", buffered: true });
  } catch {
    // not supported: long tasks are not counted
  }

  // For operators' tools, debugging and the browser tests: read-only views and the panel objects.
  window.usarConsole = {
    store, commands, conn, map, tabs, alerts, joystick, vision, scheduler, sound, selectRobot,
    stats: () => ({ ...scheduler.stats(), map: { ...map.stats, ...store.map.stats }, conn: { ...conn.stats },
      longTasks, longTaskMs, domRobotRows: tabs.list.domRows(), domAlertRows: alerts.list.domRows() }),
    resetStats: () => {
      scheduler.resetStats();
      conn.stats.handleMs = 0;
      conn.stats.messages = 0;
      longTasks = 0;
      longTaskMs = 0;
    },
  };
  document.body.dataset.ready = "1";
}

main().catch((e) => {
  console.error(e);
  document.body.replaceChildren(Object.assign(document.createElement("pre"), { textContent: `console failed: ${e.stack || e}` }));
});
