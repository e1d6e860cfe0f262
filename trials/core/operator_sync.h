#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "common/core/progress_gate.h"
#include "common/core/sim_time.h"

namespace usar::trials {

/// Lockstep: whether the simulated operator's view of a decision tick is complete, so that
/// it decides on the same view in every run. The simulation waits at each decision tick d
/// for the operator (sim.clock.lockstep_operators), so nothing of tick d + 1 exists yet;
/// what must have arrived is everything of tick d and before:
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
  ViewCompleteness(std::vector<std::string> robots, int status_every, int candidates_every)
      : robots_(std::move(robots)),
        status_every_(status_every < 1 ? 1 : status_every),
        candidates_every_(candidates_every < 1 ? 1 : candidates_every) {}

  /// The team (the world's robot list): whose status and map the view needs.
  void set_robots(std::vector<std::string> robots) { robots_ = std::move(robots); }

  void on_status(const std::string& robot, Tick tick, std::uint32_t map_seq) {
    Robot& r = robot_[robot];
    r.has_status = true;
    r.status_tick = tick;
    r.map_needed = map_seq;
  }
  void on_map(const std::string& robot, std::uint32_t seq) {
    Robot& r = robot_[robot];
    r.map_received = std::max(r.map_received, seq);
  }
  void on_frame(const std::string& robot, Tick tick) {
    Robot& r = robot_[robot];
    r.has_frame = true;
    r.frame_tick = tick;
  }
  ProgressGate& registry() { return registry_; }
  ProgressGate& alerts() { return alerts_; }

  /// Whether the view of tick `d` (with `attended`'s camera; "" = none) is complete.
  bool complete(Tick d, const std::string& attended) const { return check(d, attended, nullptr); }
  /// What the view of tick `d` still lacks (empty = complete), for a log line.
  std::string missing(Tick d, const std::string& attended) const {
    std::string why;
    check(d, attended, &why);
    return why;
  }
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
  bool check(Tick d, const std::string& attended, std::string* why) const {
    bool ok = true;
    auto lack = [&](const std::string& what) {
      ok = false;
      if (why) *why += (why->empty() ? "" : ", ") + what;
      return why != nullptr;  // keep looking only to describe it all
    };
    const Tick status_tick = d - d % static_cast<Tick>(status_every_);
    for (const auto& id : robots_) {
      const auto it = robot_.find(id);
      if (it == robot_.end() || !it->second.has_status || it->second.status_tick < status_tick) {
        if (!lack(id + " status of tick " + std::to_string(status_tick))) return false;
      } else if (it->second.map_received < it->second.map_needed) {
        if (!lack(id + " map update " + std::to_string(it->second.map_needed))) return false;
      }
    }
    if (!attended.empty()) {
      const auto it = robot_.find(attended);
      if (it == robot_.end() || !it->second.has_frame || it->second.frame_tick < d)
        if (!lack(attended + " camera frame of tick " + std::to_string(d))) return false;
    }
    const Tick decided = d - d % static_cast<Tick>(candidates_every_);
    if (!registry_.complete_through(decided) && !lack("victim registry through tick " + std::to_string(decided)))
      return false;
    if (wait_alerts_ && !alerts_.complete_through(d) && !lack("alerts through tick " + std::to_string(d))) return false;
    return ok;
  }

  std::vector<std::string> robots_;
  bool wait_alerts_ = true;
  int status_every_;
  int candidates_every_;
  std::map<std::string, Robot> robot_;
  ProgressGate registry_;
  ProgressGate alerts_;
};

}  // namespace usar::trials
