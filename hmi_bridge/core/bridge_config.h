#pragma once

#include <string>

#include "hmi_bridge/core/rate_limiter.h"

namespace usar::bridge {

struct EndpointConfig {
  bool enabled = true;
  std::string host = "127.0.0.1";
  int port = 0;
};

/// Operators authenticated at the WebSocket and HTTP endpoints (docs/security.md#operators-at-the-bridge).
struct AuthConfig {
  std::string tokens_file;  ///< YAML: operator id -> SHA-256 of its bearer token; empty = no authentication
};

/// TLS on the WebSocket and HTTP ports (PEM files; both or neither).
struct TlsConfig {
  std::string cert_file;  ///< the server's certificate (chain)
  std::string key_file;   ///< its private key
};

struct BridgeConfig {
  EndpointConfig foxglove{true, "127.0.0.1", 8765};  ///< Foxglove WebSocket protocol
  EndpointConfig http{true, "127.0.0.1", 8080};      ///< operator console (static files)
  AuthConfig auth;
  TlsConfig tls;
  std::string web_root;                              ///< console files; empty = the built bundle
  int client_queue_frames = 1024;                    ///< per WebSocket client, oldest visualisation frames dropped first
  int max_command_bytes = 65536;                     ///< larger operator commands are rejected
  int max_waypoints_per_command = 100;
  double reply_timeout_s = 1.0;                      ///< a forwarded command the robot does not answer is rejected
  double fleet_rate_hz = 2.0;
  double map_snapshot_period_s = 5.0;                ///< full merged-map snapshots for late joiners
  double victim_merge_distance_m = 0.5;              ///< candidates this close are the same victim
  double status_print_period_s = 5.0;                ///< one status line per robot in the log; 0 = off
  RateLimitConfig rate_limit;                        ///< operator commands per operator id (hmi.rate_limit)
  /// The bridge's journal (victim registry, interaction counts, command ids):
  /// relative to the working directory; empty = none (they do not survive a restart).
  std::string journal_path = "run/bridge.journal";
  bool journal_sync = true;       ///< fdatasync each write before the reply or record it covers goes out
  int journal_compact_kib = 4096; ///< compacted (atomically) once the file holds more than this
};

}  // namespace usar::bridge
