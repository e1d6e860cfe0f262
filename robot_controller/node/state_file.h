#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>

#include "robot_controller/core/controller_config.h"
#include "robot_controller/node/hosted_robot.h"

namespace usar::controller {

/// Each hosted robot's OperatorState (mode, weight, override, e-stop, waypoints, behaviours) in
/// `<controller.state_dir>/<robot>.yaml`, rewritten whole (a temporary file renamed over it, so a
/// kill -9 leaves the old file or the new one, never half of one) whenever it changes, so that the
/// controller the launcher restarts takes it back (controller.restore_state). On the control
/// thread, between ticks.
class StateFiles {
 public:
  /// With restore_state, gives each robot the state of its file (a missing, damaged or refused
  /// file is logged and the robot starts from the profile); then writes every robot's file, so
  /// the files always describe this run. Never throws for a bad file.
  StateFiles(const ControllerConfig& cfg, HostedRobots& robots);

  /// Writes the file of every robot whose operator state changed since it was last written.
  /// Never throws (a failed write is logged once per robot and tried again at the next change).
  void save_changed(HostedRobots& robots);

  /// The file of `robot_id` ("" when state files are off).
  std::string path(const std::string& robot_id) const;

 private:
  void restore(HostedRobot& r);
  void write(HostedRobot& r);

  std::string dir_;
  std::unordered_map<std::string, std::uint64_t> saved_;  ///< robot -> the operator_revision() written
  std::unordered_map<std::string, bool> failed_;          ///< robot -> the last write failed (logged)
};

}  // namespace usar::controller
