#pragma once

#include <memory>

#include "system/profile/profile.h"

namespace usar::bridge {

/// The operator's single point of contact with the fleet: the validated
/// operator API over DDS (every command answered exactly once), fleet
/// aggregation (fleet state, victim registry, interaction counts) and the
/// Foxglove WebSocket server with the operator console's HTTP server.
///
/// Its parts (hmi_bridge/node/), each owning its state and the lock that guards it:
/// ConsoleServer (the WebSocket side), BridgeInputs (the DDS readers), CommandPath (operator
/// commands, fleet knowledge, and through RegistryPublisher the victim registry), FleetMonitor
/// (the fleet aggregate), MergedMapPublisher (the merged map), ClientCommands (WebSocket client
/// messages) and SimClock. Lock order, by construction, in two levels:
///   1. CommandPath, FleetMonitor, MergedMapPublisher: each takes only its own lock, never
///      while holding another's; no part calls another part of this level.
///   2. leaves, which call nothing under their lock: SimClock, CommandPath's CommandInbox (the DDS
///      and WebSocket threads only queue commands, verdicts, statuses and fleet knowledge there
///      (RouteGate's writer-match events excepted); CommandPath's command thread
///      takes them out, then decides under CommandPath's lock), MergedMapPublisher's inbox,
///      WsServer's queues, and ConsoleServer's cache (which hands a late subscriber its
///      samples into WsServer's queues, the one nesting at this level).
/// The threads that drive them (the DDS listeners through BridgeInputs, the WebSocket I/O
/// thread through ClientCommands and MergedMapPublisher::send_snapshot, and the periodic thread
/// in run()) hold no lock when they call a part.
class BridgeNode {
 public:
  explicit BridgeNode(const Profile& profile);
  ~BridgeNode();
  void run(double max_wall_s = 0.0);
  void stop();
  /// The bound ports (useful when the profile asks for port 0).
  int ws_port() const;
  int http_port() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usar::bridge
