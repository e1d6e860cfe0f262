#include "robot_controller/node/controller_node.h"

#include <usar_idl/behaviourPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/mapPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <optional>
#include <unordered_map>

#include "common/core/log.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "common/dds/perception_convert.h"
#include "common/lockstep/node/progress_topics.h"
#include "common/lockstep/progress_gate.h"
#include "common/lockstep/protocol.h"
#include "common/lockstep/tick_delay.h"
#include "system/node/node_main.h"
#include "robot_controller/config/behaviour_yaml.h"
#include "robot_controller/core/controller.h"
#include "robot_controller/core/publish_schedule.h"
#include "robot_controller/core/start_hold.h"
#include "robot_controller/node/controller_convert.h"

namespace usar::controller {

namespace msg = usar_msgs::msg::dds_;
using Clock = std::chrono::steady_clock;

// Threads: Fast DDS's listener threads only set a flag and notify (on_data_ready,
// deadline missed); the one control thread takes every sample itself, applies
// operator commands between ticks and runs the ticks, so the cores are touched
// by one thread and no lock is ever held by a DDS callback for longer than a
// flag write.
struct ControllerNode::Impl {
  struct Robot {
    Robot(const std::string& robot_id, std::size_t i, std::size_t count, const ControllerConfig& cfg)
        : id(robot_id),
          config(cfg),
          core(std::make_unique<RobotController>(robot_id, cfg)),
          schedule(cfg, i, count) {}
    std::string id;
    const ControllerConfig& config;
    std::unique_ptr<RobotController> core;
    PublishSchedule schedule;  ///< which outputs a tick publishes
    double arena_w = 0.0, arena_h = 0.0;  ///< the last announced arena
    ArenaWait arena_wait;                 ///< lockstep start: tick 0 waits for the arena
    std::optional<msg::SensorFrame_> held_start_frame;  ///< lockstep start: the unanswered tick-0 frame
    bool has_tick = false;
    Tick last_tick = 0;
    SimTime last_stamp;
    Clock::time_point last_frame_wall = Clock::now();
    bool stale = false;
    Clock::time_point last_stale_publish;
    std::uint64_t ticks = 0;
    std::uint32_t map_seq = 0;
    std::uint32_t published_revision = 0;
    msg::VelocityCommand_ cmd;
    msg::RobotStatus_ status;
    msg::MapUpdate_ map_update;
    msg::VictimCandidates_ candidates;
    msg::BehaviourSet_ behaviour_set;
  };

  const Profile& profile;
  const bool lockstep;
  // Lockstep: the shared victim registry applies this many ticks after the bridge decided each
  // entry, not on arrival, so every run of a trial sees it at the same tick (await_registry()).
  static constexpr Tick kRegistryDelayTicks = lockstep::kRegistryDelayTicks;
  lockstep::TickDelay<RegistryEntry> registry_delay{kRegistryDelayTicks};
  // Lockstep: what has arrived of the bridge's registry decisions (await_registry()).
  lockstep::ProgressGate registry_gate;
  std::uint64_t registry_waits = 0, registry_wait_timeouts = 0;
  int registry_wait_run_timeouts = 0;  ///< this simulation run's (kRegistryWaitGiveUp ends the waiting)
  BridgeWait bridge_wait;  ///< lockstep start: tick 0 waits for the bridge
  std::vector<std::unique_ptr<Robot>> robots;
  std::unordered_map<std::string, Robot*> by_id;
  dds::Participant participant;
  dds::Writer<msg::VelocityCommand_PubSubType> cmd_writer{participant, dds::topic::kCmdVel};
  dds::Writer<msg::RobotStatus_PubSubType> status_writer{participant, dds::topic::kStatus, status_options()};
  // Map updates and victim candidates are durable in lockstep, candidates with a deeper history
  // (the topic table, common/dds/topics.h): their readers get every one, also any sent before
  // they matched.
  dds::Writer<msg::MapUpdate_PubSubType> map_writer{participant, dds::topic::kMapUpdates, async<msg::MapUpdate_PubSubType>()};
  dds::Writer<msg::VictimCandidates_PubSubType> candidates_writer{participant, dds::topic::kVictimCandidates};
  dds::Writer<msg::BehaviourSet_PubSubType> behaviours_writer{participant, dds::topic::kBehaviours, async<msg::BehaviourSet_PubSubType>()};
  dds::Writer<msg::CommandReply_PubSubType> reply_writer{participant, dds::topic::kRobotReplies};
  std::unique_ptr<dds::Reader<msg::SensorFrame_PubSubType>> sensor_reader;
  std::unique_ptr<dds::Reader<msg::WorldInfo_PubSubType>> world_reader;
  std::unique_ptr<dds::Reader<msg::EmergencyStop_PubSubType>> estop_reader;
  std::unique_ptr<dds::Reader<msg::JoystickCommand_PubSubType>> joystick_reader;
  std::unique_ptr<dds::Reader<msg::WaypointCommand_PubSubType>> waypoint_reader;
  std::unique_ptr<dds::Reader<msg::BehaviourCommand_PubSubType>> behaviour_reader;
  std::unique_ptr<dds::Reader<msg::ModeCommand_PubSubType>> mode_reader;
  std::unique_ptr<dds::Reader<msg::VictimRecord_PubSubType>> registry_reader;
  std::unique_ptr<lockstep::node::RegistryProgressReader> progress_reader;

