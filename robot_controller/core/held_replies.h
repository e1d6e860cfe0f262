#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/core/sim_time.h"
#include "robot_controller/core/commands.h"

namespace usar::controller {

/// One answer to an operator command, for one robot.
struct HeldReply {
  std::string command_id;
  std::string operator_id;
  std::string kind;  ///< "mode", "waypoint", ...
  std::string robot_id;
  CommandResult result;
  SimTime stamp{};
  std::uint64_t revision = 0;  ///< the robot's operator revision this reply acknowledges
};

/// Acknowledged means durable: the reply to a command that changed a robot's operator state
/// (mode, weight, override, e-stop, waypoints, behaviour set) waits until that state's file
/// has been written (its revision has settled), so a controller killed after a reply never
/// loses what the reply said was accepted. The file is written off the control thread
/// (StateFiles), so the loop never waits for the disk; only the reply does (one fsync).
///
/// A reply to a command that changed nothing (refused, or no state change) goes at once, unless
/// an earlier reply of the same robot is still held: a robot's replies keep their order.
class HeldReplies {
 public:
  /// `changed`: the command moved the robot's operator revision to `reply.revision`; `settled`:
  /// the revision of that robot already on disk. Returns the reply when it may be sent now;
  /// otherwise keeps it.
  std::optional<HeldReply> offer(HeldReply reply, bool changed, std::uint64_t settled);

  /// The held replies whose revision has settled (`settled_of(robot_id)`), in the order they
  /// were offered; the rest stay held.
  template <class SettledOf>
  std::vector<HeldReply> release(SettledOf settled_of) {
    std::vector<HeldReply> out;
    for (auto it = held_.begin(); it != held_.end();) {
      if (it->revision <= settled_of(it->robot_id)) {
        if (--per_robot_[it->robot_id] == 0) per_robot_.erase(it->robot_id);
        out.push_back(std::move(*it));
        it = held_.erase(it);
      } else {
        ++it;
      }
    }
    return out;
  }

  std::size_t size() const { return held_.size(); }

 private:
  std::deque<HeldReply> held_;
  std::unordered_map<std::string, std::size_t> per_robot_;  ///< robot -> its replies held
  std::unordered_map<std::string, std::uint64_t> last_revision_;  ///< robot -> newest revision held
};

}  // namespace usar::controller
