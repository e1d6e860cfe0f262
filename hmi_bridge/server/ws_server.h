#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "hmi_bridge/core/foxglove/protocol.h"
#include "hmi_bridge/core/operator_auth.h"
#include "hmi_bridge/core/outbound_queue.h"

namespace usar::bridge {

/// The bridge's network side (Boost.Beast): a Foxglove WebSocket server
/// (subprotocol foxglove.websocket.v1) and an HTTP server for the operator
/// console's static files, which also accepts the same WebSocket at /ws. Both optionally over
/// TLS (Options::tls_cert_file); with Options::auth enabled every request but the login page
/// must authenticate (operator_auth.h), and each WebSocket client has its operator (operator_of()).
///
/// Threading: one I/O thread owns every socket. publish() may be called from
/// any thread (DDS listeners): it only copies the payload into the bounded
/// queues of the subscribed clients and wakes the I/O thread; it never blocks
/// on a socket. Client messages are handed to the callbacks on the I/O thread.
class WsServer {
 public:
  struct Options {
    std::string ws_host = "127.0.0.1";
    int ws_port = 8765;      ///< 0 = pick a free port (see ws_port())
    bool http_enabled = true;
    std::string http_host = "127.0.0.1";
    int http_port = 8080;
    std::string web_root;    ///< static files; empty = no files (404s)
    std::string name = "usar_hmi_bridge";
    std::size_t queue_frames = 256;
    std::size_t max_frame_bytes = 4 * 1024 * 1024;  ///< larger incoming frames close the connection
    std::string config_json;  ///< served at /api/config.json
    /// Operators' tokens; when enabled every WebSocket and every HTTP request but the login
    /// page (/login.html, POST /api/login) must authenticate (operator_auth.h).
    Authenticator auth;
    /// TLS on both ports when set (PEM files); the key file must be the certificate's key.
    std::string tls_cert_file;
    std::string tls_key_file;
  };
  struct Callbacks {
    /// A client message on an advertised client channel (topic, encoding, schema name, payload).
    std::function<void(std::uint64_t client, const foxglove::ClientChannel& channel, std::string_view payload)> on_client_message;
    std::function<void(std::uint64_t client)> on_connect;
    /// A client subscribed to a channel (send it the channel's current state with publish_to()).
    std::function<void(std::uint64_t client, std::uint32_t channel_id)> on_subscribe;
    std::function<void(std::uint64_t client)> on_disconnect;
  };

  WsServer(Options opts, Callbacks cb);
  ~WsServer();
  WsServer(const WsServer&) = delete;
  WsServer& operator=(const WsServer&) = delete;

  /// Binds and starts the I/O thread. Throws std::runtime_error naming the address if a port cannot be bound.
  void start();
  void stop();

  /// Adds channels (advertised to current and future clients).
  void add_channels(const std::vector<foxglove::Channel>& channels);
  /// Sends one message on a channel to every client subscribed to it.
  /// `droppable` frames may be dropped for slow clients (visualisation);
  /// others are kept and a client that cannot take them is disconnected.
  void publish(std::uint32_t channel_id, std::uint64_t timestamp_ns, std::string_view payload, bool droppable = true);
  /// As publish(), but `make_payload` is only called (once) if some client is
  /// subscribed, so unwatched channels cost no serialisation. Returns whether
  /// anything was sent.
  bool publish_lazy(std::uint32_t channel_id, std::uint64_t timestamp_ns,
                    const std::function<std::string()>& make_payload, bool droppable = true);
  /// Sends one message on a channel to one client, if it is subscribed to it.
  void publish_to(std::uint64_t client, std::uint32_t channel_id, std::uint64_t timestamp_ns, std::string_view payload);
  /// True if any client is subscribed to the channel (to skip serialising otherwise).
  bool has_subscribers(std::uint32_t channel_id) const;
  /// Whether any client subscribes to a channel in [first, first + count).
  bool has_subscribers_in(std::uint32_t first, std::uint32_t count) const;
  /// Sends a Time frame to every client.
  void broadcast_time(std::uint64_t timestamp_ns);
  /// Sends a status message to one client.
  void send_status(std::uint64_t client, foxglove::StatusLevel level, const std::string& message);

  int ws_port() const { return ws_port_.load(); }
  int http_port() const { return http_port_.load(); }
  std::size_t client_count() const;
  bool authenticating() const;
  bool tls() const;
  /// The operator WebSocket `client` authenticated as; nullopt without authentication.
  std::optional<std::string> operator_of(std::uint64_t client) const;
  std::uint64_t dropped_frames() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
  std::atomic<int> ws_port_{0};
  std::atomic<int> http_port_{0};
};

/// MIME type for a file name (by extension).
std::string mime_type(std::string_view path);

/// Maps a URL path to a file under `root`, refusing anything that escapes it
/// ("..", absolute paths); "" if refused. "/" maps to index.html.
std::string resolve_static_path(const std::string& root, std::string_view url_path);

}  // namespace usar::bridge