  std::mutex wake_mutex;
  std::condition_variable wake;
  bool data_ready = false;
  std::atomic<bool> stopping{false};
  std::atomic<std::uint64_t> deadlines_missed{0};
  std::uint64_t deadlines_reported = 0;
  std::atomic<std::uint64_t> liveliness_lost{0};
  std::uint64_t liveliness_reported = 0;
  std::atomic<bool> sensors_alive{true};
  bool sensors_alive_reported = true;

  // Reused buffers (the steady state allocates nothing of its own).
  msg::SensorFrame_ frame;
  Perception perception;
  msg::EmergencyStop_ estop_msg;
  msg::JoystickCommand_ joystick_msg;
  msg::WaypointCommand_ waypoint_msg;
  msg::BehaviourCommand_ behaviour_msg;
  msg::ModeCommand_ mode_msg;
  msg::VictimRecord_ registry_msg;
  msg::WorldInfo_ world_msg;
  msg::CommandReply_ reply;
  std::vector<std::uint32_t> scratch_cells;
  std::vector<std::int8_t> scratch_values;

  // Large samples (map snapshots, behaviour sets) are sent from Fast DDS's own
  // thread so the control thread never blocks on the network for them.
  template <class PubSubT>
  static typename dds::Writer<PubSubT>::Options async() {
    typename dds::Writer<PubSubT>::Options o;
    o.asynchronous = true;
    return o;
  }

  // The status writer's liveliness (MANUAL_BY_TOPIC, asserted by the loop) is
  // what tells the fleet this controller is alive; if it lapses, the loop stalled.
  dds::Writer<msg::RobotStatus_PubSubType>::Options status_options() {
    dds::Writer<msg::RobotStatus_PubSubType>::Options o;
    o.on_liveliness_lost = [this] { liveliness_lost.fetch_add(1); };
    return o;
  }

  static std::string participant_name(const std::vector<std::string>& ids) {
    return ids.size() == 1 ? "usar_controller_" + ids[0] : "usar_controller_x" + std::to_string(ids.size());
  }

  void notify() {
    {
      std::lock_guard<std::mutex> lock(wake_mutex);
      data_ready = true;
    }
    wake.notify_one();
  }

  template <class PubSubT>
  std::unique_ptr<dds::Reader<PubSubT>> wake_reader(std::string_view topic) {
    typename dds::Reader<PubSubT>::Options o;
    o.on_data_ready = [this] { notify(); };
    return std::make_unique<dds::Reader<PubSubT>>(participant, topic, o);
  }

