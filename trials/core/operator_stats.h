#pragma once

#include <cstdint>

namespace usar::trials {

/// How much of the operator's attention the fleet got (issue 22.7, docs/trials.md "Fleet-size
/// sweep"): how long alerts that need the operator waited, and how long robots ran without a command.
struct OperatorLoadSummary {
  std::uint64_t help_alerts = 0;    ///< stuck and confused alerts raised (seen by the operator)
  std::uint64_t answered = 0;       ///< of those, followed by a command to their robot while open
  std::uint64_t cleared_first = 0;  ///< of those, cleared before any command to their robot
  std::uint64_t open_at_end = 0;    ///< of those, still open and unanswered when the trial ended
  double wait_median_s = 0.0;       ///< raised -> first command to the robot, or cleared (answered and cleared ones)
  double wait_p90_s = 0.0;          ///< ... its 90th percentile
  double neglect_mean_s = 0.0;      ///< mean stretch a robot ran without a command (s)
  double neglect_max_s = 0.0;       ///< the longest such stretch of any robot (s)
};

/// What the simulated operator did, by purpose (the mechanism behind its
/// interaction counts; docs/trials.md, "The simulated operator").
struct OperatorActivity {
  std::uint64_t stuck_answered = 0;     ///< stuck alerts answered with an escape
  std::uint64_t confused_answered = 0;  ///< confused alerts answered with a route
  std::uint64_t guidance_routes = 0;    ///< blending: routes to unsearched space without an alert
  std::uint64_t tuning_commands = 0;    ///< blending: behaviour parameters changed
  std::uint64_t replans = 0;            ///< teleoperation: robots freed after no progress
  std::uint64_t routes = 0;             ///< teleoperation: routes sent
  std::uint64_t stuck_alerts_seen = 0;  ///< distinct stuck alerts the operator saw
  std::uint64_t freed = 0;              ///< of those, robots that then moved 0.3 m from where the alert found them
  double median_free_s = 0.0;           ///< median time from seeing a stuck alert to the robot moving again (freed ones)
  OperatorLoadSummary load;             ///< alert waits and neglect (OperatorLoad)
};

/// What the simulated operator did in a trial, written at its exit as
/// operator_stats.yaml (usar_operator --stats FILE) and read by the runner.
struct OperatorStats {
  std::uint64_t commands = 0;          ///< commands sent
  std::uint64_t accepted = 0;          ///< replies that accepted one
  std::uint64_t rejected = 0;          ///< replies that rejected one
  std::uint64_t incomplete_views = 0;  ///< lockstep decision ticks decided on an incomplete view
  std::uint64_t unanswered = 0;        ///< lockstep commands without a reply in time
  OperatorActivity activity;
};

}  // namespace usar::trials
