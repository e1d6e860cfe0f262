#pragma once

#include <memory>

#include "launcher/core/restart_policy.h"
#include "system/profile/profile.h"

namespace usar::launch {

/// Publishes the launcher's view of every service on rt/usar/launch/services (config role:
/// reliable, durable, one sample per service), so the bridge shows the console "robot_2:
/// controller restarting (2nd time, last exit: signal 9)". Owns its DDS participant.
class ServiceTopic {
 public:
  explicit ServiceTopic(const Profile& profile);
  ~ServiceTopic();
  /// Publishes `s` (its service is the key). Never throws; a failed write is logged.
  void publish(const ServiceState& s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usar::launch
