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

/// The fleet's searched area the bridge publishes (hmi.searched): the cameras' sweep over the
/// robots' poses, occluded by the merged map's cells (common/core/searched_area.h).
struct SearchedConfig {
  double cell_m = 0.2;           ///< the layer's resolution
  double camera_fov_deg = 90.0;  ///< the robots' camera field of view (sim.camera)
  double range_m = 3.0;          ///< how far a camera searches: victims are told apart within 3 m (thesis 4.5.1)
};

/// Each robot's recent path (hmi.paths): a bounded, decimated polyline.
struct PathsConfig {
  double window_s = 60.0;   ///< sim seconds of path kept
  double spacing_m = 0.1;   ///< a new point only this far from the last one
  int max_points = 600;     ///< per robot, oldest dropped first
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
  double reply_timeout_s = 1.0;                      ///< a forwarded command the robot does not answer is rejected (lockstep: a live one is waited for, docs/operator-api.md)
  /// The operator API's command-id window (docs/operator-api.md, "Command ids"): ids remembered,
  /// all operators, oldest forgotten first; of those, each operator's newest answered ids that
  /// keep their verdict. Its memory grows until the window is full (about 250-350 B an id).
  int command_ids = 20000;
  int verdicts_per_operator = 1000;
  double fleet_rate_hz = 2.0;
  double map_snapshot_period_s = 5.0;                ///< full merged-map snapshots for late joiners
  double victim_merge_distance_m = 0.5;              ///< candidates this close are the same victim
  double status_print_period_s = 5.0;                ///< one status line per robot in the log; 0 = off
  RateLimitConfig rate_limit;                        ///< operator commands per operator id (hmi.rate_limit)
  SearchedConfig searched;                           ///< the searched-area layer (rt/usar/searched_area)
  PathsConfig paths;                                 ///< the robots' recent paths (the Foxglove scene)
  /// The bridge's journal (victim registry, interaction counts, command ids):
  /// relative to the working directory; empty = none (they do not survive a restart).
  std::string journal_path = "run/bridge.journal";
  bool journal_sync = true;       ///< fdatasync each write before the reply or record it covers goes out
  int journal_compact_kib = 4096; ///< compacted (atomically) once the file holds more than this
};

}  // namespace usar::bridge
