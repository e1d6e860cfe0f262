#pragma once

#include <memory>

#include "common/dds/participant.h"
#include "launcher/core/restart_policy.h"

namespace usar::launch {

/// Publishes the launcher's view of every service on rt/usar/launch/services (config role:
/// reliable, durable, one sample per service), so the bridge shows the console "robot_2:
/// controller restarting (2nd time, last exit: signal 9)". Writes through the launcher's one
/// participant (`participant` must outlive it): under DDS Security a second participant with the
/// same identity in the process left the bridge unable to decode this writer (docs/security.md).
class ServiceTopic {
 public:
  explicit ServiceTopic(dds::Participant& participant);
  ~ServiceTopic();
  /// Publishes `s` (its service is the key). Never throws; a failed write is logged.
  void publish(const ServiceState& s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usar::launch
