#pragma once

#include <optional>
#include <vector>

#include "common/core/occupancy_grid.h"
#include "robot_controller/core/action_vector.h"
#include "robot_controller/core/controller_config.h"
#include "robot_controller/core/perception/obstacles.h"

namespace usar::controller {

/// Where a command came from (RobotStatus_.evaluator[].source).
enum class CommandSource { kAutonomy, kJoystick, kWaypoints };
const char* source_name(CommandSource s);

/// What the evaluator found wrong with a command (thesis 4.7.5: "those that lead
/// the robot into an obstacle, and those that lead the agent away from an unidentified victim").
enum class EvaluatorReason { kTooCloseToObstacle, kAwayFromObjectOfInterest };

/// One finding, published in the robot's status. `factor` is what the
/// magnitude was (or, with override, would have been) multiplied by.
struct EvaluatorNote {
  CommandSource source = CommandSource::kAutonomy;
  EvaluatorReason reason = EvaluatorReason::kTooCloseToObstacle;
  double factor = 1.0;
  bool applied = true;       ///< false: override on, reported only
  char message[192] = {0};   ///< a sentence for the operator (fixed storage: the tick never allocates)
};

/// What the evaluator can see: the robot's pose, this cycle's laser returns,
/// the robot's own map (for what the laser cannot see behind it) and the
/// nearest unidentified object of interest.
struct EvaluationScene {
  Pose2D pose;
  const ObstaclesSchema* obstacles = nullptr;
  /// Optional: the returns within reach() of the robot (a subset of obstacles'),
  /// gathered once per cycle for every source's evaluation.
  const std::vector<ObstacleReturn>* near = nullptr;
  const OccupancyGrid* map = nullptr;          ///< may be null (extent not known yet)
  std::optional<Vec2> object_of_interest;      ///< world frame
};

/// The verdict on one command.
struct Evaluation {
  ActionVector vector;             ///< after evaluation (unchanged when nothing applied)
  double factor = 1.0;             ///< product of the reasons' factors
  bool too_close = false;
  bool away = false;
  double clearance_now = 0.0;      ///< m from the robot's centre to the nearest obstacle now
  double clearance_predicted = 0.0;///< m, the minimum along the predicted path
  double interest_now = 0.0;       ///< m to the object of interest now (0 if none)
  double interest_predicted = 0.0;
};

/// The command evaluator (thesis 4.7.5), applied to every source, the
/// autonomous one included.
///
/// It predicts the path the command would drive (the drive mapping of drive.h,
/// integrated exactly as a unicycle arc) over evaluator.horizon_s, at
/// evaluator.samples points, and flags the command if
///
/// - *too close*: the minimum clearance along the path (robot centre to the
///   nearest laser return; for points the laser cannot see, such as behind the
///   robot when reversing, to the nearest map cell with value > 0) is below
///   evaluator.clearance_m AND below the clearance now (minus tolerance_m): a
///   command that turns in place or backs away from a wall is not flagged;
/// - *away*: the predicted end point is farther (by more than tolerance_m) from
///   the nearest unidentified object of interest than the robot is now.
///
/// A flagged command keeps its direction and gets the magnitude
///
///   M' = factor * min(M, drive.full_speed_magnitude),
///   factor = obstacle_factor (if too close) * away_factor (if away)
///
/// i.e. it is lowered (M' < M), never raised and never zeroed (factor > 0),
/// and the clamp to the full-speed magnitude makes the lowering slow the robot
/// even when M saturates the drive. With `unquestioned` (override) the
/// findings are reported and nothing is applied.
class CommandEvaluator {
 public:
  CommandEvaluator(const EvaluatorConfig& cfg, const DriveConfig& drive) : cfg_(cfg), drive_(drive) {}

  /// Called in the control loop (never allocates beyond `notes`' capacity; a full
  /// `notes` drops further findings). Appends one note per finding.
  Evaluation evaluate(const ActionVector& v, bool reverse, const EvaluationScene& scene, bool unquestioned,
                      CommandSource source, std::vector<EvaluatorNote>& notes) const;

  /// The predicted positions (robot frame at the start) after k * horizon / samples, k = 1..samples.
  /// Returns the number written (<= kMaxSamples).
  static constexpr int kMaxSamples = 16;
  int predict(const Velocity& cmd, Vec2* points) const;

  const EvaluatorConfig& config() const { return cfg_; }
  /// How far from the robot an obstacle can matter to any command (m):
  /// the farthest the drive goes in the horizon plus the clearance.
  double reach() const { return drive_.max_linear * cfg_.horizon_s + cfg_.clearance_m; }

 private:
  double clearance(const Vec2& local, const EvaluationScene& scene, bool use_map) const;
  EvaluatorConfig cfg_;
  DriveConfig drive_;
};

}  // namespace usar::controller
