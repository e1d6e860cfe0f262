#include "intervention/node/intervention_node.h"

#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/fleetPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <variant>

#include "common/core/log.h"
#include "common/dds/candidates_batch.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "common/dds/peer_authentication.h"
#include "common/lockstep/node/live_barrier.h"
#include "common/lockstep/node/progress_topics.h"
#include "common/lockstep/protocol.h"
#include "system/node/node_main.h"
#include "intervention/core/input_backlog.h"
#include "intervention/core/intervention_service.h"
#include "intervention/core/journal.h"
#include "intervention/core/tick_sequencer.h"
#include "intervention/node/intervention_convert.h"
#include "intervention/node/intervention_journal.h"

namespace usar::intervention {

namespace {

std::unique_ptr<TickSequencer> make_sequencer(const Profile& p) {
  if (p.sim.clock.mode != sim::ClockMode::kLockstep) return nullptr;
  TickSequencer::Periods periods;
  periods.status_every = p.controller.publish.status_every_ticks;
  periods.candidates_every = p.controller.publish.candidates_every_ticks;
  periods.state_every = p.sim.publish.state_every_ticks;
  periods.registry_delay = lockstep::kRegistryDelayTicks;
  return std::make_unique<TickSequencer>(periods);
}

}  // namespace

struct InterventionNode::Impl {
  const Profile& profile;
  JournalReplay replay;
  std::unique_ptr<FileJournal> journal;
  InterventionService service;
  // DDS callbacks convert and queue; the service runs on the node's own thread.
  // Declared before the DDS entities so that they outlive every reader (whose
  // listener may still be running while it is destroyed).
  std::mutex queue_mutex;
  std::condition_variable queue_cv;
  std::vector<Input> queue;
  std::mutex registry_mutex;
  std::map<std::string, std::uint32_t> registry_handles;  // instance handle -> victim id
  std::atomic<bool> stopping{false};
  // Fast DDS 2.9.1 can leave a handshake unfinished for good: past dds.security.handshake_timeout_s
  // this service exits to be restarted with a new participant (docs/security.md).
  // Before the participant, given to it at its creation: it must hear of every peer from the
  // first (a listener attached later can miss a discovery, and then a stall: docs/security.md).
  dds::PeerAuthentication peers{profile.dds.security, "usar_intervention",
                                [](const std::string& why) { node::request_restart("intervention", why); }};
  dds::Participant participant;
  dds::Writer<msg::Alert_PubSubType> alert_writer{participant, dds::topic::kAlerts};
  dds::Writer<msg::AttentionState_PubSubType> attention_writer{participant, dds::topic::kAttention};
  dds::Writer<msg::CommandReply_PubSubType> reply_writer{participant, dds::topic::kInterventionReplies};
  // Lockstep: the inputs in tick order (TickSequencer), fed the team and the bridge's registry
  // progress through these inboxes (guarded by queue_mutex), and how far the alerts are
  // decided, for the trials' simulated operator (alerts.idl).
  std::unique_ptr<TickSequencer> sequencer = make_sequencer(profile);
  std::optional<std::vector<std::string>> team_inbox;
  std::vector<lockstep::Progress> progress_inbox;
  std::unique_ptr<dds::Reader<msg::WorldInfo_PubSubType>> world_reader;
  std::unique_ptr<lockstep::node::RegistryProgressReader> registry_progress_reader;
  std::unique_ptr<lockstep::node::AlertProgressWriter> progress_writer;
  std::uint64_t alert_sequence = 0;          ///< of the newest alert written
  std::unique_ptr<dds::Reader<msg::SensorFrame_PubSubType>> sensor_reader;
  std::unique_ptr<dds::Reader<msg::VelocityCommand_PubSubType>> cmd_reader;
  std::unique_ptr<dds::Reader<msg::RobotStatus_PubSubType>> status_reader;
  std::unique_ptr<dds::Reader<msg::SimRobotState_PubSubType>> sim_state_reader;
  std::unique_ptr<dds::Reader<msg::SimRobotStates_PubSubType>> sim_states_reader;  ///< sim.publish.robot_states batch
  std::unique_ptr<dds::Reader<msg::VictimCandidates_PubSubType>> candidates_reader;
  std::unique_ptr<dds::Reader<msg::VictimCandidatesBatch_PubSubType>> candidates_batch_reader;  ///< candidates batched
  std::unique_ptr<dds::Reader<msg::VictimRecord_PubSubType>> registry_reader;
  std::unique_ptr<dds::Reader<msg::SimClock_PubSubType>> clock_reader;
  std::unique_ptr<dds::Reader<msg::FleetState_PubSubType>> fleet_reader;
  std::unique_ptr<dds::Reader<msg::AlertCommand_PubSubType>> command_reader;


