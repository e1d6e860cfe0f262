#pragma once

#include <memory>

#include "common/profile/profile.h"

namespace usar::bridge {

/// The operator's side of the fleet: aggregates status and alerts from DDS.
class BridgeNode {
 public:
  explicit BridgeNode(const Profile& profile);
  ~BridgeNode();
  void run(double max_wall_s = 0.0);
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usar::bridge