  Impl(const Profile& p, const std::vector<std::string>& ids)
      : profile(p),
        lockstep(p.sim.clock.mode == sim::ClockMode::kLockstep),
        bridge_wait(p.controller.publish.lockstep_wait_for_bridge),
        participant(p.dds, p.qos, p.time_scale(), participant_name(ids)) {
    for (std::size_t i = 0; i < ids.size(); ++i) {
      robots.push_back(std::make_unique<Robot>(ids[i], i, ids.size(), p.controller));
      by_id[ids[i]] = robots.back().get();
    }
    dds::Reader<msg::SensorFrame_PubSubType>::Options opts;
    opts.on_data_ready = [this] { notify(); };
    // The sensor role's deadline (sim seconds / speed; off in lockstep) is
    // watched by the reader itself: a missed deadline wakes the loop, which stops the robot.
    opts.on_deadline_missed = [this](const auto&) {
      deadlines_missed.fetch_add(1);
      notify();
    };
    // The simulation's sensor writer losing liveliness (the sim died) wakes the loop too.
    opts.on_liveliness_changed = [this](const auto& st) {
      sensors_alive.store(st.alive_count > 0);
      notify();
    };
    opts.keys = ids;  // writer-side key filter: this process receives only its own robots' frames
    sensor_reader = std::make_unique<dds::Reader<msg::SensorFrame_PubSubType>>(participant, dds::topic::kSensors, opts);
    world_reader = wake_reader<msg::WorldInfo_PubSubType>(dds::topic::kWorldInfo);
    estop_reader = wake_reader<msg::EmergencyStop_PubSubType>(dds::topic::kRobotEstop);
    joystick_reader = wake_reader<msg::JoystickCommand_PubSubType>(dds::topic::kRobotJoystick);
    waypoint_reader = wake_reader<msg::WaypointCommand_PubSubType>(dds::topic::kRobotWaypoints);
    behaviour_reader = wake_reader<msg::BehaviourCommand_PubSubType>(dds::topic::kRobotBehaviour);
    mode_reader = wake_reader<msg::ModeCommand_PubSubType>(dds::topic::kRobotMode);
    dds::Reader<msg::VictimRecord_PubSubType>::Options ro;
    ro.on_data_ready = [this] { notify(); };
    // In lockstep every version of a record, not only the newest (the topic table): each applies
    // at its own tick (a victim first seen and labelled moments later are two entries).
    // A disposal has a sequence number too (taken on this thread, in drain_world_and_registry).
    ro.on_instance_gone = [this](const auto& info) { registry_gate.on_record(dds::sequence_of(info)); };
    registry_reader = std::make_unique<dds::Reader<msg::VictimRecord_PubSubType>>(participant, dds::topic::kVictimRegistry, ro);
    lockstep::node::RegistryProgressReader::Options po;
    po.on_data_ready = [this] { notify(); };
    po.on_matched = [this](int) { notify(); };  // the bridge is here: a held first tick goes (holds_start)
    progress_reader = std::make_unique<lockstep::node::RegistryProgressReader>(participant, po);
    for (auto& r : robots) publish_behaviours(*r);
  }

  Robot* find(const std::string& id) {
    auto it = by_id.find(id);
    return it == by_id.end() ? nullptr : it->second;
  }

  // ---- publishing ----

  void publish_behaviours(Robot& r) {
    if (r.published_revision == r.core->behaviours().revision()) return;
    fill_behaviours(*r.core, r.behaviour_set);
    behaviours_writer.write(r.behaviour_set);
    r.published_revision = r.core->behaviours().revision();
  }

  void publish_map(Robot& r, const SimTime& stamp) {
    OccupancyGrid* grid = r.core->map();
    if (grid == nullptr) return;
    const MapPublish what = r.schedule.map(stamp, r.ticks, *grid);
    if (what == MapPublish::kNone) return;  // keep accumulating changes
    fill_map_update(r.id, *grid, ++r.map_seq, what == MapPublish::kSnapshot, scratch_cells, scratch_values,
                    r.map_update);
    map_writer.write(r.map_update);
    grid->clear_changes();
  }

  void publish_tick(Robot& r, const TickOutput& out, double sensor_age, std::uint32_t compute_us) {
    fill_command(r.id, out.tick, out.stamp, out.command, r.cmd);
    cmd_writer.write(r.cmd);
    // The map first: a status says which map update was the last by its tick (map_seq), so a
    // reader that has the status knows which update it must wait for (the trials' operator).
    publish_map(r, out.stamp);
    // At the sim's ticks that are multiples of the period, the same ticks for every robot (a
    // lockstep reader can tell which status is the last by a tick).
    if (r.schedule.status_due(out.tick, !out.stop_reason.empty())) {
      fill_status(*r.core, out, sensor_age, compute_us, r.status);
      r.status.map_seq(r.map_seq);
      status_writer.write(r.status);
    }
    if (r.schedule.candidates_due(out.tick)) {
      fill_candidates(*r.core, out.tick, r.candidates);
      candidates_writer.write(r.candidates);
    }
  }

  // ---- sensor frames and ticks ----

