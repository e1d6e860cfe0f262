#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/dds/participant.h"
#include "launcher/core/fleet_display.h"
#include "launcher/core/restart_policy.h"

namespace usar::launch {

/// The launcher's live view: subscribes to every robot's status and attention
/// state and renders one line per robot. Reads through the launcher's one participant
/// (`participant` must outlive it).
class StatusMonitor {
 public:
  explicit StatusMonitor(dds::Participant& participant);
  ~StatusMonitor();
  /// One line per known robot, plus the sim clock and a line per service that is not running.
  std::vector<std::string> lines() const;
  /// The fleet for the live table and the summary line (clock, services not running, every robot);
  /// the caller sets the title and the console URL.
  FleetView view() const;
  /// The supervisor's view of a service (shown on its robots' lines, or on its own line).
  void set_service(const ServiceState& s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usar::launch
