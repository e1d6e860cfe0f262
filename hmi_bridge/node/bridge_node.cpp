#include "hmi_bridge/node/bridge_node.h"

#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/behaviourPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/fleetPubSubTypes.h>
#include <usar_idl/geometry_msgsPubSubTypes.h>
#include <usar_idl/mapPubSubTypes.h>
#include <usar_idl/nav_msgsPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>
#include <usar_idl/bundle.h>

#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <nlohmann/json.hpp>
#include <thread>

#include "common/core/log.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "common/dds/perception_convert.h"
#include "common/lockstep/node/progress_topics.h"
#include "common/lockstep/tick_order.h"
#include "system/node/node_main.h"
#include "hmi_bridge/core/command_gateway.h"
#include "hmi_bridge/core/fleet_knowledge.h"
#include "hmi_bridge/core/fleet_view.h"
#include "hmi_bridge/core/foxglove/viz.h"
#include "hmi_bridge/core/json_commands.h"
#include "hmi_bridge/core/merged_map.h"
#include "hmi_bridge/core/victim_registry.h"
#include "hmi_bridge/convert/bridge_convert.h"
#include "hmi_bridge/node/cdr_forward.h"
#include "hmi_bridge/server/ws_server.h"

#ifndef USAR_WEB_ROOT
#define USAR_WEB_ROOT ""
#endif

namespace usar::bridge {

using dds::TopicInfo;
using Clock = std::chrono::steady_clock;

namespace {

// WebSocket channel ids: DDS passthrough (CDR) below 100, visualisation from 100.
enum : std::uint32_t {
  kChClock = 1,
  kChWorld,
  kChStatus,
  kChSensors,
  kChSimState,
  kChAlerts,
  kChAttention,
  kChBehaviours,
  kChCandidates,
  kChRegistry,
  kChFleet,
  kChInteractions,
  kChReplies,
  kChMapUpdates,
  kChMergedMap,
  kChVizScene = 100,
  kChVizTf,
  kChVizMap,
  kChVizScanBase = 1000,
};

CommandGateway::Options gateway_options(const Profile& p) {
  CommandGateway::Options o;
  o.reply_timeout_s = p.hmi.reply_timeout_s;
  o.joystick_idle_s = p.controller.teleop.joystick_timeout_s;
  o.limits.max_command_bytes = static_cast<std::size_t>(p.hmi.max_command_bytes);
  o.limits.max_waypoints = static_cast<std::size_t>(p.hmi.max_waypoints_per_command);
  o.lockstep = p.sim.clock.mode == sim::ClockMode::kLockstep;
  return o;
}

std::string web_root(const Profile& p) {
  if (!p.hmi.web_root.empty()) return p.hmi.web_root;
  if (const char* env = std::getenv("USAR_WEB_ROOT"); env != nullptr && *env != '\0') return env;
  return USAR_WEB_ROOT;
}

}  // namespace

struct BridgeNode::Impl {
  // Full map snapshots can be large: sent from Fast DDS's own thread.
  static dds::Writer<msg::MapUpdate_PubSubType>::Options asynchronous() {
    dds::Writer<msg::MapUpdate_PubSubType>::Options o;
    o.asynchronous = true;
    return o;
  }

  const Profile& profile;
  dds::Participant participant;
  // The topics the bridge passes on to WebSocket clients are read with RawCdr type support, so
  // the bytes go out as DDS delivered them (never re-encoded). MapUpdate_ is also written here
  // (the merged map): its raw support must be registered before that writer exists.
  const bool raw_map_type = (participant.register_type<dds::RawCdr<msg::MapUpdate_PubSubType>>(), true);

  // Forwarding validated commands, and answering the operator.
  dds::Writer<msg::JoystickCommand_PubSubType> fwd_joystick{participant, dds::topic::kRobotJoystick};
  dds::Writer<msg::WaypointCommand_PubSubType> fwd_waypoints{participant, dds::topic::kRobotWaypoints};
  dds::Writer<msg::BehaviourCommand_PubSubType> fwd_behaviour{participant, dds::topic::kRobotBehaviour};
  dds::Writer<msg::ModeCommand_PubSubType> fwd_mode{participant, dds::topic::kRobotMode};
  dds::Writer<msg::EmergencyStop_PubSubType> fwd_estop{participant, dds::topic::kRobotEstop};
  dds::Writer<msg::AlertCommand_PubSubType> fwd_alert{participant, dds::topic::kInterventionCommands};
  dds::Writer<msg::CommandReply_PubSubType> reply_writer{participant, dds::topic::kOpReplies};
  // Aggregation.
  dds::Writer<msg::FleetState_PubSubType> fleet_writer{participant, dds::topic::kFleet};
  dds::Writer<msg::VictimRecord_PubSubType> registry_writer{participant, dds::topic::kVictimRegistry};
  // Lockstep: how far the registry is decided, so the controllers can wait for it (ProgressGate).
  // Created after the candidates reader (subscribe()): a lockstep controller that sees it matched
  // knows this bridge's reader exists, and holds its first tick until then (controller.md).
  std::unique_ptr<lockstep::node::RegistryProgressWriter> progress_writer;
  dds::Writer<msg::InteractionCounts_PubSubType> interaction_writer{participant, dds::topic::kInteractions};
  dds::Writer<msg::MapUpdate_PubSubType> merged_writer{participant, dds::topic::kMergedMap, asynchronous()};
  std::unique_ptr<dds::Writer<nav_msgs::msg::dds_::OccupancyGrid_PubSubType>> ros_map;

  std::vector<std::shared_ptr<void>> readers;  // every reader, destroyed before the participant

