// usar_operator: the trials' simulated operator (thesis 5.4) as its own
// program. It sees only what the operator console shows, read from the same
// DDS topics the console gets through the HMI bridge: the world's public
// description (rt/usar/world), robot status (pose, queued waypoints), the
// bridge's fleet state, merged map and victim registry, the alerts, the
// camera blobs of the robot it attends, and its own command replies. It never
// reads ground truth (rt/usar/truth/*, rt/usar/sim_robot_state):
// tests/integration/operator_truth_test.cpp checks its subscriptions over DDS
// discovery. It acts only through the operator API (rt/usar/operator/*).
//
// In lockstep with the simulation (sim.clock.lockstep_operators > 0) it decides at exactly
// every lockstep_operator_every_ticks-th tick, once its view of that tick is complete
// (ViewCompleteness), sends its commands one at a time, each once the last was answered
// (the bridge answers forwarded commands when the controller has applied them), and then
// reports the tick ready on rt/usar/lockstep/ready; the sim starts the next tick only then.
// That makes an operator trial deterministic for its seed (docs/trials.md, "Reproducibility").
// In that mode it merges the robots' own map updates (rt/usar/map_updates, which the bridge
// merges into the console's map with the same MergedMap) instead of reading the bridge's
// merged map, because each robot's status says which update is its last by a tick; and it
// receives every robot's camera frames, using only the attended robot's, since a key filter
// switched during a tick would miss the next frames.
//
//   usar_operator --operator trials/config/operator.yaml [--policy teleoperated|blending] [--seed N]
//                 [--stats FILE] [--profile P] [--set k=v]... [--domain N] [--duration S]
#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/fleetPubSubTypes.h>
#include <usar_idl/mapPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <utility>

#include "common/core/log.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "common/dds/perception_convert.h"
#include "common/lockstep/node/progress_topics.h"
#include "common/lockstep/node/ready_topic.h"
#include "common/lockstep/view_completeness.h"
#include "system/node/node_main.h"
#include "hmi_bridge/core/merged_map.h"
#include "hmi_bridge/convert/bridge_convert.h"
#include "trials/config/trials_yaml.h"
#include "trials/core/operator_model.h"

