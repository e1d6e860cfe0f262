#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/core/sim_time.h"
#include "hmi_bridge/core/commands.h"
#include "trials/core/operator_stats.h"

namespace usar::trials {

/// Measures, from what the simulated operator saw and sent, how long each stuck or confused
/// alert waited for the operator (from its raise time to the operator's first command to that
/// robot, or to the first look at which it had cleared) and each robot's neglect stretches (from
/// the trial's start, or the end of an interaction, to the next command to it, or to the trial's
/// end). Commands that reach the robot count (joystick, waypoints, behaviour, mode, stop);
/// selecting a robot, labelling a victim or acknowledging an alert do not. Commands to a robot
/// less than `merge_s` apart are one interaction (a held joystick is resent at every look).
/// Plain C++, deterministic for a sequence of calls.
class OperatorLoad {
 public:
  struct Params {
    double merge_s = 1.0;  ///< commands to a robot this close are one interaction (s)
    std::set<std::string> help_kinds{"stuck", "confused"};
  };
  struct OpenAlert {
    std::uint64_t id = 0;
    std::string robot_id;
    std::string kind;
    SimTime raised_at;
  };

  OperatorLoad(Params p, std::vector<std::string> robot_ids);

  /// One look at the console at `now`: the alerts open now (a help alert not seen before
  /// starts waiting at its raise time; one seen before and no longer open has cleared).
  void on_look(SimTime now, const std::vector<OpenAlert>& open);
  /// A command the operator sent at `now`.
  void on_command(SimTime now, const bridge::OperatorCommand& c);
  /// The summary with the trial ending at `end` (open stretches and alerts closed there).
  OperatorLoadSummary summary(SimTime end) const;

 private:
  struct Waiting {
    std::string robot_id;
    SimTime raised_at;
  };
  Params p_;
  std::vector<std::string> robots_;
  std::map<std::uint64_t, Waiting> waiting_;  ///< help alerts seen, open and not yet answered
  std::set<std::uint64_t> known_;             ///< every help alert seen
  std::vector<double> waits_s_;
  std::uint64_t answered_ = 0, cleared_ = 0;
  std::map<std::string, SimTime> last_command_;  ///< per robot, its latest command
  std::vector<double> stretches_s_;              ///< closed neglect stretches
};

}  // namespace usar::trials
