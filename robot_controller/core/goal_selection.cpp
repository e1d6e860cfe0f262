#include "robot_controller/core/goal_selection.h"

namespace usar::controller {

const char* goal_kind_name(GoalKind k) {
  switch (k) {
    case GoalKind::kNone: return "";
    case GoalKind::kObjectOfInterest: return "object_of_interest";
    case GoalKind::kWaypoint: return "waypoint";
    case GoalKind::kFrontier: return "frontier";
  }
  return "";
}

Goal select_goal(const BehaviourFsm& fsm, const VictimsSchema& victims, const WaypointManager& waypoints,
                 bool waypoints_guide, FrontierExplorer& explorer, SearchMap* search, bool frontiers,
                 const Pose2D& pose, SimTime now) {
  Goal g;
  if (fsm.state() == FsmState::kApproach) {
    if (const TrackedVictim* t = victims.find(fsm.target())) {
      g.kind = GoalKind::kObjectOfInterest;
      g.point = t->position;
    }
  }
  if (g.kind == GoalKind::kNone && waypoints_guide && !waypoints.empty()) {
    g.kind = GoalKind::kWaypoint;
    g.point = waypoints.at(0);
  }
  if (g.kind == GoalKind::kNone && frontiers && search != nullptr) {
    if (auto f = explorer.update(*search, pose, now)) {
      g.kind = GoalKind::kFrontier;
      g.point = *f;
    }
    return g;
  }
  explorer.drop();
  return g;
}

}  // namespace usar::controller
