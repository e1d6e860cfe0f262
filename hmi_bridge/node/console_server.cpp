#include "hmi_bridge/node/console_server.h"

#include <usar_idl/bundle.h>

#include <cstdlib>
#include <stdexcept>
#include <nlohmann/json.hpp>
#include <utility>

#include "common/core/log.h"
#include "common/dds/topics.h"
#include "hmi_bridge/config/operator_tokens_yaml.h"
#include "hmi_bridge/core/foxglove/viz.h"

#ifndef USAR_WEB_ROOT
#define USAR_WEB_ROOT ""
#endif

namespace usar::bridge {
namespace {

std::string web_root(const Profile& p) {
  if (!p.hmi.web_root.empty()) return p.hmi.web_root;
  if (const char* env = std::getenv("USAR_WEB_ROOT"); env != nullptr && *env != '\0') return env;
  return USAR_WEB_ROOT;
}

/// The operators' tokens, if the profile names a file; refuses a non-loopback endpoint without them.
Authenticator operator_auth(const Profile& p) {
  Authenticator auth;
  if (!p.hmi.auth.tokens_file.empty()) auth = load_operator_tokens(p.hmi.auth.tokens_file);
  auto check = [&](const char* key, const std::string& host) {
    if (auto why = exposure_refusal(key, host, auth.enabled())) throw std::runtime_error(*why);
  };
  check("hmi.foxglove.host", p.hmi.foxglove.host);
  if (p.hmi.http.enabled) check("hmi.http.host", p.hmi.http.host);
  return auth;
}

WsServer::Options server_options(const Profile& p) {
  WsServer::Options o;
  o.auth = operator_auth(p);
  o.tls_cert_file = p.hmi.tls.cert_file;
  o.tls_key_file = p.hmi.tls.key_file;
  o.ws_host = p.hmi.foxglove.host;
  o.ws_port = p.hmi.foxglove.port;
  o.http_enabled = p.hmi.http.enabled;
  o.http_host = p.hmi.http.host;
  o.http_port = p.hmi.http.port;
  o.web_root = web_root(p);
  o.queue_frames = static_cast<std::size_t>(p.hmi.client_queue_frames);
  nlohmann::json cfg{{"profile", p.name}, {"robots", p.robot_ids()}, {"ws_path", "/ws"},
                     {"foxglove_port", p.hmi.foxglove.port}, {"identify_range_m", p.sim.camera.identify_range_m},
                     {"camera_fov_rad", deg_to_rad(p.sim.camera.fov_deg)}, {"robot_size_m", p.sim.robot.size_m},
                     {"max_linear", p.sim.robot.max_linear}, {"max_angular", p.sim.robot.max_angular}};
  o.config_json = cfg.dump();
  return o;
}

}  // namespace

ConsoleServer::ConsoleServer(const Profile& profile, const SimClock& clock) : profile_(profile), clock_(clock) {}

ConsoleServer::~ConsoleServer() { stop(); }

void ConsoleServer::start(Handlers handlers) {
  if (!profile_.hmi.foxglove.enabled) return;
  WsServer::Callbacks cb;
  cb.on_client_message = std::move(handlers.on_message);
  cb.on_subscribe = [this, on_map = std::move(handlers.on_map_subscribe)](std::uint64_t client,
                                                                           std::uint32_t channel) {
    if (channel == kChMergedMap || channel == kChSearchedArea) {
      on_map(client, channel);
      return;
    }
    cache_.send_to(*ws_, client, channel, clock_.ts());
  };
  const auto chans = channels();  // numbers the scan channels before any callback can ask for one
  ws_ = std::make_unique<WsServer>(server_options(profile_), cb);
  ws_->start();
  ws_->add_channels(chans);
  const std::string s = ws_->tls() ? "s" : "";
  log::info("hmi") << (ws_->authenticating() ? "operators authenticated by token; " : "")
                   << "Foxglove WebSocket on ws" << s << "://" << profile_.hmi.foxglove.host << ":" << ws_->ws_port()
                   << (profile_.hmi.http.enabled ? "; operator console on http" + s + "://" + profile_.hmi.http.host +
                                                       ":" + std::to_string(ws_->http_port()) + "/"
                                                 : std::string());
}

std::vector<foxglove::Channel> ConsoleServer::channels() {
  namespace topic = dds::topic;
  namespace type = dds::type;
  const std::string bundle(usar::idl::bundle());
  auto cdr = [&](std::uint32_t id, std::string_view t, std::string_view ty) {
    return foxglove::Channel{id, std::string(t), "cdr", std::string(ty), bundle, "omgidl"};
  };
  auto viz = [&](std::uint32_t id, const std::string& t, const std::string& ty) {
    return foxglove::Channel{id, t, "json", ty, foxglove::json_schema(ty), "jsonschema"};
  };
  std::vector<foxglove::Channel> out{
      cdr(kChClock, topic::kClock, type::kSimClock),
      cdr(kChWorld, topic::kWorldInfo, type::kWorldInfo),
      cdr(kChStatus, topic::kStatus, type::kRobotStatus),
      cdr(kChSensors, topic::kSensors, type::kSensorFrame),
      cdr(kChSimState, topic::kSimRobotState, type::kSimRobotState),
      cdr(kChAlerts, topic::kAlerts, type::kAlert),
      cdr(kChAttention, topic::kAttention, type::kAttentionState),
      cdr(kChBehaviours, topic::kBehaviours, type::kBehaviourSet),
      cdr(kChCandidates, topic::kVictimCandidates, type::kVictimCandidates),
      cdr(kChRegistry, topic::kVictimRegistry, type::kVictimRecord),
      cdr(kChFleet, topic::kFleet, type::kFleetState),
      cdr(kChInteractions, topic::kInteractions, type::kInteractionCounts),
      cdr(kChReplies, topic::kOpReplies, type::kCommandReply),
      cdr(kChMapUpdates, topic::kMapUpdates, type::kMapUpdate),
      cdr(kChMergedMap, topic::kMergedMap, type::kMapUpdate),
      cdr(kChServices, topic::kServiceStates, type::kServiceState),
      cdr(kChSearchedArea, topic::kSearchedArea, type::kMapUpdate),
      viz(kChVizScene, "/viz/scene", "foxglove.SceneUpdate"),
      viz(kChVizMap, "/viz/map", "foxglove.Grid"),
      viz(kChVizTf, "/viz/tf", "foxglove.FrameTransforms"),
  };
  std::uint32_t n = 0;
  for (const auto& id : profile_.robot_ids()) {
    scan_channels_[id] = kChVizScanBase + n;
    out.push_back(viz(kChVizScanBase + n++, "/viz/" + id + "/scan", "foxglove.LaserScan"));
  }
  return out;
}

void ConsoleServer::stop() {
  if (ws_) ws_->stop();
}

void ConsoleServer::forward_raw(std::uint32_t channel, const std::string& cdr, bool droppable,
                                const std::string& cache_key) {
  if (cdr.empty()) return;
  // Durable: cached for late subscribers even before the server runs (a restarted bridge
  // republishes its restored registry while it starts; a console that connects then sees it).
  if (!cache_key.empty()) cache_.put(channel, cache_key, cdr);
  if (ws_) ws_->publish(channel, clock_.ts(), cdr, droppable);
}

void ConsoleServer::publish(std::uint32_t channel, std::string_view payload, bool droppable) {
  if (ws_) ws_->publish(channel, clock_.ts(), payload, droppable);
}

void ConsoleServer::publish_to(std::uint64_t client, std::uint32_t channel, std::string_view payload) {
  if (ws_) ws_->publish_to(client, channel, clock_.ts(), payload);
}

void ConsoleServer::send_status(std::uint64_t client, foxglove::StatusLevel level, const std::string& message) {
  if (ws_) ws_->send_status(client, level, message);
}

void ConsoleServer::broadcast_time() {
  if (ws_) ws_->broadcast_time(clock_.ts());
}

std::optional<std::string> ConsoleServer::operator_of(std::uint64_t client) const {
  return ws_ ? ws_->operator_of(client) : std::nullopt;
}

bool ConsoleServer::has_scan_subscribers() const {
  return ws_ && ws_->has_subscribers_in(kChVizScanBase, static_cast<std::uint32_t>(scan_channels_.size()));
}

std::optional<std::uint32_t> ConsoleServer::scan_channel(const std::string& robot_id) const {
  const auto it = scan_channels_.find(robot_id);
  if (it == scan_channels_.end()) return std::nullopt;
  return it->second;
}

}  // namespace usar::bridge