namespace {

namespace msg = usar_msgs::msg::dds_;
namespace udds = usar::dds;
using namespace usar;
using namespace usar::trials;

constexpr const char* kUsage =
    "usage: usar_operator --operator FILE [--policy teleoperated|blending] [--seed N] [--profile P] [--set k=v]...\n"
    "                     [--domain N] [--duration S]\n"
    "The trials' simulated operator: watches what the console shows and acts through the operator API.";

/// What the console shows, as the operator last saw it (guarded by `mutex`).
struct Console {
  std::mutex mutex;
  SimTime now;
  Tick tick = 0;
  bool have_world = false;
  double width = 20.0, height = 20.0;
  std::vector<std::string> robot_ids;
  std::map<std::string, RobotView> robots;
  std::map<std::uint64_t, AlertView> alerts;  ///< open (raised or acknowledged)
  std::map<std::uint32_t, VictimView> victims;
  std::unique_ptr<bridge::MergedMap> map = std::make_unique<bridge::MergedMap>();
  Tick map_tick = 0;
  std::map<std::string, std::vector<Blob>> blobs;
  std::uint64_t accepted = 0, rejected = 0;
  // Lockstep (sim.clock.lockstep_operators): what has arrived of each decision tick, and the
  // replies, so a decision waits for its whole view and its commands for their answers.
  std::condition_variable changed;  ///< notified by every callback
  std::unique_ptr<lockstep::ViewCompleteness> view;
  std::set<std::string> replied;    ///< command ids answered, until the loop takes them
};

OperatorView view_of(Console& c, double cell_m) {
  OperatorView v;
  v.now = c.now;
  v.arena_width = c.width;
  v.arena_height = c.height;
  for (const auto& id : c.robot_ids) {
    auto it = c.robots.find(id);
    if (it != c.robots.end()) v.robots.push_back(it->second);
  }
  for (const auto& [id, a] : c.alerts) v.open_alerts.push_back(a);
  for (const auto& [id, vv] : c.victims) v.victims.push_back(vv);
  if (c.map->geometry()) {
    const auto img = c.map->display(c.map_tick, cell_m);
    for (std::uint32_t y = 0; y < img.height; ++y)
      for (std::uint32_t x = 0; x < img.width; ++x)
        if (img.classes[y * img.width + x] >= 1)
          v.obstacles.push_back({img.origin_x + (x + 0.5) * img.resolution, img.origin_y + (y + 0.5) * img.resolution});
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  return node::run("operator", [&] {
    // Our own flags and the shared service flags.
    std::string operator_file, policy, stats_file;
    std::optional<unsigned long> seed;
    node::Args args;
    cli::ArgParser parser(kUsage);
    parser.option("--operator", "FILE", "the operator model (trials/config/operator.yaml)", operator_file)
        .option("--policy", "teleoperated|blending", "overrides the file's policy", policy)
        .option("--seed", "N", "overrides the file's seed",
                [&](const std::string& v) { seed = static_cast<unsigned long>(cli::to_unsigned(v)); })
        .option("--stats", "FILE", "writes what it did (commands sent, replies) to FILE (YAML) at exit", stats_file);
    node::add_service_flags(parser, args);
    if (!parser.parse(argc, argv)) return 0;
    if (operator_file.empty()) throw cli::UsageError("--operator FILE is required\n" + std::string(kUsage));
    const Profile profile = node::load(args);
    OperatorProfile op = load_operator_profile(operator_file);
    if (policy == "teleoperated") op.policy = Policy::kTeleoperated;
    else if (policy == "blending") op.policy = Policy::kBlending;
    else if (!policy.empty()) throw std::invalid_argument("--policy '" + policy + "' is not allowed (allowed: teleoperated, blending)");
    if (seed) op.seed = *seed;
    node::install_signal_handlers();

    Console console;
    udds::Participant p(profile.dds, profile.qos, profile.time_scale(), "usar_operator");
    const bool lockstep = profile.sim.clock.mode == sim::ClockMode::kLockstep && profile.sim.clock.lockstep_operators > 0;
    const double tick_s = profile.sim.clock.tick_s;
    const Tick every = static_cast<Tick>(profile.sim.clock.lockstep_operator_every_ticks);
    if (lockstep && std::abs(static_cast<double>(every) * tick_s - op.decision_period_s) > 1e-9)
      log::warn("operator") << "lockstep: the sim waits for the operator every " << every << " ticks ("
                            << format_number(static_cast<double>(every) * tick_s) << " s), not every "
                            << format_number(op.decision_period_s) << " s (decision_period_s): deciding at the sim's ticks";
    auto notify = [&] { console.changed.notify_all(); };
    // A callback's change to the console, under its mutex, then a wake-up for the deciding loop.
    auto update = [&](auto&& change) {
      {
        std::lock_guard<std::mutex> lock(console.mutex);
        change();
      }
      notify();
    };
    // Before any reader: their callbacks (DDS threads) feed it.
    if (lockstep)
      console.view = std::make_unique<lockstep::ViewCompleteness>(std::vector<std::string>{},
                                                                  profile.controller.publish.status_every_ticks,
                                                                  profile.controller.publish.candidates_every_ticks);

    udds::Reader<msg::SimClock_PubSubType>::Options clock_o;
    clock_o.on_sample = [&](const msg::SimClock_& m, const auto&) {
      std::lock_guard<std::mutex> lock(console.mutex);
      console.now = udds::from_msg(m.stamp());
      console.tick = m.tick();
    };
    udds::Reader<msg::SimClock_PubSubType> clock_r(p, udds::topic::kClock, clock_o);

    udds::Reader<msg::WorldInfo_PubSubType>::Options world_o;
    world_o.on_sample = [&](const msg::WorldInfo_& m, const auto&) {
      {
        std::lock_guard<std::mutex> lock(console.mutex);
        console.width = m.width();
        console.height = m.height();
        console.robot_ids.clear();
        for (const auto& r : m.robots()) console.robot_ids.push_back(r.robot_id());
        console.have_world = true;
        if (console.view) console.view->set_robots(console.robot_ids);
      }
      notify();
    };
    udds::Reader<msg::WorldInfo_PubSubType> world_r(p, udds::topic::kWorldInfo, world_o);

    udds::Reader<msg::RobotStatus_PubSubType>::Options status_o;
    status_o.on_sample = [&](const msg::RobotStatus_& m, const auto&) {
      RobotStatus s = udds::from_msg(m);
      {
        std::lock_guard<std::mutex> lock(console.mutex);
        RobotView& r = console.robots[s.robot_id];
        r.robot_id = s.robot_id;
        r.pose = s.pose;
        r.waypoints = std::move(s.waypoints);
        if (console.view) console.view->on_status(s.robot_id, s.tick, s.map_seq);
      }
      notify();
    };
    udds::Reader<msg::RobotStatus_PubSubType> status_r(p, udds::topic::kStatus, status_o);

    udds::Reader<msg::FleetState_PubSubType>::Options fleet_o;
    fleet_o.on_sample = [&](const msg::FleetState_& m, const auto&) {
      std::lock_guard<std::mutex> lock(console.mutex);
      for (const auto& fr : m.robots()) {
        auto it = console.robots.find(fr.robot_id());
        if (it != console.robots.end()) it->second.online = fr.online();
      }
    };
    udds::Reader<msg::FleetState_PubSubType> fleet_r(p, udds::topic::kFleet, fleet_o);

    udds::Reader<msg::Alert_PubSubType>::Options alert_o;
    alert_o.on_sample = [&](const msg::Alert_& a, const auto& info) {
      {
        std::lock_guard<std::mutex> lock(console.mutex);
        if (console.view) console.view->alerts().on_record(udds::sequence_of(info));
        if (a.state() == msg::ALERT_RESOLVED) {
          console.alerts.erase(a.alert_id());
        } else {
          AlertView v;
          v.id = a.alert_id();
          v.robot_id = a.robot_id();
          v.kind = a.kind();
          v.severity = a.severity() == msg::SEVERITY_CRITICAL ? 2 : a.severity() == msg::SEVERITY_WARNING ? 1 : 0;
          v.acknowledged = a.state() == msg::ALERT_ACKNOWLEDGED;
          console.alerts[v.id] = v;
        }
      }
      notify();
    };
    alert_o.on_instance_gone = [&](const auto& info) {  // an alert left the retention window (unregistered)
      update([&] {
        if (console.view) console.view->alerts().on_record(udds::sequence_of(info));
      });
    };
    udds::Reader<msg::Alert_PubSubType> alert_r(p, udds::topic::kAlerts, alert_o);

    udds::Reader<msg::VictimRecord_PubSubType>::Options victim_o;
    victim_o.on_sample = [&](const msg::VictimRecord_& m, const auto& info) {
      {
        std::lock_guard<std::mutex> lock(console.mutex);
        const RegistryRecord r = udds::from_msg(m);
        VictimView& v = console.victims[r.victim_id];
        v.id = r.victim_id;
        v.position = r.position;
        v.label = r.label;
        if (console.view) console.view->registry().on_record(udds::sequence_of(info));
      }
      notify();
    };
    victim_o.on_instance_gone = [&](const auto& info) {
      update([&] {
        if (console.view) console.view->registry().on_record(udds::sequence_of(info));
      });
    };
    udds::Reader<msg::VictimRecord_PubSubType> victim_r(p, udds::topic::kVictimRegistry, victim_o);

    // Lockstep: how far the bridge has decided the registry, and the intervention its alerts.
    std::unique_ptr<lockstep::node::RegistryProgressReader> registry_progress_r;
    std::unique_ptr<lockstep::node::AlertProgressReader> alert_progress_r;
    if (lockstep) {
      lockstep::node::RegistryProgressReader::Options rpo;
      rpo.on_progress = [&](const lockstep::Progress& pr) { update([&] { console.view->registry().on_progress(pr); }); };
      registry_progress_r = std::make_unique<lockstep::node::RegistryProgressReader>(p, rpo);
      lockstep::node::AlertProgressReader::Options apo;
      apo.on_progress = [&](const lockstep::Progress& pr) { update([&] { console.view->alerts().on_progress(pr); }); };
      alert_progress_r = std::make_unique<lockstep::node::AlertProgressReader>(p, apo);
    }

    // The map: in real time the bridge's merged map, as the console shows it; in lockstep the
    // robots' own updates, merged here by the bridge's merge (the same map, complete by a tick).
    udds::Reader<msg::MapUpdate_PubSubType>::Options map_o;
    // In lockstep the robots' updates are durable at both ends (the topic table): every update a
    // status names arrives, also one sent before this reader matched.
    map_o.on_sample = [&](const msg::MapUpdate_& m, const auto&) {
      {
        std::lock_guard<std::mutex> lock(console.mutex);
        if (m.full_snapshot() && !lockstep) console.map = std::make_unique<bridge::MergedMap>();
        if (console.map->apply(udds::from_msg(m.info()), m.tick(), m.cells(), m.values()))
          console.map_tick = std::max(console.map_tick, m.tick());
        if (console.view) console.view->on_map(m.source(), m.seq());
      }
      notify();
    };
    udds::Reader<msg::MapUpdate_PubSubType> map_r(p, lockstep ? udds::topic::kMapUpdates : udds::topic::kMergedMap, map_o);

    // The vision panel: the camera's blobs (colours are true within the identification range; the model
    // only trusts them within its label range). It shows the attended robot's camera only, so in real
    // time the reader is key-filtered to that robot (the sim's writer filters: the other robots' frames
    // are not delivered here at all), and re-keyed when the operator turns to another robot. No robot
    // ("" matches none) until the operator has one. In lockstep every frame comes (see the top).
    udds::Reader<msg::SensorFrame_PubSubType>::Options frame_o;
    if (!lockstep) frame_o.keys = {""};
    frame_o.on_sample = [&](const msg::SensorFrame_& f, const auto&) {
      Perception per;
      udds::from_frame(f, per);
      {
        std::lock_guard<std::mutex> lock(console.mutex);
        console.blobs[f.robot_id()] = std::move(per.blobs);
        if (console.view) console.view->on_frame(f.robot_id(), f.tick());
      }
      if (lockstep) notify();
    };
    udds::Reader<msg::SensorFrame_PubSubType> frame_r(p, udds::topic::kSensors, frame_o);

    udds::Reader<msg::CommandReply_PubSubType>::Options reply_o;
    reply_o.on_sample = [&](const msg::CommandReply_& m, const auto&) {
      if (m.operator_id() != op.operator_id) return;
      {
        std::lock_guard<std::mutex> lock(console.mutex);
        if (m.status() == msg::REPLY_ACCEPTED) {
          ++console.accepted;
        } else {
          ++console.rejected;
          log::debug("operator") << m.command_id() << " rejected: " << m.reason();
        }
        if (lockstep) console.replied.insert(m.command_id());
      }
      notify();
    };
    udds::Reader<msg::CommandReply_PubSubType> reply_r(p, udds::topic::kOpReplies, reply_o);

    udds::Writer<msg::SelectRobot_PubSubType> w_select(p, udds::topic::kOpSelect);
    udds::Writer<msg::JoystickCommand_PubSubType> w_joy(p, udds::topic::kOpJoystick);
    udds::Writer<msg::WaypointCommand_PubSubType> w_wp(p, udds::topic::kOpWaypoints);
    udds::Writer<msg::BehaviourCommand_PubSubType> w_beh(p, udds::topic::kOpBehaviour);
    udds::Writer<msg::ModeCommand_PubSubType> w_mode(p, udds::topic::kOpMode);
    udds::Writer<msg::EmergencyStop_PubSubType> w_estop(p, udds::topic::kOpEstop);
    udds::Writer<msg::VictimLabelCommand_PubSubType> w_label(p, udds::topic::kOpLabel);
    udds::Writer<msg::AlertCommand_PubSubType> w_alert(p, udds::topic::kOpAlert);
    std::unique_ptr<lockstep::node::ReadyWriter> w_ready;
    if (lockstep) w_ready = std::make_unique<lockstep::node::ReadyWriter>(p, op.operator_id);

    std::uint64_t sent = 0;
    auto send = [&](const bridge::OperatorCommand& c) {
      ++sent;
      std::visit(
          [&](const auto& cmd) {
            using T = std::decay_t<decltype(cmd)>;
            if constexpr (std::is_same_v<T, bridge::SelectCommand>) w_select.write(bridge::to_msg(cmd));
            else if constexpr (std::is_same_v<T, bridge::JoystickCommand>) w_joy.write(bridge::to_msg(cmd));
            else if constexpr (std::is_same_v<T, bridge::WaypointCommand>) w_wp.write(bridge::to_msg(cmd));
            else if constexpr (std::is_same_v<T, bridge::BehaviourCommand>) w_beh.write(bridge::to_msg(cmd));
            else if constexpr (std::is_same_v<T, bridge::ModeCommand>) w_mode.write(bridge::to_msg(cmd));
            else if constexpr (std::is_same_v<T, bridge::EstopCommand>) w_estop.write(bridge::to_msg(cmd));
            else if constexpr (std::is_same_v<T, bridge::LabelCommand>) w_label.write(bridge::to_msg(cmd));
            else if constexpr (std::is_same_v<T, bridge::AlertCommand>) w_alert.write(bridge::to_msg(cmd));
          },
          c);
    };

    std::unique_ptr<SimulatedOperator> model;
    SimTime next_decision;
    const auto start = std::chrono::steady_clock::now();
    log::info("operator") << "simulated operator '" << op.operator_id << "' ("
                          << (op.policy == Policy::kTeleoperated ? "teleoperated" : "blending") << ", seed " << op.seed
                          << "), deciding every "
                          << (lockstep ? std::to_string(every) + " ticks, in lockstep with the sim"
                                       : format_number(op.decision_period_s) + " s of sim time");
    std::atomic<bool> stopping{false};
    std::string watching;  // whose camera the vision panel shows (real time)
    // Lockstep: the next decision tick, and the counts that say a run was not reproducible.
    Tick next_tick = 0;
    std::uint64_t incomplete_views = 0, unanswered = 0;
    const auto wall = [](double s) { return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s)); };
    const double view_wait_s = profile.sim.clock.lockstep_timeout_s;
    while (node::keep_running(stopping, start, args.duration_s)) {
      if (lockstep) {
        std::unique_lock<std::mutex> lock(console.mutex);
        if (!console.have_world) {
          console.changed.wait_for(lock, std::chrono::milliseconds(20));
          continue;
        }
        if (!model) model = std::make_unique<SimulatedOperator>(op, console.robot_ids);
        // The whole view of tick next_tick, or what there is after the lockstep timeout (counted).
        const auto deadline = std::chrono::steady_clock::now() + wall(next_tick == 0 ? 10 * view_wait_s : view_wait_s);
        bool complete = console.view->complete(next_tick, model->attended());
        while (!complete && !node::shutdown_requested() && std::chrono::steady_clock::now() < deadline) {
          console.changed.wait_for(lock, std::chrono::milliseconds(20));
          complete = console.view->complete(next_tick, model->attended());
        }
        if (node::shutdown_requested()) break;
        if (!complete) {
          // Also the end of a run: the sim stopped at its duration and nothing more comes.
          if (++incomplete_views == 1 || incomplete_views % 100 == 0)
            log::warn("operator") << "lockstep: deciding tick " << next_tick << " without "
                                  << console.view->missing(next_tick, model->attended()) << " (" << incomplete_views
                                  << " incomplete view(s)): this run is not reproducible decision for decision";
        }
        OperatorView v = view_of(console, op.grid_cell_m);
        v.now = tick_start(next_tick, tick_s);
        const auto b = console.blobs.find(model->attended());
        if (b != console.blobs.end()) v.attended_blobs = b->second;
        const std::vector<bridge::OperatorCommand> commands = model->decide(v);
        // One at a time, each once the one before was answered: a forwarded command is answered
        // after its controller applied it, so all of them apply before tick next_tick + 1, in order.
        for (const auto& c : commands) {
          const std::string id = bridge::header(c).command_id;
          lock.unlock();
          send(c);
          lock.lock();
          const auto reply_deadline = std::chrono::steady_clock::now() + wall(view_wait_s);
          while (!console.replied.count(id) && !node::shutdown_requested() &&
                 std::chrono::steady_clock::now() < reply_deadline)
            console.changed.wait_for(lock, std::chrono::milliseconds(20));
          if (!console.replied.erase(id) && (++unanswered == 1 || unanswered % 100 == 0))
            log::warn("operator") << "lockstep: command '" << id << "' unanswered after " << format_number(view_wait_s)
                                  << " s (" << unanswered << " so far): this run is not reproducible decision for decision";
        }
        console.replied.clear();
        lock.unlock();
        w_ready->ready(next_tick);
        next_tick += every;
        continue;
      }
      std::vector<bridge::OperatorCommand> commands;
      std::string watch;
      {
        std::lock_guard<std::mutex> lock(console.mutex);
        if (console.have_world && !model) {
          model = std::make_unique<SimulatedOperator>(op, console.robot_ids);
          next_decision = console.now;
        }
        if (model && console.now >= next_decision) {
          OperatorView v = view_of(console, op.grid_cell_m);
          const auto b = console.blobs.find(model->attended());
          if (b != console.blobs.end()) v.attended_blobs = b->second;
          commands = model->decide(v);
          next_decision = console.now + SimTime::from_seconds(op.decision_period_s);
        }
        if (model && model->attended() != watching) {
          watch = model->attended();
          console.blobs.clear();  // the panel switches cameras: what it showed before is gone
        }
      }
      if (!watch.empty()) {
        watching = watch;
        if (!frame_r.set_keys({watching})) log::warn("operator") << "could not switch the camera view to " << watching;
      }
      for (const auto& c : commands) send(c);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (lockstep)
      log::info("operator") << "lockstep: " << incomplete_views << " incomplete view(s), " << unanswered
                            << " unanswered command(s)";
    std::lock_guard<std::mutex> lock(console.mutex);
    OperatorStats stats;
    stats.commands = sent;
    stats.accepted = console.accepted;
    stats.rejected = console.rejected;
    stats.incomplete_views = incomplete_views;
    stats.unanswered = unanswered;
    // The log line is for people; programs read the stats file (usar_trials: operator_commands).
    log::info("operator") << "done: " << stats.commands << " command(s) sent, " << stats.accepted << " accepted, "
                          << stats.rejected << " rejected";
    if (!stats_file.empty()) write_operator_stats(stats, stats_file);
    return 0;
  });
}