  // Lockstep start: whether tick 0 must stay unanswered (the sim republishes it every 0.5 s and
  // does not start until every robot answered it). `new_frame`: a tick-0 frame just arrived.
  bool holds_start(Robot& r, bool new_frame) {
    if (r.arena_wait.holds(r.arena_w > 0.0, new_frame)) return true;
    const BridgeWait::Verdict v = bridge_wait.holds(progress_reader->matched() > 0, Clock::now());
    if (v == BridgeWait::Verdict::kGaveUp)
      log::warn("controller") << "lockstep start: no bridge (registry progress writer) after "
                              << format_number(kLockstepStartWaitS)
                              << " s; answering the first tick without it: this run is not reproducible tick for tick";
    return v == BridgeWait::Verdict::kHold;
  }

  void answer_held_starts() {
    for (auto& r : robots) {
      if (!r->held_start_frame || holds_start(*r, false)) continue;
      const msg::SensorFrame_ f = std::move(*r->held_start_frame);
      r->held_start_frame.reset();
      handle_frame(f);
    }
  }

  void handle_frame(const msg::SensorFrame_& f) {
    Robot* r = find(f.robot_id());
    if (r == nullptr) return;  // not ours (a key filter of another vendor's writer lets everything through)
    if (lockstep && !r->has_tick && holds_start(*r, true)) {
      r->held_start_frame = f;  // answered by answer_held_starts() once nothing holds it
      return;
    }
    r->last_frame_wall = Clock::now();
    if (r->stale) log::info("controller") << r->id << ": sensor frames are back";
    r->stale = false;
    if (r->has_tick && f.tick() == r->last_tick) {
      // A repeated frame for a tick already answered (lockstep start-up): the same command again,
      // and the same status if that tick had one (a reader that matched late, the intervention
      // service's or the operator's, needs it to take the tick in order).
      cmd_writer.write(r->cmd);
      if (!r->status.robot_id().empty() && r->status.tick() == f.tick()) status_writer.write(r->status);
      return;
    }
    if (r->has_tick && f.tick() < r->last_tick) {
      // A new simulation run: start this robot afresh (map, memories, FSM, the
      // operator's inputs), as a controller started with the run would be.
      log::info("controller") << r->id << ": tick went back from " << r->last_tick << " to " << f.tick()
                              << " (a new simulation run): the controller starts afresh";
      r->core = std::make_unique<RobotController>(r->id, r->config);
      registry_delay.reset();
      registry_gate.reset();
      registry_wait_run_timeouts = 0;
      if (r->arena_w > 0.0) r->core->set_arena(r->arena_w, r->arena_h);
      r->schedule.force_snapshot();
      r->published_revision = 0;
      publish_behaviours(*r);
    }
    if (lockstep) {
      await_registry(f.tick());
      apply_due_registry(f.tick());
    }
    dds::from_frame(f, perception);
    const auto t0 = Clock::now();
    const TickOutput& out = r->core->tick(perception);
    const auto us = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0).count();
    r->has_tick = true;
    r->last_tick = f.tick();
    r->last_stamp = perception.stamp;
    publish_tick(*r, out, 0.0, static_cast<std::uint32_t>(us));
    ++r->ticks;
  }

  // Real time only: a robot whose frames stopped gets an explicit zero command
  // and a status that says why, repeated while it lasts (in lockstep the sim
  // being slow is not an error, and the QoS deadline is off).
  void check_stale() {
    if (lockstep) return;
    const double speed = profile.sim.clock.speed > 0 ? profile.sim.clock.speed : 1.0;
    const double timeout = profile.controller.sensor_timeout_s;
    const auto now = Clock::now();
    const std::uint64_t missed = deadlines_missed.load();
    const bool deadline = missed != deadlines_reported;
    deadlines_reported = missed;
    for (auto& r : robots) {
      if (!r->has_tick) continue;
      const double age = std::chrono::duration<double>(now - r->last_frame_wall).count() * speed;  // sim seconds
      if (age < timeout) continue;
      if (r->stale && now - r->last_stale_publish < std::chrono::milliseconds(100)) continue;
      TickOutput stop = r->core->last();
      char why[200];
      std::snprintf(why, sizeof why,
                    "sensor data stale: no frame for %.2f s (timeout %.2f s%s): stopped until frames return", age,
                    timeout, deadline ? ", DDS deadline missed" : "");
      stop.stop_reason = why;
      stop.command = {};
      stop.blended = {};
      stop.notes.clear();
      if (!r->stale) log::warn("controller") << r->id << ": " << stop.stop_reason;
      r->stale = true;
      r->last_stale_publish = now;
      fill_command(r->id, r->last_tick, r->last_stamp, stop.command, r->cmd);
      cmd_writer.write(r->cmd);
      fill_status(*r->core, stop, age, 0, r->status);
      r->status.map_seq(r->map_seq);
      status_writer.write(r->status);
    }
  }