  explicit Impl(const Profile& p)
      : profile(p),
        journal(open_journal(p, replay)),
        service(p.intervention, journal.get(), p.qos.state.lease_s > 0 ? p.qos.state.lease_s : 1.0),
        participant(p.dds, p.qos, p.time_scale(), "usar_intervention", peers.listener()) {
    subscribe<msg::SensorFrame_PubSubType>(sensor_reader, dds::topic::kSensors);
    subscribe<msg::VelocityCommand_PubSubType>(cmd_reader, dds::topic::kCmdVel);
    if (sim::states_batched(p.sim)) {
      // One sample per tick: its states in the order the sim would have written them alone.
      dds::Reader<msg::SimRobotStates_PubSubType>::Options bo;
      bo.on_sample = [this](const msg::SimRobotStates_& b, const auto&) {
        for (const auto& s : b.states()) push(from_msg(s));
      };
      sim_states_reader =
          std::make_unique<dds::Reader<msg::SimRobotStates_PubSubType>>(participant, dds::topic::kSimRobotStates, bo);
    } else {
      subscribe<msg::SimRobotState_PubSubType>(sim_state_reader, dds::topic::kSimRobotState);
    }
    // Durable in lockstep like the bridge's reader (the topic table): the sequencer waits for
    // every robot's batch of a candidates tick, also one sent before this reader matched.
    if (controller::candidates_batched(p.controller.publish)) {
      // One sample per controller process and tick (controller.publish.candidates): its robots'
      // lists, each as the robot's own sample would have come.
      dds::Reader<msg::VictimCandidatesBatch_PubSubType>::Options co;
      co.on_sample = [this](const msg::VictimCandidatesBatch_& b, const auto&) {
        dds::for_each_robot(b, [this](const msg::VictimCandidates_& c) { push(from_msg(c)); });
      };
      candidates_batch_reader = std::make_unique<dds::Reader<msg::VictimCandidatesBatch_PubSubType>>(
          participant, dds::topic::kVictimCandidatesBatch, co);
    } else {
      subscribe<msg::VictimCandidates_PubSubType>(candidates_reader, dds::topic::kVictimCandidates);
    }
    subscribe<msg::SimClock_PubSubType>(clock_reader, dds::topic::kClock);
    subscribe<msg::FleetState_PubSubType>(fleet_reader, dds::topic::kFleet);
    subscribe<msg::AlertCommand_PubSubType>(command_reader, dds::topic::kInterventionCommands);

    dds::Reader<msg::RobotStatus_PubSubType>::Options so;
    so.on_sample = [this](const msg::RobotStatus_& s, const auto& info) {
      push(status_input(dds::from_msg(s), writer_id(info.publication_handle)));
    };
    // A controller's status writer asserts liveliness by topic (state role):
    // losing it means that process is gone or frozen, for every robot it hosts.
    so.on_liveliness_changed = [this](const eprosima::fastdds::dds::LivelinessChangedStatus& s) {
      if (s.alive_count_change == 0 && s.not_alive_count_change == 0) return;
      push(WriterLivelinessInput{writer_id(s.last_publication_handle), s.alive_count_change > 0});
    };
    status_reader = std::make_unique<dds::Reader<msg::RobotStatus_PubSubType>>(participant, dds::topic::kStatus, so);

    dds::Reader<msg::VictimRecord_PubSubType>::Options ro;
    ro.on_sample = [this](const msg::VictimRecord_& r, const auto& info) {
      {
        std::lock_guard<std::mutex> lock(registry_mutex);
        registry_handles[writer_id(info.instance_handle)] = r.victim_id();
      }
      RegistryInput in = registry_input(dds::from_msg(r));
      in.decided = tick_at(dds::decided_at(r), profile.sim.clock.tick_s);
      in.sequence = dds::sequence_of(info);
      push(in);
    };
    ro.on_instance_gone = [this](const auto& info) {
      if (info.instance_state != eprosima::fastdds::dds::NOT_ALIVE_DISPOSED_INSTANCE_STATE) return;
      RegistryInput gone;
      gone.removed = true;
      gone.sequence = dds::sequence_of(info);
      {
        std::lock_guard<std::mutex> lock(registry_mutex);
        auto it = registry_handles.find(writer_id(info.instance_handle));
        if (it == registry_handles.end()) return;
        gone.victim_id = it->second;
        registry_handles.erase(it);
      }
      push(gone);
    };
    registry_reader =
        std::make_unique<dds::Reader<msg::VictimRecord_PubSubType>>(participant, dds::topic::kVictimRegistry, ro);
    if (sequencer) {
      dds::Reader<msg::WorldInfo_PubSubType>::Options wo;
      wo.on_sample = [this](const msg::WorldInfo_& w, const auto&) {
        std::vector<std::string> ids;
        for (const auto& r : w.robots()) ids.push_back(r.robot_id());
        {
          std::lock_guard<std::mutex> lock(queue_mutex);
          team_inbox = std::move(ids);
        }
        queue_cv.notify_one();
      };
      world_reader = std::make_unique<dds::Reader<msg::WorldInfo_PubSubType>>(participant, dds::topic::kWorldInfo, wo);
      lockstep::node::RegistryProgressReader::Options po;
      po.on_progress = [this](const lockstep::Progress& pr) {
        {
          std::lock_guard<std::mutex> lock(queue_mutex);
          progress_inbox.push_back(pr);
        }
        queue_cv.notify_one();
      };
      registry_progress_reader = std::make_unique<lockstep::node::RegistryProgressReader>(participant, po);
      progress_writer = std::make_unique<lockstep::node::AlertProgressWriter>(participant);
    }
  }

