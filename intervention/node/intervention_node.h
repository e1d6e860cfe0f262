#pragma once

#include <memory>

#include "system/profile/profile.h"

namespace usar::intervention {

/// The intervention alert service: keeps each robot's perception memory from
/// its sensor frames and commands, runs the configured recognisers every
/// cycle and publishes alerts with their lifecycle.
class InterventionNode {
 public:
  explicit InterventionNode(const Profile& profile);
  ~InterventionNode();
  void run(double max_wall_s = 0.0);
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usar::intervention
