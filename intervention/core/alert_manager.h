#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/core/sim_time.h"
#include "intervention/core/intervention_config.h"
#include "intervention/core/recogniser.h"

namespace usar::intervention {

enum class AlertState { kRaised, kAcknowledged, kResolved };

/// "raised", "acknowledged", "resolved".
const char* alert_state_name(AlertState s);

/// One alert and its lifecycle: raised -> acknowledged (by an operator) ->
/// resolved (automatically when the condition clears, or by an operator).
struct Alert {
  std::uint64_t id = 0;
  std::string robot_id;
  std::string recogniser;  ///< configured name, e.g. "stuck_strict"
  std::string kind;        ///< recogniser type, e.g. "stuck"
  Severity severity = Severity::kWarning;
  AlertState state = AlertState::kRaised;
  std::string message;
  std::vector<Evidence> evidence;
  Tick raised_tick = 0;
  SimTime raised_at;
  SimTime acknowledged_at;
  std::string acknowledged_by;
  SimTime resolved_at;
  std::string resolved_by;                 ///< "auto" or the operator id
  std::uint32_t escalations = 0;           ///< severity raised this many times
  std::vector<std::string> escalated_by;   ///< escalating recognisers that already acted on it

  bool open() const { return state != AlertState::kResolved; }
};

enum class AlertEventKind { kRaised, kAcknowledged, kResolved, kEscalated };

/// "raised", "acknowledged", "resolved", "escalated".
const char* alert_event_name(AlertEventKind k);

/// A change of one alert: what happened, when, by whom, and the alert after it.
struct AlertEvent {
  AlertEventKind kind = AlertEventKind::kRaised;
  SimTime at;
  std::string by;    ///< "auto", a recogniser name (escalations) or an operator id
  std::string note;  ///< the operator's note, if any
  Alert alert;       ///< the whole alert after the event
};

/// An operator command's outcome.
struct CommandOutcome {
  bool accepted = false;
  std::string reason;    ///< why it was refused, for a person; empty when accepted
  std::string robot_id;  ///< the alert's robot, if the alert is known
};

/// The alert lifecycle with hysteresis. For each (robot, recogniser) a
/// condition must hold for raise_after_cycles consecutive cycles to raise an
/// alert, and be absent for clear_after_cycles consecutive cycles to resolve
/// it automatically; while an alert is open the same condition never raises
/// another. An alert an operator resolved while its condition still holds
/// stays resolved: the condition must first be absent for clear_after_cycles
/// before it can raise a new one. Resolved alerts are kept, newest first, up
/// to `resolved_history`; older ones are retired (take_retired()).
///
/// Hold-off (against churn): after an alert resolved itself, the same
/// condition (robot, recogniser) does not raise a new one for
/// `hold_off_s` of sim time unless the recogniser says it changed
/// (Recogniser::changed, against the evidence of the alert that resolved).
/// A held-off condition that clears again (the alert would have resolved
/// again) starts the hold-off anew, so a condition that flickers keeps quiet
/// until a whole hold-off passes without it clearing again, or it becomes news.
///
/// Plain data, single-threaded, no I/O: the service journals and publishes the events.
class AlertManager {
 public:
  explicit AlertManager(int resolved_history = 200) : resolved_history_(resolved_history < 0 ? 0 : resolved_history) {}

  /// Feeds recogniser `rc`'s verdict for `robot` in the cycle of `tick`.
  /// A second verdict for the same tick replaces the first (it is not another
  /// cycle); verdicts for older ticks are ignored. Appends what changed to
  /// `events`. `recogniser` (may be null: nothing is news) judges, within the
  /// hold-off, whether an active verdict is news.
  void update(const std::string& robot, const RecogniserConfig& rc, RecogniserEffect effect, const Verdict& v,
              Tick tick, SimTime now, std::vector<AlertEvent>& events, const Recogniser* recogniser = nullptr);

  /// Raises this process held off (not raised because of the hold-off), in all.
  std::uint64_t held_off() const { return held_off_; }

  /// An operator acknowledges an open alert: it stays open, now owned by `operator_id`.
  CommandOutcome acknowledge(std::uint64_t id, const std::string& operator_id, const std::string& note, SimTime now,
                             std::vector<AlertEvent>& events);
  /// An operator resolves an open (raised or acknowledged) alert.
  CommandOutcome resolve(std::uint64_t id, const std::string& operator_id, const std::string& note, SimTime now,
                         std::vector<AlertEvent>& events);

  /// Replaces the state with alerts restored from the journal: open alerts
  /// keep their ids and times and own their condition again (no duplicate is
  /// raised while it holds); a condition whose newest alert an operator
  /// resolved stays quiet until it clears, as before; the newest
  /// `resolved_history` resolved alerts are kept. New alerts get ids above
  /// every restored id (`min_next_id` too).
  void restore(const std::vector<Alert>& alerts, std::uint64_t min_next_id = 1);

  /// Ids of resolved alerts that left the retention window since the last call.
  std::vector<std::uint64_t> take_retired();

  const Alert* find(std::uint64_t id) const;
  const std::map<std::uint64_t, Alert>& alerts() const { return alerts_; }
  /// The open alerts of `robot`, oldest first.
  std::vector<const Alert*> open_alerts(const std::string& robot) const;
  std::uint64_t next_id() const { return next_id_; }

 private:
  /// The alert an operator command names, or nullptr with `out.reason` saying why
  /// (unknown or forgotten id, missing operator id: "<needs> the operator's id ...").
  Alert* command_target(std::uint64_t id, const std::string& operator_id, const char* needs, CommandOutcome& out);
  struct Track {
    int holding = 0;  ///< consecutive cycles the condition held
    int absent = 0;   ///< consecutive cycles it was absent
    bool has_tick = false;
    Tick tick = 0;    ///< cycle of the last verdict
    int holding_before = 0;
    int absent_before = 0;
    std::optional<std::uint64_t> open_alert;
    bool suppressed = false;  ///< resolved by an operator while holding: wait until it clears
    bool holding_off = false;          ///< an auto-resolve started the hold-off at `hold_since`
    SimTime hold_since;
    std::vector<Evidence> hold_evidence;  ///< of the alert that resolved itself
    bool held_now = false;             ///< the condition holds but was held off: its clearing restarts the hold-off
  };
  using TrackKey = std::pair<std::string, std::string>;  // robot, recogniser name

  void resolve_locked(Alert& a, const std::string& by, const std::string& note, SimTime now,
                      std::vector<AlertEvent>& events);
  void retain(std::uint64_t resolved_id);
  void escalate(const std::string& robot, const RecogniserConfig& rc, const Verdict& v, SimTime now,
                std::vector<AlertEvent>& events);

  int resolved_history_;
  std::uint64_t next_id_ = 1;
  std::map<TrackKey, Track> tracks_;
  std::map<std::uint64_t, Alert> alerts_;
  std::map<std::string, std::set<std::uint64_t>> open_by_robot_;
  std::deque<std::uint64_t> resolved_order_;  ///< oldest first
  std::vector<std::uint64_t> retired_;
  std::uint64_t held_off_ = 0;
};

}  // namespace usar::intervention
