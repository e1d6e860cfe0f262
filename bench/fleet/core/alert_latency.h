#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace usar::bench::fleet {

/// Condition -> alert latency, in sim time, for one alert kind (victim_spotted).
///
/// The condition is observed on the wire, per robot, at the tick of the input that shows it
/// (a robot's victim candidates listing an unlabelled object in range); a run of consecutive
/// observations where it holds starts at its first tick (the onset). When an alert of the
/// kind is first seen raised for the robot, its latency is the sim time at which it arrived
/// minus the onset of the run it answers; that run is then answered. Alerts with no open
/// run (the condition was not seen) are counted, not timed; runs that ended without an alert
/// (shorter than the recogniser's raise_after) are counted too. A run that starts within the
/// recogniser's hold-off after the robot's last alert of the kind resolved is held: the
/// recogniser raises it only if something changed (another object, one that came close), so
/// it is counted apart and not timed.
class AlertLatency {
 public:
  explicit AlertLatency(double hold_off_s = 0) : hold_off_s_(hold_off_s) {}
  void set_hold_off(double hold_off_s) { hold_off_s_ = hold_off_s; }

  /// Robot `robot`'s condition at `tick` (sim time `sim_s`). Observations older than the
  /// robot's newest are ignored.
  void on_condition(const std::string& robot, std::uint64_t tick, double sim_s, bool holds);

  /// An alert with this id was seen raised for `robot` at sim time `now_sim_s` (arrival) and
  /// says it was raised at `raised_sim_s`. Each alert id counts once.
  void on_alert_raised(std::uint64_t alert_id, const std::string& robot, double raised_sim_s, double now_sim_s);

  /// The robot's alert of the kind resolved at sim time `resolved_sim_s` (starts its hold-off).
  void on_alert_resolved(const std::string& robot, double resolved_sim_s);

  /// Forgets what was timed so far (the warm-up's alerts), keeping each robot's open run.
  void reset_counts();

  const std::vector<double>& latencies_s() const { return latencies_; }         ///< arrival - onset
  const std::vector<double>& stamped_latencies_s() const { return stamped_; }   ///< raised_at - onset
  /// Arrival - raised_at of every alert first seen raised (held or not): the service's and the wire's lag.
  const std::vector<double>& lags_s() const { return lags_; }
  int held_runs() const { return held_runs_; }
  int alerts_without_condition() const { return unmatched_alerts_; }
  int runs_without_alert() const { return unanswered_runs_; }
  int runs() const { return runs_; }

 private:
  struct Robot {
    std::uint64_t newest_tick = 0;
    bool seen = false;
    bool in_run = false;
    bool answered = false;
    bool held = false;
    double onset_s = 0;
    double resolved_s = -1e300;
  };
  double hold_off_s_ = 0;
  std::map<std::string, Robot> robots_;
  std::map<std::uint64_t, bool> alerts_seen_;
  std::vector<double> latencies_, stamped_, lags_;
  int unmatched_alerts_ = 0, unanswered_runs_ = 0, runs_ = 0, held_runs_ = 0;
};

}  // namespace usar::bench::fleet
