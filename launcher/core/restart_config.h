#pragma once

namespace usar::launch {

/// The launcher's restart policy (profile `launch.restart`): a service that dies
/// is started again after a backoff that grows with each restart, at most
/// `max_restarts` times within any `window_s`; past that budget it stays down
/// (and, for the bridge, the run stops). The sim is never restarted: its death
/// ends the mission (docs/architecture.md, "Supervision and restart").
struct RestartConfig {
  bool enabled = true;            ///< false: any death stops every service (the launcher before restarts)
  double initial_backoff_s = 0.5; ///< wait before the first restart within the window (s)
  double backoff_factor = 2.0;    ///< each further restart within the window waits this much longer
  double max_backoff_s = 10.0;    ///< the wait never exceeds this (s)
  int max_restarts = 5;           ///< restarts allowed within window_s; 0 = none
  double window_s = 300.0;        ///< the budget's sliding window (s, launcher wall time)
  /// Under DDS Security: a service whose handshake with a peer has not ended this long after
  /// discovering it exits to be restarted (Fast DDS 2.9.1's stall, docs/security.md); passed
  /// to each service as dds.security.handshake_timeout_s. Wall seconds; 0 = off.
  double handshake_timeout_s = 15.0;
  /// Restarts of one service for a stalled handshake (exit code kHandshakeRestartCode) in the
  /// whole run, apart from the crash budget above. Past them the service is started again with
  /// the stall watch off, so a peer that announces an identity and never answers its handshake
  /// (an outsider can do that) restarts each service at most this often and never ends the run.
  int max_handshake_restarts = 3;
};

/// The exit code of a service that ends itself to be restarted for a stalled DDS Security
/// handshake (system/node/node_main.h, kRestartExitCode, is the same number).
inline constexpr int kHandshakeRestartCode = 75;

}  // namespace usar::launch
