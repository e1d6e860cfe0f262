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
/// Every look and command is kept with its time, and summary(end) counts only those at or before
/// the trial's end: the operator looks on for a tick or two until the system is stopped, and what
/// it saw or sent then (an alert answered or cleared, a stretch closed) would differ run to run.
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
  /// The summary with the trial ending at `end`, of the looks and commands at or before it (open
  /// stretches and alerts closed there).
  OperatorLoadSummary summary(SimTime end) const;

 private:
  struct Waiting {
    std::string robot_id;
    SimTime raised_at;
  };
  /// A look (its open help alerts) or a command (the robot it reached), with its time.
  struct Event {
    SimTime at;
    bool look = false;
    std::vector<OpenAlert> open;  ///< look: the help alerts open
    std::string robot_id;         ///< command: the robot it reached
  };
  /// The figures of the events replayed so far.
  struct Tally {
    std::map<std::uint64_t, Waiting> waiting;  ///< help alerts seen, open and not yet answered
    std::set<std::uint64_t> known;             ///< every help alert seen
    std::vector<double> waits_s;
    std::uint64_t answered = 0, cleared = 0;
    std::map<std::string, SimTime> last_command;  ///< per robot, its latest command
    std::vector<double> stretches_s;              ///< closed neglect stretches
  };
  void replay(const Event& e, Tally& t) const;

  Params p_;
  std::vector<std::string> robots_;
  std::vector<Event> events_;  ///< in call order (their times never decrease)
};

}  // namespace usar::trials
