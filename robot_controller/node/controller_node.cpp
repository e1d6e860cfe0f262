#include "robot_controller/node/controller_node.h"

#include <usar_idl/sensorsPubSubTypes.h>

#include <atomic>
#include <chrono>

#include "common/core/log.h"
#include "common/dds/endpoint.h"
#include "common/dds/peer_authentication.h"
#include "common/dds/perception_convert.h"
#include "system/node/node_main.h"
#include "robot_controller/core/controller.h"
#include "robot_controller/core/frame_watch.h"
#include "robot_controller/core/sim_pace.h"
#include "robot_controller/core/start_hold.h"
#include "robot_controller/node/command_drain.h"
#include "robot_controller/node/controller_outputs.h"
#include "robot_controller/node/hosted_robot.h"
#include "robot_controller/node/registry_sync.h"
#include "robot_controller/node/state_file.h"
#include "robot_controller/node/wake.h"

namespace usar::controller {

namespace msg = usar_msgs::msg::dds_;
using Clock = std::chrono::steady_clock;

// Threads: Fast DDS's listener threads only set a flag and notify (on_data_ready,
// deadline missed); the one control thread takes every sample itself, applies
// operator commands between ticks and runs the ticks, so the cores are touched
// by one thread and no lock is ever held by a DDS callback for longer than a
// flag write. The parts: HostedRobots (each robot's core and state), ControllerOutputs
// (the writers), RegistrySync (arena, registry, lockstep registry delay), CommandDrain
// (operator commands); this file has the sensor frames, the start-up hold and the loop.
struct ControllerNode::Impl {
  const Profile& profile;
  const bool lockstep;
  BridgeWait bridge_wait;  ///< lockstep start: tick 0 waits for the bridge
  HostedRobots robots;
  Wake wake;               ///< before state_files: its writer thread wakes the loop
  StateFiles state_files;  ///< restores the operator's state (a restarted controller), then keeps it
  std::atomic<std::uint64_t> deadlines_missed{0};
  std::uint64_t deadlines_reported = 0;
  std::uint64_t liveliness_reported = 0;
  std::atomic<bool> sensors_alive{true};
  bool sensors_alive_reported = true;
  SimPace pace;  ///< real time: how fast the sim runs, from the frames (the stale watch's sim seconds)
  // Fast DDS 2.9.1 can leave a handshake unfinished for good: past dds.security.handshake_timeout_s
  // this service exits to be restarted with a new participant (docs/security.md).
  // Before the participant, given to it at its creation: it must hear of every peer from the
  // first (a listener attached later can miss a discovery, and then a stall: docs/security.md).
  dds::PeerAuthentication peers;
  dds::Participant participant;
  ControllerOutputs outputs;
  std::unique_ptr<dds::Reader<msg::SensorFrame_PubSubType>> sensor_reader;
  RegistrySync registry;
  CommandDrain commands;

  // Reused buffers (the steady state allocates nothing of its own).
  msg::SensorFrame_ frame;
  Perception perception;

  static std::string participant_name(const std::vector<std::string>& ids) {
    return ids.size() == 1 ? "usar_controller_" + ids[0] : "usar_controller_x" + std::to_string(ids.size());
  }

  std::unique_ptr<dds::Reader<msg::SensorFrame_PubSubType>> make_sensor_reader(const std::vector<std::string>& ids) {
    dds::Reader<msg::SensorFrame_PubSubType>::Options opts;
    opts.on_data_ready = [this] { wake.notify(); };
    // The sensor role's deadline (sim seconds / speed; off in lockstep) is
    // watched by the reader itself: a missed deadline wakes the loop, which stops the robot.
    opts.on_deadline_missed = [this](const auto&) {
      deadlines_missed.fetch_add(1);
      wake.notify();
    };
    // The simulation's sensor writer losing liveliness (the sim died) wakes the loop too.
    opts.on_liveliness_changed = [this](const auto& st) {
      sensors_alive.store(st.alive_count > 0);
      wake.notify();
    };
    opts.keys = ids;  // writer-side key filter: this process receives only its own robots' frames
    return std::make_unique<dds::Reader<msg::SensorFrame_PubSubType>>(participant, dds::topic::kSensors, opts);
  }

  Impl(const Profile& p, const std::vector<std::string>& ids)
      : profile(p),
        lockstep(p.sim.clock.mode == sim::ClockMode::kLockstep),
        bridge_wait(p.controller.publish.lockstep_wait_for_bridge),
        robots(ids, p.controller),
        state_files(p.controller, robots, [this] { wake.notify(); }),
        pace(p.sim.clock.speed),
        peers(p.dds.security, participant_name(ids),
              [](const std::string& why) { node::request_restart("controller", why); }),
        participant(p.dds, p.qos, p.time_scale(), participant_name(ids), peers.listener()),
        outputs(participant, ids, p.controller.publish.candidates),
        sensor_reader(make_sensor_reader(ids)),
        registry(participant, wake, p, robots),
        commands(participant, wake, robots, outputs, state_files) {
    for (auto& r : robots) outputs.publish_behaviours(*r);
  }

  // ---- sensor frames and ticks ----

