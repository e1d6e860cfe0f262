#pragma once

#include <memory>
#include <string>
#include <vector>

#include "system/profile/profile.h"

namespace usar::launch {

/// The launcher's live view: subscribes to every robot's status and attention
/// state and renders one line per robot.
class StatusMonitor {
 public:
  explicit StatusMonitor(const Profile& profile);
  ~StatusMonitor();
  /// One line per known robot, plus the sim clock.
  std::vector<std::string> lines() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usar::launch
