#pragma once

#include <memory>
#include <string>

#include "system/profile/profile.h"

namespace usar::sim {

/// The simulation service: runs the Simulation core on its clock (real time or
/// lockstep) and wires it to DDS: sensor frames, clock, world description,
/// actuator state and ground truth out; velocity commands in.
class SimNode {
 public:
  /// Builds the world (generated or loaded) and joins DDS. Throws on any setup error.
  /// `loop_probe_csv` non-empty: every sensor frame's loop latency (written -> the first
  /// velocity command answering its tick read) is kept (LoopProbe) and written there by run().
  explicit SimNode(const Profile& profile, std::string loop_probe_csv = {});
  ~SimNode();

  /// Runs until stop() or shutdown is requested, or `max_wall_s` (> 0) passes.
  void run(double max_wall_s = 0.0);
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usar::sim
