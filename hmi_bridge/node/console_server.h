#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hmi_bridge/core/foxglove/protocol.h"
#include "hmi_bridge/node/cdr_forward.h"
#include "hmi_bridge/node/sim_clock.h"
#include "hmi_bridge/server/ws_server.h"
#include "system/profile/profile.h"

namespace usar::bridge {

/// WebSocket channel ids: DDS passthrough (CDR) below 100, visualisation from 100.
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
  kChServices,
  kChSearchedArea,
  kChVizScene = 100,
  kChVizTf,
  kChVizMap,
  kChVizScanBase = 1000,
};

/// The bridge's WebSocket side: the Foxglove server with the operator console's HTTP server
/// (when hmi.foxglove.enabled), its channels, and the latest sample of every durable channel
/// for late subscribers. Without the server every call is a no-op. Thread-safe; it takes only
/// leaf locks (its cache's, the server's queues'), so callers may hold their own.
class ConsoleServer {
 public:
  struct Handlers {
    /// A client message on one of its advertised channels (the I/O thread).
    std::function<void(std::uint64_t client, const foxglove::ClientChannel& ch, std::string_view payload)> on_message;
    /// A client subscribed to kChMergedMap or kChSearchedArea: send it the whole layer (publish_to()).
    std::function<void(std::uint64_t client, std::uint32_t channel)> on_map_subscribe;
  };

  ConsoleServer(const Profile& profile, const SimClock& clock);
  ~ConsoleServer();
  /// Starts the server if the profile enables it; throws if a port cannot be bound, the token
  /// file (hmi.auth.tokens_file) is invalid, or an endpoint is not on loopback without tokens.
  void start(Handlers handlers);
  void stop();
  bool enabled() const { return ws_ != nullptr; }

  /// Passes a sample read with RawCdr type support on, as received; durable if `cache_key` is set.
  void forward_raw(std::uint32_t channel, const std::string& cdr, bool droppable, const std::string& cache_key = {});
  /// Forgets a durable instance (disposed on DDS): late subscribers no longer receive it.
  void forget(std::uint32_t channel, const std::string& cache_key) { cache_.erase(channel, cache_key); }
  /// Sends `m` as CDR (serialised only if someone listens, unless durable: `cache_key`).
  template <class PubSubT>
  void forward(std::uint32_t channel, const typename PubSubT::type& m, bool droppable, const std::string& cache_key = {}) {
    if (!ws_ && cache_key.empty()) return;
    if (cache_key.empty()) {
      ws_->publish_lazy(channel, clock_.ts(), [&] { return to_cdr<PubSubT>(m); }, droppable);
      return;
    }
    forward_raw(channel, to_cdr<PubSubT>(m), droppable, cache_key);  // cached for late subscribers either way
  }
  /// Sends `payload` on `channel` to every subscriber, stamped with the sim clock.
  void publish(std::uint32_t channel, std::string_view payload, bool droppable = true);
  void publish_to(std::uint64_t client, std::uint32_t channel, std::string_view payload);
  bool has_subscribers(std::uint32_t channel) const { return ws_ && ws_->has_subscribers(channel); }
  /// Whether any client subscribes to a robot's laser-scan channel (scan_channel()).
  bool has_scan_subscribers() const;
  void send_status(std::uint64_t client, foxglove::StatusLevel level, const std::string& message);
  void broadcast_time();
  /// The operator WebSocket `client` authenticated as; nullopt when operators are not authenticated.
  std::optional<std::string> operator_of(std::uint64_t client) const;
  /// The LaserScan channel of `robot_id`, if it has one.
  std::optional<std::uint32_t> scan_channel(const std::string& robot_id) const;

  int ws_port() const { return ws_ ? ws_->ws_port() : 0; }
  int http_port() const { return ws_ ? ws_->http_port() : 0; }

 private:
  std::vector<foxglove::Channel> channels();

  const Profile& profile_;
  const SimClock& clock_;
  LatestPerInstance cache_;
  std::map<std::string, std::uint32_t> scan_channels_;  ///< written before the server starts
  std::unique_ptr<WsServer> ws_;
};

}  // namespace usar::bridge