  // Core state, guarded by `mutex` (DDS listener threads, the network thread and the periodic thread).
  std::mutex mutex;
  /// Guards the merged map (merged, map_merging, merged_seq, last_snapshot, periodic_map,
  /// bad_input_log) and orders merged-map broadcasts with late-joiner snapshots. Taken before
  /// `mutex`, never inside it: merging and full snapshots take milliseconds, and the DDS threads
  /// that deliver every robot's status must not wait for them.
  std::mutex map_order_mutex;
  std::atomic<std::int64_t> sim_ns{0};  ///< sim_now.ns, for ts() without the mutex
  log::Throttle bad_input_log{std::chrono::seconds(10)};  ///< reports of bad map updates, per source
  std::condition_variable clock_cv;  ///< lockstep: a new sim tick arrived
  FleetKnowledge knowledge;
  CommandGateway gateway;
  VictimRegistry registry;
  FleetView fleet;
  SimTime sim_now;
  Tick sim_tick = 0;
  std::uint64_t published_interactions_version = 0;
  MergedMap merged;  ///< guarded by map_order_mutex
  std::optional<lockstep::TickOrdered<std::vector<Candidate>>> candidate_order;  ///< lockstep only
  std::uint64_t registry_sequence = 0;  ///< RTPS sequence number of the newest registry record (guarded by mutex)
  std::uint64_t stale_releases_logged = 0;
  struct PendingMapUpdate {
    std::string source;
    GridGeometry geometry;
    Tick tick = 0;
    std::vector<std::uint32_t> cells;
    std::vector<std::int8_t> values;
  };
  std::mutex map_inbox_mutex;               ///< guards map_inbox only (taken alone or after `mutex`)
  std::vector<PendingMapUpdate> map_inbox;  ///< received, not yet merged
  std::vector<PendingMapUpdate> map_merging;
  static constexpr std::size_t kMaxMapInbox = 100000;
  std::uint64_t map_inbox_dropped = 0;  ///< guarded by map_inbox_mutex
  std::uint32_t merged_seq = 0;
  Clock::time_point last_snapshot = Clock::now();
  msg::MapUpdate_ periodic_map;  ///< the periodic thread's merged-map sample (see publish_map)
  std::map<std::string, std::uint32_t> scan_channels;

  std::unique_ptr<WsServer> ws;
  LatestPerInstance cache;
  std::atomic<bool> stopping{false};
  std::atomic<std::uint64_t> ws_command_counter{0};

  explicit Impl(const Profile& p)
      : profile(p),
        participant(p.dds, p.qos, p.time_scale(), "usar_hmi_bridge"),
        gateway(gateway_options(p)),
        registry(p.hmi.victim_merge_distance_m),
        merged(p.controller.map.black_threshold) {
    for (const auto& id : p.robot_ids()) knowledge.robot_seen(id);
    if (p.sim.clock.mode == sim::ClockMode::kLockstep) candidate_order.emplace(p.robot_ids());
    if (p.ros2.enabled)
      ros_map = std::make_unique<dds::Writer<nav_msgs::msg::dds_::OccupancyGrid_PubSubType>>(participant, dds::topic::kRosMap);
    if (p.hmi.foxglove.enabled) start_server();
    subscribe();
    auto progress = std::make_unique<lockstep::node::RegistryProgressWriter>(participant);
    std::lock_guard<std::mutex> lock(mutex);  // the candidates callback (a DDS thread) may be running already
    progress_writer = std::move(progress);
  }

  ~Impl() {
    stopping = true;
    if (ws) ws->stop();
    readers.clear();
  }

  std::uint64_t ts() const { return static_cast<std::uint64_t>(std::max<std::int64_t>(0, sim_ns.load())); }

