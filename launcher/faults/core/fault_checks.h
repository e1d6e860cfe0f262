#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

// The fault-injection run's decisions and checks (issue 21, item 5), without processes or DDS:
// `usar_faults` (launcher/faults/usar_faults.cpp) feeds them what it observes and prints what
// they find. Tested in launcher_fault_checks_test, each check with its control case.
namespace usar::faults {

/// One SimRobotState_ sample as the checks need it (sim time, seconds).
struct SimSample {
  std::string robot;
  double stamp_s = 0.0;
  double last_command_s = 0.0;  ///< sim time of the robot's last velocity command
  bool safe_stopped = false;
  bool command_lapse = false;   ///< stopped because its commands lapsed (the sim's "safe stop ..." reason)
};

/// What the samples after a controller's kill say about one of its robots.
struct SafeStop {
  std::optional<double> after_s;  ///< the first lapse stop's stamp - last command (s of sim time)
  bool resumed = false;           ///< a sample after that stop is not stopped
  /// False when the robot's commands came back before its sim time ran `timeout_s` past the last
  /// one: in lockstep the sim waits for a dead controller's commands (its barrier), so sim time
  /// may barely move while the controller restarts, and no safe stop is due.
  bool required = true;
  double longest_lapse_s = 0.0;   ///< the longest stamp - last command seen before the stop or the comeback
  /// Empty when the robot stopped within [timeout_s, timeout_s + tick_s] of its last command and
  /// resumed; else what went wrong.
  std::string problem;
};

/// Judges `robot` from the samples received since its controller was killed (arrival order): the
/// sim must stop it at its command timeout `timeout_s` (decided then, published with the next
/// tick: at most `tick_s` later) and a later sample must show it going again; or its commands
/// must come back (a sample with a newer command than the first one's) before any sample shows
/// `timeout_s` + `tick_s` of sim time without them, the stamp of the tick that stops the robot
/// (then no stop is due: `required` is false). The latter
/// only with `lockstep` (the sim waits for commands); in real time the stop is always due.
SafeStop check_safe_stop(const std::vector<SimSample>& since_kill, const std::string& robot, double timeout_s,
                         double tick_s, bool lockstep = false);

/// The robots, other than those in `except`, with a command-lapse stop among `samples`.
std::set<std::string> lapse_stopped(const std::vector<SimSample>& samples, const std::set<std::string>& except);

/// A numbered stream that must have no gaps and never give a number to two different things:
/// the registry's revisions, the alerts' ids. A number's `identity` (what it names: a victim
/// record's id and label, an alert's robot, recogniser and tick) must never change; its `stage`
/// (an alert's state: raised 0, acknowledged 1, resolved 2) must never go back. Samples may
/// repeat (a restarted service republishes what it restored).
class SequenceLedger {
 public:
  explicit SequenceLedger(std::string what) : what_(std::move(what)) {}
  /// Number `n` (>= 1) seen, naming `identity`, at `stage`.
  void seen(std::uint64_t n, const std::string& identity, int stage = 0);
  /// The highest number seen (0 = none).
  std::uint64_t newest() const { return entries_.empty() ? 0 : entries_.rbegin()->first; }
  std::size_t size() const { return entries_.size(); }
  /// Numbers 1 .. newest() never seen: "registry revision 7 missing (of 1..12)".
  std::vector<std::string> gaps() const;
  /// Every number reused for something else or gone back a stage, in the order seen.
  const std::vector<std::string>& conflicts() const { return conflicts_; }
  /// gaps() and conflicts() together.
  std::vector<std::string> problems() const;

 private:
  struct Entry {
    std::string identity;
    int stage = 0;
  };
  std::string what_;
  std::map<std::uint64_t, Entry> entries_;
  std::vector<std::string> conflicts_;
};

/// Every operator command sent and every reply received, by command id: each command must be
/// answered exactly once.
class ReplyLedger {
 public:
  void sent(const std::string& command_id);
  void replied(const std::string& command_id, bool accepted);
  std::size_t sent_count() const { return sent_.size(); }
  std::size_t accepted_count() const;
  /// Commands sent and never answered ("reply lost"), answered more than once, and replies to ids
  /// never sent. Call once every reply that will come has come.
  std::vector<std::string> problems() const;

 private:
  std::set<std::string> sent_;
  std::map<std::string, std::vector<bool>> replies_;  ///< id -> accepted, per reply
};

/// Where two views of the same keyed state (the console's over WebSocket, the bridge's over DDS;
/// values are serialized samples) differ: "victim 3 differs", "victim 4 only in the bridge's".
/// `common_only`: compare only the keys both have (streams sampled at different moments, e.g.
/// fleet states by tick), and say so if they have none in common.
std::vector<std::string> view_differences(const std::string& what, const std::map<std::string, std::string>& console,
                                          const std::map<std::string, std::string>& bridge, bool common_only);

/// Which service is killed next, and when: seeded, so a run is repeated by its seed.
class KillPlan {
 public:
  KillPlan(std::uint64_t seed, std::vector<std::string> services, double min_wait_s, double max_wait_s);
  /// The next service to kill (uniformly among the services) and the wait before killing it (s,
  /// uniform in [min_wait_s, max_wait_s]): a random moment of the run.
  std::pair<std::string, double> next();

 private:
  std::mt19937_64 rng_;
  std::vector<std::string> services_;
  double min_wait_s_, max_wait_s_;
};

/// "kill 3/20, 1:12 elapsed, ETA 4:48" (ETA from the mean time per kill so far); by time
/// (`total` 0, `budget_s` > 0): "kill 3, 1:12 elapsed of 5:00, ETA 3:48".
std::string progress_line(int done, int total, double elapsed_s, double budget_s);

}  // namespace usar::faults
