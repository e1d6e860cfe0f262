#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>

#include "common/journal/background_replacer.h"

#include "robot_controller/core/controller_config.h"
#include "robot_controller/node/hosted_robot.h"

namespace usar::controller {

/// Each hosted robot's OperatorState (mode, weight, override, e-stop, waypoints, behaviours) in
/// `<controller.state_dir>/<robot>.yaml`, rewritten whole (a temporary file renamed over it, so a
/// kill -9 leaves the old file or the new one, never half of one) whenever it changes, so that the
/// controller the launcher restarts takes it back (controller.restore_state). The control thread
/// only serialises a changed state between ticks and hands it to a writer thread
/// (journal::BackgroundReplacer): an fsync takes tens of milliseconds on a busy disk, and on the
/// 10 Hz loop it delayed every hosted robot's command. A crash can lose the last change whose
/// write had not finished (about one fsync); the file is then the previous state, whole.
class StateFiles {
 public:
  /// With restore_state, gives each robot the state of its file (a missing, damaged or refused
  /// file is logged and the robot starts from the profile); then writes every robot's file, so
  /// the files always describe this run. Never throws for a bad file.
  /// `on_settled` is called (from the writer thread) whenever a write has finished.
  StateFiles(const ControllerConfig& cfg, HostedRobots& robots, std::function<void()> on_settled = {});

  /// Hands the file of every robot whose operator state changed since it was last handed over
  /// to the writer thread; returns without waiting for the disk. Never throws (a failed write is
  /// logged once per robot and handed over again at every call until it succeeds).
  void save_changed(HostedRobots& robots);
  /// The same for one robot.
  void save_changed(HostedRobot& robot);

  /// Waits until every state handed over so far is on disk (a clean stop; tests).
  void flush();

  /// The newest operator revision of `robot_id` whose write has finished (successfully or not:
  /// a failure is logged); the largest value when state files are off (nothing to wait for).
  std::uint64_t settled_revision(const std::string& robot_id) const;

  /// The file of `robot_id` ("" when state files are off).
  std::string path(const std::string& robot_id) const;

 private:
  void restore(HostedRobot& r);
  void write(HostedRobot& r);

  std::string dir_;
  std::unordered_map<std::string, std::uint64_t> saved_;  ///< robot -> the operator_revision() handed over
  std::unique_ptr<journal::BackgroundReplacer> writer_;  ///< only with a state_dir
};

}  // namespace usar::controller