  // ------------------------------------------------------------------ WebSocket
  void start_server() {
    WsServer::Options o;
    o.ws_host = profile.hmi.foxglove.host;
    o.ws_port = profile.hmi.foxglove.port;
    o.http_enabled = profile.hmi.http.enabled;
    o.http_host = profile.hmi.http.host;
    o.http_port = profile.hmi.http.port;
    o.web_root = web_root(profile);
    o.queue_frames = static_cast<std::size_t>(profile.hmi.client_queue_frames);
    nlohmann::json cfg{{"profile", profile.name}, {"robots", profile.robot_ids()}, {"ws_path", "/ws"},
                       {"foxglove_port", profile.hmi.foxglove.port}, {"identify_range_m", profile.sim.camera.identify_range_m},
                       {"camera_fov_rad", deg_to_rad(profile.sim.camera.fov_deg)}, {"robot_size_m", profile.sim.robot.size_m},
                       {"max_linear", profile.sim.robot.max_linear}, {"max_angular", profile.sim.robot.max_angular}};
    o.config_json = cfg.dump();
    WsServer::Callbacks cb;
    cb.on_client_message = [this](std::uint64_t client, const foxglove::ClientChannel& ch, std::string_view payload) {
      on_client_message(client, ch, payload);
    };
    cb.on_subscribe = [this](std::uint64_t client, std::uint32_t channel) {
      if (channel == kChMergedMap) {
        // A late subscriber gets the whole merged map at once, numbered like the last broadcast so
        // the next broadcast (+1) follows it for this client and the others see no gap.
        // map_order_mutex keeps it after the broadcast the periodic thread may be sending.
        std::lock_guard<std::mutex> order(map_order_mutex);
        Tick tick = 0;
        {
          std::lock_guard<std::mutex> lock(mutex);
          tick = sim_tick;
        }
        msg::MapUpdate_ m;
        merged_message(true, merged_seq, tick, m);  // the updates still in the inbox follow in the next broadcast
        ws->publish_to(client, channel, ts(), to_cdr<msg::MapUpdate_PubSubType>(m));
        return;
      }
      cache.send_to(*ws, client, channel, ts());
    };
    ws = std::make_unique<WsServer>(o, cb);
    ws->start();
    const std::string bundle(usar::idl::bundle());
    auto cdr = [&](std::uint32_t id, std::string_view topic, std::string_view type) {
      return foxglove::Channel{id, std::string(topic), "cdr", std::string(type), bundle, "omgidl"};
    };
    auto viz = [&](std::uint32_t id, const std::string& topic, const std::string& type) {
      return foxglove::Channel{id, topic, "json", type, foxglove::json_schema(type), "jsonschema"};
    };
    std::vector<foxglove::Channel> channels{
        cdr(kChClock, dds::topic::kClock, dds::type::kSimClock),
        cdr(kChWorld, dds::topic::kWorldInfo, dds::type::kWorldInfo),
        cdr(kChStatus, dds::topic::kStatus, dds::type::kRobotStatus),
        cdr(kChSensors, dds::topic::kSensors, dds::type::kSensorFrame),
        cdr(kChSimState, dds::topic::kSimRobotState, dds::type::kSimRobotState),
        cdr(kChAlerts, dds::topic::kAlerts, dds::type::kAlert),
        cdr(kChAttention, dds::topic::kAttention, dds::type::kAttentionState),
        cdr(kChBehaviours, dds::topic::kBehaviours, dds::type::kBehaviourSet),
        cdr(kChCandidates, dds::topic::kVictimCandidates, dds::type::kVictimCandidates),
        cdr(kChRegistry, dds::topic::kVictimRegistry, dds::type::kVictimRecord),
        cdr(kChFleet, dds::topic::kFleet, dds::type::kFleetState),
        cdr(kChInteractions, dds::topic::kInteractions, dds::type::kInteractionCounts),
        cdr(kChReplies, dds::topic::kOpReplies, dds::type::kCommandReply),
        cdr(kChMapUpdates, dds::topic::kMapUpdates, dds::type::kMapUpdate),
        cdr(kChMergedMap, dds::topic::kMergedMap, dds::type::kMapUpdate),
        viz(kChVizScene, "/viz/scene", "foxglove.SceneUpdate"),
        viz(kChVizMap, "/viz/map", "foxglove.Grid"),
        viz(kChVizTf, "/viz/tf", "foxglove.FrameTransforms"),
    };
    std::uint32_t n = 0;
    for (const auto& id : profile.robot_ids()) {
      scan_channels[id] = kChVizScanBase + n;
      channels.push_back(viz(kChVizScanBase + n++, "/viz/" + id + "/scan", "foxglove.LaserScan"));
    }
    ws->add_channels(channels);
    log::info("hmi") << "Foxglove WebSocket on ws://" << profile.hmi.foxglove.host << ":" << ws->ws_port()
                     << (profile.hmi.http.enabled ? "; operator console on http://" + profile.hmi.http.host + ":" +
                                                        std::to_string(ws->http_port()) + "/"
                                                  : std::string());
  }

  /// Passes a sample read with RawCdr type support on to WebSocket clients, as received.
  void forward_raw(std::uint32_t channel, const std::string& cdr, bool droppable, const std::string& cache_key = {}) {
    if (!ws || cdr.empty()) return;
    ws->publish(channel, ts(), cdr, droppable);
    if (!cache_key.empty()) cache.put(channel, cache_key, cdr);  // durable: for late subscribers
  }

  template <class PubSubT>
  void forward_ws(std::uint32_t channel, const typename PubSubT::type& m, bool droppable,
                  const std::string& cache_key = {}) {
    if (!ws) return;
    if (cache_key.empty()) {
      ws->publish_lazy(channel, ts(), [&] { return to_cdr<PubSubT>(m); }, droppable);
      return;
    }
    forward_raw(channel, to_cdr<PubSubT>(m), droppable, cache_key);  // durable: cached for late subscribers either way
  }

  // ------------------------------------------------------------------ commands
  // Every operator command, from DDS or a WebSocket client, goes through here: the gateway
  // decides, the node carries out what it returned.
  void handle(const OperatorCommand& c, std::uint64_t ws_client) {
    std::lock_guard<std::mutex> lock(mutex);
    execute(gateway.handle(c, ws_client, knowledge, registry, decision_now(), Clock::now()));
  }

  // Carries out the gateway's actions in order (caller holds the mutex).
  void execute(const GatewayActions& actions) {
    for (const auto& a : actions) {
      if (const auto* f = std::get_if<ForwardAction>(&a)) forward(*f);
      if (const auto* v = std::get_if<PublishVictimAction>(&a)) publish_victim(v->victim_id);
      if (std::holds_alternative<PublishRegistryProgressAction>(a)) publish_registry_progress(true);
      if (const auto* r = std::get_if<ReplyAction>(&a)) send_reply(*r);
    }
  }

  void forward(const ForwardAction& f) {
    std::visit(
        [&](const auto& cmd) {
          using T = std::decay_t<decltype(cmd)>;
          if constexpr (std::is_same_v<T, JoystickCommand>) fwd_joystick.write(to_msg(cmd));
          if constexpr (std::is_same_v<T, WaypointCommand>) fwd_waypoints.write(to_msg(cmd));
          if constexpr (std::is_same_v<T, BehaviourCommand>) fwd_behaviour.write(to_msg(cmd));
          if constexpr (std::is_same_v<T, ModeCommand>) fwd_mode.write(to_msg(cmd));
          if constexpr (std::is_same_v<T, EstopCommand>) fwd_estop.write(to_msg(cmd));
          if constexpr (std::is_same_v<T, AlertCommand>) fwd_alert.write(to_msg(cmd));
        },
        f.command);
  }