  // Logged from the control thread (the listeners only count).
  void report_liveliness() {
    const std::uint64_t lost = liveliness_lost.load();
    if (lost != liveliness_reported) {
      liveliness_reported = lost;
      log::warn("controller") << "status liveliness lapsed: the control loop did not assert it within the "
                              << format_number(profile.qos.state.lease_s) << " s lease (it stalled)";
    }
    const bool alive = sensors_alive.load();
    if (alive != sensors_alive_reported) {
      sensors_alive_reported = alive;
      if (alive)
        log::info("controller") << "the simulation's sensor writer is alive again";
      else
        log::warn("controller") << "the simulation's sensor writer lost liveliness: robots stop when their frames lapse";
    }
  }

  // ---- operator commands ----

  void send_reply(const std::string& command_id, const std::string& operator_id, const char* kind,
                  const std::string& robot_id, const CommandResult& result, SimTime stamp) {
    fill_reply(command_id, operator_id, kind, robot_id, result, stamp, reply);
    reply_writer.write(reply);
    if (!result.accepted)
      log::info("controller") << robot_id << ": " << kind << " command '" << command_id << "' refused: " << result.reason;
  }

  // Runs `apply` for the command's robot (or, for "*", every hosted robot when
  // `all_allowed`), replying once per robot. Commands for robots hosted
  // elsewhere are left to their own controller.
  template <class Apply>
  void dispatch(const std::string& robot_id, const std::string& command_id, const std::string& operator_id,
                const char* kind, bool all_allowed, Apply apply) {
    if (robot_id == "*") {
      if (!all_allowed) {
        send_reply(command_id, operator_id, kind, robot_id,
                   CommandResult::refused(std::string("robot_id '*' (all robots) is only allowed for emergency stops, not ") +
                                          kind + " commands"),
                   SimTime{});
        return;
      }
      for (auto& r : robots) send_reply(command_id, operator_id, kind, r->id, apply(*r), r->last_stamp);
      return;
    }
    Robot* r = find(robot_id);
    if (r == nullptr) return;
    send_reply(command_id, operator_id, kind, r->id, apply(*r), r->last_stamp);
  }

  void drain_commands() {
    dds::Reader<msg::EmergencyStop_PubSubType>::Info info;
    // Emergency stops first: they win over everything else queued.
    while (estop_reader->take_next(estop_msg, info)) {
      const auto& m = estop_msg;
      dispatch(m.robot_id(), m.command_id(), m.operator_id(), "estop", true, [&](Robot& r) {
        if (m.action() != msg::STOP_ENGAGE && m.action() != msg::STOP_RELEASE)
          return CommandResult::refused("unknown emergency-stop action " +
                                        std::to_string(static_cast<std::uint32_t>(m.action())) +
                                        " (allowed: STOP_ENGAGE, STOP_RELEASE)");
        return r.core->emergency_stop(m.action() == msg::STOP_ENGAGE, m.operator_id(), m.command_id(), r.last_stamp);
      });
    }
    while (mode_reader->take_next(mode_msg, info)) {
      const auto& m = mode_msg;
      dispatch(m.robot_id(), m.command_id(), m.operator_id(), "mode", false, [&](Robot& r) {
        auto in = from_msg(m);
        if (!in)
          return CommandResult::refused("unknown mode action " + std::to_string(static_cast<std::uint32_t>(m.action())) +
                                        " (allowed: MODE_ACTION_SET_MODE, MODE_ACTION_SET_WEIGHT, MODE_ACTION_SET_OVERRIDE)");
        return r.core->mode(*in, r.last_stamp);
      });
    }
    while (joystick_reader->take_next(joystick_msg, info)) {
      const auto& m = joystick_msg;
      dispatch(m.robot_id(), m.command_id(), m.operator_id(), "joystick", false,
               [&](Robot& r) { return r.core->joystick(from_msg(m), r.last_stamp); });
    }
    while (waypoint_reader->take_next(waypoint_msg, info)) {
      const auto& m = waypoint_msg;
      dispatch(m.robot_id(), m.command_id(), m.operator_id(), "waypoint", false, [&](Robot& r) {
        auto in = from_msg(m);
        if (!in)
          return CommandResult::refused("unknown waypoint action " +
                                        std::to_string(static_cast<std::uint32_t>(m.action())) +
                                        " (allowed: WAYPOINT_ADD, WAYPOINT_CLEAR, WAYPOINT_SET_GAIN)");
        return r.core->waypoints(*in, r.last_stamp);
      });
    }
    while (behaviour_reader->take_next(behaviour_msg, info)) {
      const auto& m = behaviour_msg;
      dispatch(m.robot_id(), m.command_id(), m.operator_id(), "behaviour", false, [&](Robot& r) {
        CommandResult res = apply_behaviour(r, m);
        if (res.accepted) publish_behaviours(r);
        return res;
      });
    }
  }

