#pragma once

#include <cstdint>

#include "common/core/geometry.h"
#include "common/core/sim_time.h"
#include "robot_controller/core/controller_config.h"
#include "robot_controller/core/perception/victims.h"

namespace usar::controller {

/// States of the behaviour FSM (thesis 3.2: "a finite state machine governs
/// the behaviors"; 5.4: "exploring the environment searching for victims, or
/// approaching an object that resembles a victim in order to identify it").
enum class FsmState { kExplore, kApproach };

const char* fsm_state_name(FsmState s);

/// Why the FSM changed state in a cycle.
enum class FsmEvent {
  kNone,
  kApproachStarted,   ///< explore -> approach: an object of interest was seen recently
  kIdentified,        ///< approach -> explore: the robot classified it (within 1 m)
  kLabelled,          ///< approach -> explore: the operator labelled it (registry)
  kLost,              ///< approach -> explore: not seen for fsm.lost_after_s; given up
  kTimedOut,          ///< approach -> explore: no progress for fsm.approach_timeout_s; given up
};

const char* fsm_event_name(FsmEvent e);

/// explore --(object of interest seen within seen_within_s)--> approach(target)
/// approach --(target identified: classified by the robot or labelled)--> explore
/// approach --(target unseen for lost_after_s, or no progress_m closer for
///             approach_timeout_s)--> explore, target given up (never approached again)
///
/// In explore the robot runs the behaviour set's active behaviour; in approach
/// it runs fsm.approach_behaviour with the target as move-to-goal's goal.
class BehaviourFsm {
 public:
  explicit BehaviourFsm(const FsmConfig& cfg) : cfg_(cfg) {}

  /// Called in the control loop once per cycle (never allocates).
  FsmEvent step(VictimsSchema& victims, const Pose2D& pose, SimTime now);
  /// Back to explore without giving anything up (the FSM is suspended in behaviour_switching mode).
  void reset() {
    state_ = FsmState::kExplore;
    target_ = 0;
  }

  FsmState state() const { return state_; }
  /// The object of interest being approached (0 = none).
  std::uint32_t target() const { return target_; }
  FsmEvent last_event() const { return last_event_; }
  const FsmConfig& config() const { return cfg_; }

 private:
  FsmConfig cfg_;
  FsmState state_ = FsmState::kExplore;
  std::uint32_t target_ = 0;
  double best_distance_ = 0.0;
  SimTime progress_time_;
  FsmEvent last_event_ = FsmEvent::kNone;
};

}  // namespace usar::controller
