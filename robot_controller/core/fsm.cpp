#include "robot_controller/core/fsm.h"

namespace usar::controller {

const char* fsm_state_name(FsmState s) {
  switch (s) {
    case FsmState::kExplore: return "explore";
    case FsmState::kApproach: return "approach";
  }
  return "?";
}

const char* fsm_event_name(FsmEvent e) {
  switch (e) {
    case FsmEvent::kNone: return "none";
    case FsmEvent::kApproachStarted: return "approach_started";
    case FsmEvent::kIdentified: return "identified";
    case FsmEvent::kLabelled: return "labelled";
    case FsmEvent::kLost: return "lost";
    case FsmEvent::kTimedOut: return "timed_out";
  }
  return "?";
}

FsmEvent BehaviourFsm::step(VictimsSchema& victims, const Pose2D& pose, SimTime now) {
  FsmEvent event = FsmEvent::kNone;
  if (state_ == FsmState::kApproach) {
    const TrackedVictim* t = victims.find(target_);
    if (t == nullptr || t->given_up) {
      event = FsmEvent::kLost;
    } else if (t->label != VictimClass::kUnknown) {
      event = FsmEvent::kLabelled;
    } else if (t->classified != VictimClass::kUnknown) {
      event = FsmEvent::kIdentified;
    } else if ((now - t->last_seen).seconds() > cfg_.lost_after_s) {
      victims.give_up(target_);
      event = FsmEvent::kLost;
    } else {
      const double d = pose.distance_to(t->position);
      if (d < best_distance_ - cfg_.progress_m) {
        best_distance_ = d;
        progress_time_ = now;
      } else if ((now - progress_time_).seconds() > cfg_.approach_timeout_s) {
        victims.give_up(target_);
        event = FsmEvent::kTimedOut;
      }
    }
    if (event != FsmEvent::kNone) {
      state_ = FsmState::kExplore;
      target_ = 0;
    }
  } else if (const TrackedVictim* t = victims.nearest_of_interest(pose, now, cfg_.seen_within_s)) {
    state_ = FsmState::kApproach;
    target_ = t->id;
    best_distance_ = pose.distance_to(t->position);
    progress_time_ = now;
    event = FsmEvent::kApproachStarted;
  }
  if (event != FsmEvent::kNone) last_event_ = event;
  return event;
}

}  // namespace usar::controller