  // The single place a reply leaves the bridge (caller holds the mutex).
  void send_reply(const ReplyAction& a) {
    const Reply& r = a.reply;
    if (!r.accepted)
      log::info("hmi") << "rejected " << r.command_kind << " '" << r.command_id << "' from " << r.operator_id << ": "
                       << r.reason;
    if (a.publish_counts) {
      // Lockstep: the counts at once, stamped with the decision tick (the trials score each row
      // with the counts as of its tick; a periodic sample stamped with this bridge's clock could
      // carry a later decision's counts under an earlier time).
      for (const auto& snap : a.counts) {
        const auto m = to_msg(snap, decision_now());
        interaction_writer.write(m);
        forward_ws<msg::InteractionCounts_PubSubType>(kChInteractions, m, false, snap.operator_id);
      }
    }
    const auto m = to_msg(r, sim_now);
    reply_writer.write(m);
    forward_ws<msg::CommandReply_PubSubType>(kChReplies, m, false);
    if (ws && a.ws_client != 0 && !r.accepted)
      ws->send_status(a.ws_client, foxglove::StatusLevel::kWarning,
                      r.command_kind + " '" + r.command_id + "' rejected: " + r.reason);
  }

  void on_verdict(const msg::CommandReply_& m) {
    std::lock_guard<std::mutex> lock(mutex);
    execute(gateway.verdict(from_msg(m), Clock::now()));
  }

  template <class M>
  void on_command_msg(const M& m) {
    Converted c = from_msg(m);
    if (auto* why = std::get_if<std::string>(&c)) {
      // Malformed (e.g. an out-of-range enum): still exactly one reply.
      std::lock_guard<std::mutex> lock(mutex);
      execute(gateway.malformed(header_of(m), *why, Clock::now()));
      return;
    }
    handle(std::get<OperatorCommand>(c), 0);
  }

  void on_client_message(std::uint64_t client, const foxglove::ClientChannel& ch, std::string_view payload) {
    if (payload.size() > gateway.limits().max_command_bytes) {
      ws->send_status(client, foxglove::StatusLevel::kWarning,
                      "message on '" + ch.topic + "' is " + std::to_string(payload.size()) + " bytes; at most " +
                          std::to_string(gateway.limits().max_command_bytes) + " allowed");
      std::lock_guard<std::mutex> lock(mutex);
      gateway.refuse_message("ws-" + std::to_string(client));
      return;
    }
    JsonCommand parsed;
    if (const auto kind = operator_kind(ch.topic)) {
      parsed = ch.encoding == "json" ? parse_operator_json(*kind, payload) : parse_operator_cdr(*kind, payload);
    } else if (ch.encoding != "json") {
      ws->send_status(client, foxglove::StatusLevel::kWarning, "topic '" + ch.topic + "' accepts JSON only");
      return;
    } else {
      // Standard panels: Foxglove's Teleop (Twist on /<robot>/cmd_vel) and a 3D panel's pose tool.
      const std::string op = "foxglove-" + std::to_string(client);
      const std::string cid = op + "-" + std::to_string(++ws_command_counter);
      std::string robot = robot_of_topic(ch.topic, "cmd_vel");
      const TopicInfo* t = dds::find_topic(ch.topic);
      if (robot.empty() && t != nullptr && t->name == dds::topic::kRosCmdVel)
        robot = ch.topic.substr(3, ch.topic.size() - 3 - std::string("/cmd_vel").size());
      if (!robot.empty()) {
        parsed = parse_twist_json(payload, {cid, op, robot}, profile.sim.robot.max_linear, profile.sim.robot.max_angular);
      } else if (ch.topic == "/goal_pose" || ch.topic == "/move_base_simple/goal" || ch.topic == dds::topic::kRosGoalPose) {
        std::string selected;
        {
          std::lock_guard<std::mutex> lock(mutex);
          selected = gateway.selected_by(op);
        }
        parsed = parse_goal_pose_json(payload, {cid, op, selected});
      } else {
        parsed = JsonCommandError{"topic '" + ch.topic +
                                  "' does not accept client messages (accepted: the operator topics, "
                                  "/<robot>/cmd_vel, /goal_pose)"};
      }
    }
    if (auto* err = std::get_if<JsonCommandError>(&parsed)) {
      ws->send_status(client, foxglove::StatusLevel::kWarning, "message on '" + ch.topic + "' refused: " + err->reason);
      std::lock_guard<std::mutex> lock(mutex);
      gateway.refuse_message("ws-" + std::to_string(client));
      return;
    }
    handle(std::get<OperatorCommand>(parsed), client);
  }

  // CDR-encoded operator commands from a WebSocket client: the same bytes a DDS writer would send.
  // The command kind of an operator-API topic (rt/usar/operator/<kind>), if it is one.
  static std::optional<CommandKind> operator_kind(std::string_view topic) {
    static const std::pair<std::string_view, CommandKind> kTopics[] = {
        {dds::topic::kOpSelect, CommandKind::kSelect},       {dds::topic::kOpJoystick, CommandKind::kJoystick},
        {dds::topic::kOpWaypoints, CommandKind::kWaypoints}, {dds::topic::kOpBehaviour, CommandKind::kBehaviour},
        {dds::topic::kOpMode, CommandKind::kMode},           {dds::topic::kOpEstop, CommandKind::kEstop},
        {dds::topic::kOpLabel, CommandKind::kLabel},         {dds::topic::kOpAlert, CommandKind::kAlert}};
    for (const auto& [t, k] : kTopics)
      if (t == topic) return k;
    return std::nullopt;
  }

