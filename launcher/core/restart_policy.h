#pragma once

#include <deque>
#include <map>
#include <string>
#include <vector>

#include "launcher/core/restart_config.h"

namespace usar::launch {

/// What a supervised process is, as far as restarting it goes.
enum class ServiceRole { kSim, kController, kIntervention, kBridge, kOther };

/// The role of a program the launcher starts ("usar_sim" -> kSim, ...).
ServiceRole role_of_program(const std::string& program);
/// "sim", "controller", "intervention", "bridge", "service".
const char* role_name(ServiceRole r);

/// How a process ended: by exit(code) or by a signal.
struct ExitCause {
  bool exited = false;  ///< true: exit(code); false: killed by `signal`
  int code = 0;
  int signal = 0;
  /// "code 3", "signal 9".
  std::string text() const;
};

/// What the launcher does about a death.
enum class Verdict {
  kRestart,      ///< start it again after `delay_s`
  kGiveUp,       ///< past the budget: it stays down, every other process keeps running
  kStopAll,      ///< past the budget of a service the run cannot do without (the bridge): stop everything
  kMissionOver,  ///< the sim died: a new sim would not restore the world, so the mission ends
};

struct Decision {
  Verdict verdict = Verdict::kRestart;
  double delay_s = 0.0;   ///< kRestart: wait this long before starting it (s)
  int restart = 0;        ///< kRestart: this is its n-th restart in this run (1 = first)
  int in_window = 0;      ///< restarts within the window, this one included (kRestart) or the budget spent
  std::string reason;     ///< one line for the operator: why this verdict
  /// kRestart after a stalled handshake with one peer past launch.restart.max_handshake_restarts:
  /// start it with that peer's stalls ignored from now on (dds.security.handshake_ignore); a stall
  /// with any other peer still restarts it. Empty otherwise.
  std::string ignore_peer;
  /// The same for a stall whose peer the service did not report (no report file): nothing to key
  /// the bound by, so past it the service is started with the stall watch off
  /// (dds.security.handshake_timeout_s=0).
  bool handshake_watch_off = false;
};

/// The peer of a stalled handshake, as the service reported it before exiting to be restarted.
struct StalledPeer {
  std::string key;   ///< its GUID prefix (what the stalled handshake identifies); empty: not reported
  std::string name;  ///< its participant name (as it announced it; for the log only)
};

/// The state of one supervised process, as the status monitor and the console show it.
enum class ServiceStateKind { kRunning, kRestarting, kDown, kStopped };

struct ServiceState {
  std::string service;              ///< "robot_2", "ctl_1-4", "hmi", "sim", "intervention"
  ServiceRole role = ServiceRole::kOther;
  std::vector<std::string> robots;  ///< the robots a controller process hosts
  ServiceStateKind state = ServiceStateKind::kRunning;
  int restarts = 0;                 ///< restarts so far in this run
  std::string last_exit;            ///< "signal 9", "code 1"; empty if it never died
};

/// "controller restarting (2nd time, last exit: signal 9)", "controller down (restart budget spent, last
/// exit: code 1)", "controller running (restarted 2 times, last exit: signal 9)"; empty when it runs and never died.
std::string describe(const ServiceState& s);

/// "1st", "2nd", "3rd", "4th", "11th", "21st", ...
std::string ordinal(int n);

/// The restart decisions of one run: which death gets a restart, after how long, and which ends the run.
/// Pure: the caller gives the time (seconds on any monotonic clock) and carries the decision out.
class RestartPolicy {
 public:
  explicit RestartPolicy(RestartConfig config);

  /// `service` (of `role`) ended on its own at `now_s` (not a clean end of the sim's run, which the
  /// caller handles). Records a restart when the verdict is kRestart. `stalled` names the peer of a
  /// stalled handshake (exit code kHandshakeRestartCode): the bound is per service and peer.
  Decision on_death(const std::string& service, ServiceRole role, const ExitCause& cause, double now_s,
                    const StalledPeer& stalled = {});

  /// The wait before the n-th restart within a window (n >= 1), in seconds.
  double backoff_s(int n) const;

  const RestartConfig& config() const { return config_; }

 private:
  RestartConfig config_;
  struct History {
    std::deque<double> restarts_at;  ///< within the window
    int total = 0;
    std::map<std::string, int> handshake;  ///< restarts for a stalled handshake (not in restarts_at), per peer key
  };
  std::map<std::string, History> history_;
};

}  // namespace usar::launch