  // Lockstep start: whether tick 0 must stay unanswered (the sim republishes it every 0.5 s and
  // does not start until every robot answered it). `new_frame`: a tick-0 frame just arrived.
  bool holds_start(HostedRobot& r, bool new_frame) {
    if (r.arena_wait.holds(r.arena_w > 0.0, new_frame)) return true;
    const BridgeWait::Verdict v = bridge_wait.holds(registry.bridge_here(), Clock::now());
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
    HostedRobot* r = robots.find(f.robot_id());
    if (r == nullptr) return;  // not ours (a key filter of another vendor's writer lets everything through)
    if (lockstep && !r->has_tick && holds_start(*r, true)) {
      r->held_start_frame = f;  // answered by answer_held_starts() once nothing holds it
      return;
    }
    if (r->stale.frame(Clock::now())) log::info("controller") << r->id << ": sensor frames are back";
    switch (frame_order(r->has_tick, r->last_tick, f.tick())) {
      case FrameOrder::kRepeat:
        // A repeated frame for a tick already answered (lockstep start-up): the intervention
        // service's or the operator's reader that matched late needs it again.
        outputs.republish(*r, f.tick());
        return;
      case FrameOrder::kNewRun:
        log::info("controller") << r->id << ": tick went back from " << r->last_tick << " to " << f.tick()
                                << " (a new simulation run): the controller starts afresh";
        r->restart();
        registry.new_run();
        outputs.publish_behaviours(*r);
        break;
      case FrameOrder::kNext: break;
    }
    // Another tick's candidates go out before anything waits: the bridge may need them to decide
    // the registry this tick waits for.
    outputs.begin_tick(f.tick());
    if (lockstep) {
      registry.await(f.tick());
      registry.apply_due(f.tick());
    }
    run_tick(*r, f);
  }

  void run_tick(HostedRobot& r, const msg::SensorFrame_& f) {
    dds::from_frame(f, perception);
    const auto t0 = Clock::now();
    const TickOutput& out = r.core->tick(perception);
    const auto us = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0).count();
    r.has_tick = true;
    r.last_tick = f.tick();
    r.last_stamp = perception.stamp;
    pace.frame(perception.stamp, Clock::now());
    outputs.publish_tick(r, out, 0.0, static_cast<std::uint32_t>(us));
    ++r.ticks;
  }

  // Real time only: a robot whose frames stopped gets an explicit zero command
  // and a status that says why, repeated while it lasts (in lockstep the sim
  // being slow is not an error, and the QoS deadline is off). Frame ages are sim
  // seconds at the sim's measured pace: a sim slower than real time is not stale sensors.
  void check_stale() {
    if (lockstep) return;
    const double speed = pace.rate();
    const double timeout = profile.controller.sensor_timeout_s;
    const auto now = Clock::now();
    const std::uint64_t missed = deadlines_missed.load();
    const bool deadline = missed != deadlines_reported;
    deadlines_reported = missed;
    for (auto& r : robots) {
      if (!r->has_tick) continue;
      const double age = r->stale.age(now, speed);  // sim seconds
      const StaleWatch::Verdict v = r->stale.check(age, timeout, now);
      if (v == StaleWatch::Verdict::kFresh || v == StaleWatch::Verdict::kQuiet) continue;
      const TickOutput stop = stale_stop(r->core->last(), age, timeout, deadline);
      if (v == StaleWatch::Verdict::kFirstStop) log::warn("controller") << r->id << ": " << stop.stop_reason;
      outputs.publish_stop(*r, stop, age);
    }
  }

  // Logged from the control thread (the listeners only count).
  void report_liveliness() {
    const std::uint64_t lost = outputs.liveliness_lost();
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

  void run(double max_wall_s) {
    log::info("controller") << "hosting " << robots.size() << " robot(s), mode "
                            << mode_name(profile.controller.mediator.mode) << (lockstep ? ", lockstep" : "");
    const auto start = Clock::now();
    auto last_liveliness = Clock::now();
    const double lease = profile.qos.state.lease_s > 0 ? profile.qos.state.lease_s : 1.0;
    while (node::keep_running(wake.stopping_flag(), start, max_wall_s)) {
      wake.wait(std::chrono::milliseconds(50));
      registry.drain();
      commands.drain();
      dds::Reader<msg::SensorFrame_PubSubType>::Info info;
      while (sensor_reader->take_next(frame, info)) {
        handle_frame(frame);
        // Operator commands that arrived meanwhile apply before the next robot's tick.
        commands.drain();
      }
      if (lockstep) answer_held_starts();
      outputs.flush();  // the candidates' batch of the frames just answered
      check_stale();
      state_files.save_changed(robots);
      commands.release_settled();  // replies whose state reached the disk (the writer woke us)
      report_liveliness();
      if (std::chrono::duration<double>(Clock::now() - last_liveliness).count() > lease / 3) {
        outputs.assert_liveliness();
        last_liveliness = Clock::now();
      }
    }
    state_files.flush();  // a clean stop: what was accepted is on disk, and answered
    commands.release_settled();
    log::info("controller") << "stopped" << registry.wait_summary();
  }
};

ControllerNode::ControllerNode(const Profile& profile, std::vector<std::string> robot_ids)
    : impl_(std::make_unique<Impl>(profile, robot_ids)) {}
ControllerNode::~ControllerNode() = default;
void ControllerNode::run(double max_wall_s) { impl_->run(max_wall_s); }
void ControllerNode::stop() { impl_->wake.stop(); }

}  // namespace usar::controller