  JsonCommand parse_operator_cdr(CommandKind kind, std::string_view payload) {
    auto decode = [&](auto type, auto msg_v) -> JsonCommand {
      using Msg = decltype(msg_v);
      eprosima::fastrtps::rtps::SerializedPayload_t p(static_cast<std::uint32_t>(payload.size()));
      std::memcpy(p.data, payload.data(), payload.size());
      p.length = static_cast<std::uint32_t>(payload.size());
      Msg m;
      bool ok = false;
      try {
        ok = type.deserialize(&p, &m);
      } catch (const std::exception&) {
        ok = false;
      }
      if (!ok) return JsonCommandError{std::string("the CDR payload does not decode as ") + type.getName()};
      Converted c = from_msg(m);
      if (auto* why = std::get_if<std::string>(&c)) return JsonCommandError{"malformed command: " + *why};
      return std::get<OperatorCommand>(c);
    };
    switch (kind) {
      case CommandKind::kSelect: return decode(msg::SelectRobot_PubSubType{}, msg::SelectRobot_{});
      case CommandKind::kJoystick: return decode(msg::JoystickCommand_PubSubType{}, msg::JoystickCommand_{});
      case CommandKind::kWaypoints: return decode(msg::WaypointCommand_PubSubType{}, msg::WaypointCommand_{});
      case CommandKind::kBehaviour: return decode(msg::BehaviourCommand_PubSubType{}, msg::BehaviourCommand_{});
      case CommandKind::kMode: return decode(msg::ModeCommand_PubSubType{}, msg::ModeCommand_{});
      case CommandKind::kEstop: return decode(msg::EmergencyStop_PubSubType{}, msg::EmergencyStop_{});
      case CommandKind::kLabel: return decode(msg::VictimLabelCommand_PubSubType{}, msg::VictimLabelCommand_{});
      case CommandKind::kAlert: return decode(msg::AlertCommand_PubSubType{}, msg::AlertCommand_{});
    }
    return JsonCommandError{"unknown command kind"};
  }

  // Lockstep, after the records it covers: the controllers (and the trials' operator) wait for
  // both before using a tick's entries. `again`: the same tick, with records added to it since
  // (an operator's label, decided at the released tick).
  void publish_registry_progress(bool again) {
    if (progress_writer) progress_writer->publish(candidate_order->released_through(), registry_sequence, again);
  }

  // When an operator's action is decided (caller holds the mutex). In lockstep the trials'
  // operator acts while the sim waits for it at a tick, so nothing of a later tick has been
  // released: the registry's released tick, not this bridge's clock (which the sim's clock
  // samples reach at their own time), so every run stamps the action alike.
  SimTime decision_now() const {
    return candidate_order ? tick_start(candidate_order->released_through(), profile.sim.clock.tick_s) : sim_now;
  }

  void publish_victim(std::uint32_t id) {
    const VictimRecord* r = registry.find(id);
    if (!r) return;
    knowledge.set_victim({r->id, r->label});
    const auto m = to_msg(*r);
    if (const std::uint64_t seq = registry_writer.write_sequenced(m)) registry_sequence = seq;
    forward_ws<msg::VictimRecord_PubSubType>(kChRegistry, m, false, std::to_string(id));
  }

  // ------------------------------------------------------------------ DDS inputs
  template <class PubSubT, class F>
  void reader(std::string_view topic, F on_sample) {
    typename dds::Reader<PubSubT>::Options o;
    o.on_sample = [on_sample](const typename PubSubT::type& m, const auto&) { on_sample(m); };
    readers.push_back(std::make_shared<dds::Reader<PubSubT>>(participant, topic, o));
  }

  /// A reader whose samples keep their received CDR bytes (dds::WithCdr), for forwarding.
  template <class PubSubT, class F>
  void raw_reader(std::string_view topic, F on_sample) {
    using Raw = dds::RawCdr<PubSubT>;
    typename dds::Reader<Raw>::Options o;
    o.on_sample = [on_sample](const typename Raw::type& m, const auto&) { on_sample(m); };
    readers.push_back(std::make_shared<dds::Reader<Raw>>(participant, topic, o));
  }

