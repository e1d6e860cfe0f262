#pragma once

#include "common/core/geometry.h"
#include "common/core/sim_time.h"
#include "robot_controller/core/explore/frontier_explorer.h"
#include "robot_controller/core/fsm.h"
#include "robot_controller/core/perception/victims.h"
#include "robot_controller/core/teleop/waypoint_manager.h"

namespace usar::controller {

/// What move-to-goal is heading for (RobotStatus_.goal_kind).
enum class GoalKind { kNone, kObjectOfInterest, kWaypoint, kFrontier };
const char* goal_kind_name(GoalKind k);  ///< "", "object_of_interest", "waypoint", "frontier"

struct Goal {
  GoalKind kind = GoalKind::kNone;
  Vec2 point{0.0, 0.0};  ///< world frame
};

/// Goal selection for move-to-goal (thesis 4.5.2: "takes as a parameter a
/// point of interest"), in priority order:
///
/// 1. the object of interest the FSM is approaching (approach state);
/// 2. the operator's next waypoint, in modes where waypoints guide the autonomy
///    (`waypoints_guide`: weighted, behaviour switching and weighting);
/// 3. while exploring, a frontier of the robot's own searched map
///    (frontier_explorer.h), if explore.frontiers is on and the map exists;
/// 4. none: move-to-goal contributes nothing.
///
/// The explorer is only consulted when its frontier is the goal, so its
/// progress clock does not run while the robot is busy with something else.
Goal select_goal(const BehaviourFsm& fsm, const VictimsSchema& victims, const WaypointManager& waypoints,
                 bool waypoints_guide, FrontierExplorer& explorer, SearchMap* search, bool frontiers,
                 const Pose2D& pose, SimTime now);

}  // namespace usar::controller
