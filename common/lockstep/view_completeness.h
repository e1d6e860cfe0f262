#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/core/sim_time.h"
#include "common/lockstep/progress_gate.h"

namespace usar::lockstep {

/// Whether an operator's view of a decision tick is complete, so that it decides on the same
/// view in every run (the trials' simulated operator). The simulation waits at each decision
/// tick d for the operator (sim.clock.lockstep_operators, OperatorGate), so nothing of tick d + 1
/// exists yet; what must have arrived is everything of tick d and before:
/// - each robot's status of the last tick <= d it is published at (statuses go out at the
///   sim's ticks that are multiples of `status_every`, the same for every robot);
/// - each robot's map updates up to the one that status names (RobotStatus_.map_seq; the
///   updates come in order, from another writer than the status);
/// - the attended robot's sensor frame of tick d (the vision panel);
/// - the victim registry decided through the last tick <= d with candidates (every
///   `candidates_every` ticks), by the bridge's progress (ProgressGate);
/// - the alerts the intervention service raised through tick d, by its progress.
class ViewCompleteness {
 public:
  ViewCompleteness(std::vector<std::string> robots, int status_every, int candidates_every);

  /// The team (the world's robot list): whose status and map the view needs.
  void set_robots(std::vector<std::string> robots);

  void on_status(const std::string& robot, Tick tick, std::uint32_t map_seq);
  void on_map(const std::string& robot, std::uint32_t seq);
  void on_frame(const std::string& robot, Tick tick);
  ProgressGate& registry() { return registry_; }
  ProgressGate& alerts() { return alerts_; }

  /// Whether the view of tick `d` (with `attended`'s camera; "" = none) is complete.
  bool complete(Tick d, const std::string& attended) const { return check(d, attended, nullptr); }
  /// What the view of tick `d` still lacks (empty = complete), for a log line.
  std::string missing(Tick d, const std::string& attended) const;
  /// Whether alerts are part of the view (an intervention service reports its progress).
  void set_wait_for_alerts(bool on) { wait_alerts_ = on; }

 private:
  struct Robot {
    bool has_status = false;
    Tick status_tick = 0;
    std::uint32_t map_needed = 0;
    std::uint32_t map_received = 0;
    bool has_frame = false;
    Tick frame_tick = 0;
  };
  bool check(Tick d, const std::string& attended, std::string* why) const;

  std::vector<std::string> robots_;
  bool wait_alerts_ = true;
  int status_every_;
  int candidates_every_;
  std::map<std::string, Robot> robot_;
  ProgressGate registry_;
  ProgressGate alerts_;
};

}  // namespace usar::lockstep