  CommandResult apply_behaviour(Robot& r, const msg::BehaviourCommand_& m) {
    auto in = from_msg(m);
    if (!in)
      return CommandResult::refused("unknown behaviour action " + std::to_string(static_cast<std::uint32_t>(m.action())));
    if (in->action == BehaviourInput::Action::kLoad) {
      const ParsedBehaviours parsed = parse_behaviour_set(m.document(), "BEHAVIOUR_LOAD document");
      if (!parsed.ok) return CommandResult::refused(parsed.error);
      in->has_document = true;
      in->behaviours = parsed.behaviours;
      in->active = parsed.active;
    } else if (in->action == BehaviourInput::Action::kAdd && !m.document().empty()) {
      const ParsedBehaviours parsed = parse_behaviour(m.document(), m.behaviour(), "BEHAVIOUR_ADD document");
      if (!parsed.ok) return CommandResult::refused(parsed.error);
      in->has_document = true;
      in->behaviours = parsed.behaviours;
    }
    CommandResult res = r.core->behaviour(*in, r.last_stamp);
    if (res.accepted && in->action == BehaviourInput::Action::kSave)
      res.detail = behaviour_set_to_yaml(r.core->behaviours().active_name(), r.core->behaviour_configs());
    return res;
  }

  void drain_world_and_registry() {
    dds::Reader<msg::WorldInfo_PubSubType>::Info wi;
    while (world_reader->take_next(world_msg, wi)) {
      for (auto& r : robots) {
        r->arena_w = world_msg.width();
        r->arena_h = world_msg.height();
        r->core->set_arena(r->arena_w, r->arena_h);
      }
      log::debug("controller") << "arena " << world_msg.width() << " x " << world_msg.height() << " m";
    }
    dds::Reader<msg::VictimRecord_PubSubType>::Info ri;
    while (registry_reader->take_next(registry_msg, ri)) {
      registry_gate.on_record(dds::sequence_of(ri));
      const RegistryEntry e = dds::from_msg(registry_msg);
      if (lockstep) {
        // The tick the bridge decided the entry at (it stamps lockstep records with the tick of
        // the candidates that made them); applied kRegistryDelayTicks later (apply_due_registry).
        registry_delay.add(tick_at(dds::decided_at(registry_msg), profile.sim.clock.tick_s), e.victim_id, e);
      } else {
        for (auto& r : robots) r->core->registry(e);
      }
    }
    lockstep::Progress progress;
    while (progress_reader->take(progress)) registry_gate.on_progress(progress);
  }