  // Lockstep: after the alerts it covers (the operator waits for both before deciding at a tick).
  void publish_progress() {
    if (!progress_writer) return;
    if (const std::optional<Tick> through = service.evaluated_through()) progress_writer->publish(*through, alert_sequence);
  }

  // Real time: a service that fell behind decides from each robot's newest inputs (conflate_backlog),
  // said in the log at most every 10 s with how many it dropped.
  const std::size_t backlog_limit = static_cast<std::size_t>(profile.intervention.lag_conflate_ticks) *
                                    profile.robot_ids().size() * 5;
  std::size_t backlog_dropped = 0;
  std::chrono::steady_clock::time_point backlog_said{};
  void catch_up(std::vector<Input>& batch) {
    const std::size_t waiting = batch.size();
    const BacklogConflation c = conflate_backlog(batch, backlog_limit);
    if (c.dropped == 0) return;
    backlog_dropped += c.dropped;
    const auto now = std::chrono::steady_clock::now();
    if (now - backlog_said < std::chrono::seconds(10)) return;
    log::warn("intervention") << "behind real time: " << waiting << " inputs waited (more than "
                              << profile.intervention.lag_conflate_ticks << " ticks of the fleet's); dropped "
                              << backlog_dropped << " superseded frames, commands and states since the last note, "
                              << "deciding from each robot's newest";
    backlog_said = now;
    backlog_dropped = 0;
  }

  template <class PubSubT>
  void subscribe(std::unique_ptr<dds::Reader<PubSubT>>& reader, std::string_view topic) {
    typename dds::Reader<PubSubT>::Options o;
    o.on_sample = [this](const typename PubSubT::type& m, const auto&) { push(from_msg(m)); };
    reader = std::make_unique<dds::Reader<PubSubT>>(participant, topic, o);
  }

  void push(Input in) {
    {
      std::lock_guard<std::mutex> lock(queue_mutex);
      queue.push_back(std::move(in));
    }
    queue_cv.notify_one();
  }

