#pragma once

#include <memory>
#include <string>
#include <vector>

#include "system/profile/profile.h"

namespace usar::controller {

/// Hosts the controllers of one or more robots in one process: one reader for
/// their sensor frames (content-filtered to these robots), one control thread
/// that runs each robot's tick when its frame arrives, one writer per output
/// topic (keyed by robot).
class ControllerNode {
 public:
  /// Throws on setup errors (unknown robot ids are fine: they just never get frames).
  ControllerNode(const Profile& profile, std::vector<std::string> robot_ids);
  ~ControllerNode();

  /// Runs the control loop until stop() or shutdown, or `max_wall_s` (> 0) passes.
  void run(double max_wall_s = 0.0);
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usar::controller