  // Lockstep: the registry entries due at tick `t` were decided by t - kRegistryDelayTicks; wait
  // until all of those are here. The bridge is outside the sim's barrier, and a bridge that fell
  // more than the delay behind (a busy machine) used to make an entry late, and that run differ
  // from the others. Nothing to wait for until the bridge has reported once (no bridge: tests,
  // tools; or one that has not received every robot's candidates yet). A bridge that does not
  // keep up is waited for at most kRegistryWaitS per tick, and after kRegistryWaitGiveUp such
  // ticks not at all (the run goes on as fast as before, not reproducibly): at most 5 s per run.
  static constexpr double kRegistryWaitS = 0.25;
  static constexpr int kRegistryWaitGiveUp = 20;
  void await_registry(Tick t) {
    if (t < kRegistryDelayTicks || registry_wait_run_timeouts >= kRegistryWaitGiveUp) return;
    const Tick needed = t - kRegistryDelayTicks;
    // Usually complete from the loop's own drain: then nothing more is taken here. (Complete means
    // every record decided by then has been taken, so none can be waiting in the reader.)
    if (registry_gate.complete_through(needed)) return;
    drain_world_and_registry();
    if (registry_gate.covers_delayed(t, kRegistryDelayTicks)) return;  // also a bridge that never reported
    ++registry_waits;
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(kRegistryWaitS));
    while (!registry_gate.complete_through(needed)) {
      if (stopping.load() || Clock::now() > deadline) {
        ++registry_wait_timeouts;
        const bool give_up = ++registry_wait_run_timeouts >= kRegistryWaitGiveUp;
        if (registry_wait_timeouts == 1 || registry_wait_timeouts % 100 == 0 || give_up)
          log::warn("controller") << "tick " << t << ": the bridge's registry decisions reached tick "
                                  << registry_gate.decided_through() << ", not " << needed << " (record #"
                                  << registry_gate.received_sequence() << " of #" << registry_gate.needed_sequence()
                                  << " here), within " << format_number(kRegistryWaitS) << " s ("
                                  << registry_wait_timeouts << " time(s)): going on without them"
                                  << (give_up ? " and no longer waiting for them" : "")
                                  << "; this run is not reproducible tick for tick";
        return;
      }
      {
        std::unique_lock<std::mutex> lock(wake_mutex);
        wake.wait_for(lock, std::chrono::milliseconds(1), [this] { return data_ready || stopping.load(); });
        data_ready = false;  // frames and commands that woke us are taken by the loop after this tick
      }
      drain_world_and_registry();
    }
  }

  // Lockstep: the registry entries due at tick `t`, for every hosted robot before any of them ticks.
  void apply_due_registry(Tick t) {
    const std::uint64_t late_before = registry_delay.late();
    for (const RegistryEntry& e : registry_delay.due(t))
      for (auto& r : robots) r->core->registry(e);
    if (registry_delay.late() != late_before)
      log::warn("controller") << registry_delay.late() << " registry entr" << (registry_delay.late() == 1 ? "y" : "ies")
                              << " arrived after the tick they were due at (" << kRegistryDelayTicks
                              << " ticks after the bridge's decision): this run is not reproducible tick for tick";
  }

  void run(double max_wall_s) {
    log::info("controller") << "hosting " << robots.size() << " robot(s), mode "
                            << mode_name(profile.controller.mediator.mode) << (lockstep ? ", lockstep" : "");
    const auto start = Clock::now();
    auto last_liveliness = Clock::now();
    const double lease = profile.qos.state.lease_s > 0 ? profile.qos.state.lease_s : 1.0;
    while (node::keep_running(stopping, start, max_wall_s)) {
      {
        std::unique_lock<std::mutex> lock(wake_mutex);
        wake.wait_for(lock, std::chrono::milliseconds(50), [this] { return data_ready || stopping.load(); });
        data_ready = false;
      }
      drain_world_and_registry();
      drain_commands();
      dds::Reader<msg::SensorFrame_PubSubType>::Info info;
      while (sensor_reader->take_next(frame, info)) {
        handle_frame(frame);
        // Operator commands that arrived meanwhile apply before the next robot's tick.
        drain_commands();
      }
      if (lockstep) answer_held_starts();
      check_stale();
      report_liveliness();
      if (std::chrono::duration<double>(Clock::now() - last_liveliness).count() > lease / 3) {
        status_writer.assert_liveliness();
        last_liveliness = Clock::now();
      }
    }
    log::info("controller") << "stopped" << (registry_waits > 0 ? " (waited for the bridge's registry decisions at " +
                                                                    std::to_string(registry_waits) + " tick(s), " +
                                                                    std::to_string(registry_wait_timeouts) + " timed out)"
                                                              : std::string());
  }
};

ControllerNode::ControllerNode(const Profile& profile, std::vector<std::string> robot_ids)
    : impl_(std::make_unique<Impl>(profile, robot_ids)) {}
ControllerNode::~ControllerNode() = default;
void ControllerNode::run(double max_wall_s) { impl_->run(max_wall_s); }
void ControllerNode::stop() {
  impl_->stopping.store(true);
  impl_->wake.notify_all();
}

}  // namespace usar::controller