  void handle(const Input& in, ServiceOutput& out) {
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, FrameInput>) service.on_frame(v, out);
          else if constexpr (std::is_same_v<T, CommandInput>) service.on_command(v, out);
          else if constexpr (std::is_same_v<T, StatusInput>) service.on_status(v, out);
          else if constexpr (std::is_same_v<T, WriterLivelinessInput>) {
            if (!v.alive) log::debug("intervention") << "status writer " << v.writer << " lost liveliness";
            service.on_writer_liveliness(v, out);
          } else if constexpr (std::is_same_v<T, SimStateInput>) service.on_sim_state(v, out);
          else if constexpr (std::is_same_v<T, CandidatesInput>) service.on_candidates(v, out);
          else if constexpr (std::is_same_v<T, RegistryInput>) service.on_registry(v, out);
          else if constexpr (std::is_same_v<T, ClockInput>) service.on_clock(v, out);
          else if constexpr (std::is_same_v<T, FleetInput>) service.on_fleet(v, out);
          else if constexpr (std::is_same_v<T, AlertCommandInput>) service.on_alert_command(v, out);
        },
        in);
  }

  void publish(ServiceOutput& out) {
    for (const auto& w : out.warnings) log::warn("intervention") << w;
    for (std::size_t i = 0; i < out.alerts.size(); ++i) {
      const Alert& a = out.alerts[i];
      log::info("intervention") << alert_event_name(out.kinds[i]) << " " << a.recogniser << " #" << a.id << " ("
                                << severity_name(a.severity) << ") for " << a.robot_id << ": " << a.message
                                << (a.state == AlertState::kResolved ? " [resolved by " + a.resolved_by + "]" : "");
      if (const std::uint64_t seq = alert_writer.write_sequenced(to_msg(a)))
        alert_sequence = seq;
      else
        log::error("intervention") << "could not publish alert #" << a.id;
    }
    for (std::uint64_t id : out.retired) {
      msg::Alert_ key;
      key.alert_id(id);
      alert_writer.unregister(key);
    }
    for (const auto& s : out.attention) attention_writer.write(to_msg(s));
    for (const auto& r : out.replies) {
      if (!r.accepted)
        log::info("intervention") << "refused alert command '" << r.command_id << "' from '" << r.operator_id
                                  << "': " << r.reason;
      reply_writer.write(to_msg(r));
    }
    out.clear();
  }

  /// Lockstep: when the tick the sequencer waits for may go incomplete (the loop's).
  lockstep::node::LiveRelease release{profile.sim.clock.lockstep_timeout_s, profile.sim.clock.lockstep_wedged_s};

  // Lockstep: hands the service every complete tick, in order. A tick still incomplete after the
  // lockstep timeout (a lost frame, a controller that never answered it) goes as it is, counted.
  void release_ticks(std::vector<Input>& released) {
    ServiceOutput out;
    for (;;) {
      released.clear();
      release.waiting_for(sequencer->next_tick());
      bool ok = sequencer->release(released);
      // A tick goes incomplete only once the sim moved past it (it gave up on a gone controller),
      // not while it still waits there for a slow one (common/lockstep/peer_wait.h).
      if (!ok && sequencer->holding() && release.may_force()) {
        const std::string why = sequencer->missing();
        ok = sequencer->release(released, true);
        if (ok && (sequencer->forced() == 1 || sequencer->forced() % 100 == 0))
          log::warn("intervention") << "lockstep: released " << why << " missing (" << sequencer->forced()
                                    << " incomplete tick(s)): this run's alerts are not reproducible";
      }
      if (!ok) return;
      for (const Input& in : released) {
        handle(in, out);
        if (!out.empty()) publish(out);
      }
    }
  }

  void run(double max_wall_s) {
    std::string names;
    for (const auto& n : service.recogniser_names()) names += (names.empty() ? "" : ", ") + n;
    log::info("intervention") << service.recogniser_names().size() << " recogniser(s) active (" << names
                              << "); perception memory " << service.memory_depth() << " cycles";
    ServiceOutput out;
    service.restore(replay, out);
    replay = JournalReplay{};
    publish(out);
    const auto start = std::chrono::steady_clock::now();
    std::vector<Input> batch, released;
    std::optional<std::vector<std::string>> team;
    std::vector<lockstep::Progress> progress;
    release.begin();
    while (node::keep_running(stopping, start, max_wall_s)) {
      {
        std::unique_lock<std::mutex> lock(queue_mutex);
        queue_cv.wait_for(lock, std::chrono::milliseconds(50), [this] { return !queue.empty() || stopping.load(); });
        batch.swap(queue);
        team.swap(team_inbox);
        progress.swap(progress_inbox);
      }
      if (!sequencer) catch_up(batch);
      if (sequencer) {
        if (team) {
          sequencer->set_team(std::move(*team));
          team.reset();
        }
        for (const auto& pr : progress) sequencer->registry().on_progress(pr);
        progress.clear();
      }
      for (const Input& in : batch) {
        if (const auto* c = std::get_if<ClockInput>(&in)) release.sim_at(c->tick);
        if (sequencer && sequencer->hold(in)) continue;
        handle(in, out);
        if (!out.empty()) publish(out);
      }
      if (sequencer) release_ticks(released);
      publish_progress();  // also after a tick released on the timeout, with no new input
      batch.clear();
    }
    log::info("intervention") << "stopped"
                              << (sequencer ? " (lockstep: " + std::to_string(sequencer->forced()) +
                                                  " tick(s) released incomplete, " + std::to_string(sequencer->late()) +
                                                  " input(s) late)"
                                            : std::string());
  }
};

InterventionNode::InterventionNode(const Profile& p) : impl_(std::make_unique<Impl>(p)) {}
InterventionNode::~InterventionNode() = default;
void InterventionNode::run(double max_wall_s) { impl_->run(max_wall_s); }
void InterventionNode::stop() {
  impl_->stopping.store(true);
  impl_->queue_cv.notify_all();
}

}  // namespace usar::intervention
