#pragma once

#include <memory>

#include "system/profile/profile.h"

namespace usar::bridge {

/// The operator's single point of contact with the fleet: the validated
/// operator API over DDS (every command answered exactly once), fleet
/// aggregation (fleet state, victim registry, interaction counts) and the
/// Foxglove WebSocket server with the operator console's HTTP server.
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