  void subscribe() {
    reader<msg::SelectRobot_PubSubType>(dds::topic::kOpSelect, [this](const auto& m) { on_command_msg(m); });
    reader<msg::JoystickCommand_PubSubType>(dds::topic::kOpJoystick, [this](const auto& m) { on_command_msg(m); });
    reader<msg::WaypointCommand_PubSubType>(dds::topic::kOpWaypoints, [this](const auto& m) { on_command_msg(m); });
    reader<msg::BehaviourCommand_PubSubType>(dds::topic::kOpBehaviour, [this](const auto& m) { on_command_msg(m); });
    reader<msg::ModeCommand_PubSubType>(dds::topic::kOpMode, [this](const auto& m) { on_command_msg(m); });
    reader<msg::EmergencyStop_PubSubType>(dds::topic::kOpEstop, [this](const auto& m) { on_command_msg(m); });
    reader<msg::VictimLabelCommand_PubSubType>(dds::topic::kOpLabel, [this](const auto& m) { on_command_msg(m); });
    reader<msg::AlertCommand_PubSubType>(dds::topic::kOpAlert, [this](const auto& m) { on_command_msg(m); });
    reader<msg::CommandReply_PubSubType>(dds::topic::kRobotReplies, [this](const auto& m) { on_verdict(m); });
    reader<msg::CommandReply_PubSubType>(dds::topic::kInterventionReplies, [this](const auto& m) { on_verdict(m); });

    raw_reader<msg::SimClock_PubSubType>(dds::topic::kClock, [this](const dds::WithCdr<msg::SimClock_>& m) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        sim_now = dds::from_msg(m.stamp());
        sim_ns = sim_now.ns;
        sim_tick = m.tick();
      }
      clock_cv.notify_one();
      forward_raw(kChClock, m.cdr, true);
    });
    raw_reader<msg::WorldInfo_PubSubType>(dds::topic::kWorldInfo, [this](const dds::WithCdr<msg::WorldInfo_>& m) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        knowledge.set_arena(m.width(), m.height());
        for (const auto& r : m.robots()) knowledge.robot_seen(r.robot_id());
      }
      forward_raw(kChWorld, m.cdr, false, "world");
    });
    raw_reader<msg::RobotStatus_PubSubType>(dds::topic::kStatus, [this](const dds::WithCdr<msg::RobotStatus_>& s) {
      const RobotStatus r = dds::from_msg(s);
      {
        std::lock_guard<std::mutex> lock(mutex);
        knowledge.robot_seen(r.robot_id);
        fleet.update_status(r, Clock::now());
      }
      forward_raw(kChStatus, s.cdr, true);
    });
    // Sensor frames and the sim's robot states only pass through to WebSocket clients: without
    // the WebSocket server (headless trials) the bridge does not subscribe to them at all.
    if (ws) {
      raw_reader<msg::SensorFrame_PubSubType>(dds::topic::kSensors, [this](const dds::WithCdr<msg::SensorFrame_>& f) {
        forward_raw(kChSensors, f.cdr, true);
        auto it = scan_channels.find(f.robot_id());
        if (it == scan_channels.end() || !ws->has_subscribers(it->second)) return;
        Perception p;
        dds::from_frame(f, p);
        ws->publish(it->second, ts(), foxglove::laser_scan(p.stamp, f.robot_id(), p.laser), true);
      });
      raw_reader<msg::SimRobotState_PubSubType>(dds::topic::kSimRobotState, [this](const dds::WithCdr<msg::SimRobotState_>& m) {
        forward_raw(kChSimState, m.cdr, true);
      });
    }
    raw_reader<msg::Alert_PubSubType>(dds::topic::kAlerts, [this](const dds::WithCdr<msg::Alert_>& a) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        knowledge.set_alert({a.alert_id(), a.robot_id(), a.state() != msg::ALERT_RESOLVED,
                             a.state() == msg::ALERT_ACKNOWLEDGED, a.acknowledged_by()});
      }
      forward_raw(kChAlerts, a.cdr, false, std::to_string(a.alert_id()));
    });
    raw_reader<msg::AttentionState_PubSubType>(dds::topic::kAttention, [this](const dds::WithCdr<msg::AttentionState_>& a) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        fleet.update_attention(a.robot_id(), attention_from(a.level()), a.message(), static_cast<int>(a.open_alerts()));
      }
      forward_raw(kChAttention, a.cdr, false, a.robot_id());
    });
    raw_reader<msg::BehaviourSet_PubSubType>(dds::topic::kBehaviours, [this](const dds::WithCdr<msg::BehaviourSet_>& b) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        knowledge.set_behaviours(from_msg(b));
      }
      forward_raw(kChBehaviours, b.cdr, false, b.robot_id());
    });
    // Durable in lockstep, with as many batches per robot as the controllers' writers keep (the
    // topic table): this reader gets every batch, also those written before it matched, and a
    // burst of them is not overwritten before it is taken.
    raw_reader<msg::VictimCandidates_PubSubType>(dds::topic::kVictimCandidates, [this](const dds::WithCdr<msg::VictimCandidates_>& m) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (candidate_order) {
          // Lockstep: in (tick, robot) order, stamped with the candidates' tick, so the registry
          // is the same in every run (the controllers apply it at a fixed delay after that tick).
          candidate_order->add(m.robot_id(), m.tick(), from_msg(m));
          for (auto& b : candidate_order->release())
            for (std::uint32_t id : registry.on_candidates(b.robot, b.data, tick_start(b.tick, profile.sim.clock.tick_s))) publish_victim(id);
          if (candidate_order->stale_releases() != stale_releases_logged) {
            stale_releases_logged = candidate_order->stale_releases();
            if (stale_releases_logged == 1 || stale_releases_logged % 100 == 0) {
              std::string who;
              for (const auto& [robot, t] : candidate_order->newest())
                who += " " + robot + "@" + (t ? std::to_string(*t) : std::string("none"));
              log::warn("hmi") << "victim candidates released without waiting for every robot (" << stale_releases_logged
                               << " time(s)); newest tick per robot:" << who;
            }
          }
          publish_registry_progress(false);
        } else {
          for (std::uint32_t id : registry.on_candidates(m.robot_id(), from_msg(m), sim_now)) publish_victim(id);
        }
      }
      forward_raw(kChCandidates, m.cdr, true);
    });
    raw_reader<msg::MapUpdate_PubSubType>(dds::topic::kMapUpdates, [this](const dds::WithCdr<msg::MapUpdate_>& m) {
      {
        // Merged by the periodic thread (merge_inbox()): the DDS thread that delivers every
        // robot's status must not spend its time merging cells.
        const auto& i = m.info();
        std::lock_guard<std::mutex> lock(map_inbox_mutex);
        if (map_inbox.size() >= kMaxMapInbox) {  // the periodic thread is stalled: lose hits, not memory
          ++map_inbox_dropped;
          return;
        }
        map_inbox.push_back({m.source(), dds::from_msg(i), m.tick(), m.cells(), m.values()});
      }
      // Droppable: a robot's map update only adds hits, and a lost one is made good by the next
      // (map.idl); a full queue drops these before control messages.
      forward_raw(kChMapUpdates, m.cdr, true);
    });
    if (profile.ros2.enabled) {
      for (const auto& id : profile.robot_ids()) {
        reader<geometry_msgs::msg::dds_::Twist_PubSubType>(
            dds::per_robot(dds::topic::kRosCmdVel, id), [this, id](const geometry_msgs::msg::dds_::Twist_& t) {
              const std::string cid = "ros2-cmd_vel-" + std::to_string(++ws_command_counter);
              handle(OperatorCommand{twist_to_joystick({cid, "ros2", id}, t.linear_().x_(), t.angular_().z_(),
                                                       profile.sim.robot.max_linear, profile.sim.robot.max_angular)},
                     0);
            });
      }
      reader<geometry_msgs::msg::dds_::PoseStamped_PubSubType>(
          dds::topic::kRosGoalPose, [this](const geometry_msgs::msg::dds_::PoseStamped_& p) {
            std::string robot;
            {
              std::lock_guard<std::mutex> lock(mutex);
              robot = gateway.controlled_robot();
            }
            WaypointCommand w;
            w.h = {"ros2-goal-" + std::to_string(++ws_command_counter), "ros2", robot};
            w.points.emplace_back(p.pose_().position_().x_(), p.pose_().position_().y_());
            handle(OperatorCommand{w}, 0);
          });
    }
  }

  // ------------------------------------------------------------------ periodic work
  msg::FleetState_ fleet_state(Clock::time_point now) {
    msg::FleetState_ f;
    f.stamp(dds::to_msg(sim_now));
    f.tick(sim_tick);
    f.controlled_robot(gateway.controlled_robot());
    for (const auto& [id, r] : fleet.robots())
      f.robots().push_back(to_msg(r, fleet.online(id, now, std::chrono::seconds(2))));
    return f;
  }

  // The merged map as a MapUpdate_ numbered `seq` into `out`: what changed since the last one, or
  // everything (caller holds the mutex).
  // Caller holds map_order_mutex.
  void merged_message(bool full, std::uint32_t seq, Tick tick, msg::MapUpdate_& out) {
    out.source("merged");
    out.tick(tick);
    out.seq(seq);
    out.full_snapshot(full);
    if (const auto& g = merged.geometry()) out.info(dds::to_msg(*g));
    if (full)
      merged.snapshot(tick, out.cells(), out.values());
    else
      merged.take_changes(tick, out.cells(), out.values());
  }

  // Work the periodic thread prepares under the mutex and carries out after releasing it: DDS
  // writes and WebSocket serialisation can take milliseconds (a full map snapshot is megabytes),
  // and the DDS listeners wait for the mutex.
  using Deferred = std::vector<std::function<void()>>;

  // Applies the robots' map updates received since the last call (caller holds map_order_mutex).
  void merge_inbox() {
    std::uint64_t dropped = 0;
    {
      std::lock_guard<std::mutex> lock(map_inbox_mutex);
      map_merging.swap(map_inbox);
      std::swap(dropped, map_inbox_dropped);
    }
    if (dropped > 0)
      log::warn("hmi") << dropped << " map updates dropped: more than " << kMaxMapInbox << " waited to be merged";
    for (const auto& u : map_merging)
      if (!merged.apply(u.geometry, u.tick, u.cells, u.values))
        if (std::uint64_t held = 0; bad_input_log.allow("map/" + u.source, &held))
          log::warn("hmi") << "map update from " << u.source << " has a different geometry; ignored"
                           << (held ? " (and " + std::to_string(held) + " more since the last report)" : std::string());
    map_merging.clear();
  }

  // Caller holds map_order_mutex (not `mutex`); `tick` and `t` are the sim's tick and time.
  void publish_map(Clock::time_point now, std::uint64_t iteration, Tick tick, SimTime t, Deferred& out) {
    merge_inbox();
    if (!merged.geometry()) return;
    const bool full = std::chrono::duration<double>(now - last_snapshot).count() >= profile.hmi.map_snapshot_period_s;
    if (full) last_snapshot = now;
    // seq counts published samples only (map.idl: a gap means a lost sample, resync).
    // periodic_map is the periodic thread's own: nothing else touches it once the mutex is released.
    merged_message(full, merged_seq + 1, tick, periodic_map);
    if (full || !periodic_map.cells().empty()) {
      ++merged_seq;
      out.emplace_back([this] {
        merged_writer.write(periodic_map);
        forward_ws<msg::MapUpdate_PubSubType>(kChMergedMap, periodic_map, false);
      });
    }
    if (iteration % 20 != 0) return;
    if (ws && ws->has_subscribers(kChVizMap))
      out.emplace_back([this, t, img = merged.display(tick, 0.1)] {
        ws->publish(kChVizMap, ts(), foxglove::grid(t, profile.ros2.map_frame, img));
      });
    if (ros_map) {
      out.emplace_back([this, t, img = merged.display(tick, merged.geometry()->resolution)] {
        // ROS 2 layout: -1 unknown, 50 grey (seen, not yet confirmed), 100 black.
        nav_msgs::msg::dds_::OccupancyGrid_ g;
        g.header_().stamp_(dds::to_msg(t));
        g.header_().frame_id_(profile.ros2.map_frame);
        g.info_().map_load_time_(dds::to_msg(t));
        g.info_().resolution_(static_cast<float>(img.resolution));
        g.info_().width_(img.width);
        g.info_().height_(img.height);
        g.info_().origin_().position_().x_(img.origin_x);
        g.info_().origin_().position_().y_(img.origin_y);
        g.info_().origin_().orientation_().w_(1.0);
        g.data_().resize(img.classes.size());
        for (std::size_t i = 0; i < img.classes.size(); ++i)
          g.data_()[i] = img.classes[i] == 2 ? 100 : img.classes[i] == 1 ? 50 : -1;
        ros_map->write(g);
      });
    }
  }

  std::vector<foxglove::RobotViz> robot_viz(Clock::time_point now) {
    std::vector<foxglove::RobotViz> out;
    for (const auto& [id, r] : fleet.robots()) {
      if (!r.has_status) continue;
      foxglove::RobotViz v;
      v.robot_id = id;
      v.pose = r.status.pose;
      v.controlled = id == gateway.controlled_robot();
      v.needs_attention = r.attention == Attention::kNeedsAttention;
      v.offline = !fleet.online(id, now, std::chrono::seconds(2)) || r.attention == Attention::kOffline;
      v.waypoints = r.status.waypoints;
      v.path = fleet.path(id);
      out.push_back(std::move(v));
    }
    return out;
  }

  void periodic(Clock::time_point now, std::uint64_t iteration) {
    std::lock_guard<std::mutex> order(map_order_mutex);  // held until the merged map is sent (see on_subscribe)
    Deferred out;
    Tick tick = 0;
    SimTime t;
    {
      std::lock_guard<std::mutex> lock(mutex);
      tick = sim_tick;
      t = sim_now;
      execute(gateway.expire(now));
      const int fleet_every = std::max(1, static_cast<int>(20.0 / profile.hmi.fleet_rate_hz));
      if (iteration % static_cast<std::uint64_t>(fleet_every) == 0)
        out.emplace_back([this, f = fleet_state(now)] {
          fleet_writer.write(f);
          forward_ws<msg::FleetState_PubSubType>(kChFleet, f, false, "fleet");
        });
      if (!candidate_order && gateway.counter().version() != published_interactions_version && iteration % 10 == 0) {
        published_interactions_version = gateway.counter().version();
        for (const auto& snap : gateway.counter().snapshot())
          out.emplace_back([this, m = to_msg(snap, sim_now), op = snap.operator_id] {
            interaction_writer.write(m);
            forward_ws<msg::InteractionCounts_PubSubType>(kChInteractions, m, false, op);
          });
      }
      if (ws) {
        if (iteration % 4 == 0 && ws->has_subscribers(kChVizScene)) {
          std::vector<foxglove::VictimViz> victims;
          for (const auto& [id, v] : registry.records()) victims.push_back({id, v.position, v.label});
          out.emplace_back([this, t, robots = robot_viz(now), victims = std::move(victims)] {
            ws->publish(kChVizScene, ts(),
                        foxglove::scene_update(t, profile.ros2.map_frame, profile.sim.robot.size_m, robots, victims));
          });
        }
        if (iteration % 2 == 0 && ws->has_subscribers(kChVizTf))
          out.emplace_back([this, t, robots = robot_viz(now)] {
            ws->publish(kChVizTf, ts(), foxglove::frame_transforms(t, profile.ros2.map_frame, robots));
          });
      }
    }
    // The map outside `mutex` (map_order_mutex is held): 5 Hz; the Foxglove grid and rt/map at 1 Hz.
    if (iteration % 4 == 0) publish_map(now, iteration, tick, t, out);
    if (ws && iteration % 2 == 0) ws->broadcast_time(ts());
    for (auto& f : out) f();
  }

  void run(double max_wall_s) {
    const auto start = Clock::now();
    auto last_print = start;
    std::uint64_t iteration = 0;
    // The periodic work runs every 50 ms: of wall time, or in lockstep of sim
    // time (a lockstep run goes many times faster than real time, and the
    // fleet, map and interaction cadences are the console's, in sim seconds).
    const bool sim_paced = profile.sim.clock.mode == sim::ClockMode::kLockstep;
    while (node::keep_running(stopping, start, max_wall_s)) {
      if (sim_paced) {
        std::uint64_t target = 0;
        {
          std::unique_lock<std::mutex> lock(mutex);
          clock_cv.wait_for(lock, std::chrono::milliseconds(50));
          target = static_cast<std::uint64_t>(std::max(0.0, sim_now.seconds()) / 0.05 + 1e-6);
        }
        // Catch up at most 1 s of sim time at once (a long pause must not replay minutes; the
        // sim may publish its clock only every 10 ticks: sim.publish.clock_every_ticks).
        if (target > iteration + 20) iteration = target - 20;
        while (iteration < target) periodic(Clock::now(), ++iteration);
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        periodic(Clock::now(), ++iteration);
      }
      const auto now = Clock::now();
      const double period = profile.hmi.status_print_period_s;
      if (period > 0 && std::chrono::duration<double>(now - last_print).count() >= period) {
        last_print = now;
        std::lock_guard<std::mutex> lock(mutex);
        for (const auto& line : fleet.status_lines()) log::info("hmi") << line;
      }
    }
  }
};

BridgeNode::BridgeNode(const Profile& p) : impl_(std::make_unique<Impl>(p)) {}
BridgeNode::~BridgeNode() = default;
void BridgeNode::run(double max_wall_s) { impl_->run(max_wall_s); }
void BridgeNode::stop() { impl_->stopping.store(true); }
int BridgeNode::ws_port() const { return impl_->ws ? impl_->ws->ws_port() : 0; }
int BridgeNode::http_port() const { return impl_->ws ? impl_->ws->http_port() : 0; }

}  // namespace usar::bridge
