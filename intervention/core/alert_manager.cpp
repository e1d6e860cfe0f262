#include "intervention/core/alert_manager.h"

namespace usar::intervention {

const Alert* AlertManager::update(const std::string& robot, const RecogniserConfig& rc, const Verdict& v, Tick tick,
                                  SimTime now) {
  Track& t = tracks_[{robot, rc.name}];
  if (v.active) {
    ++t.holding;
    t.absent = 0;
    if (!t.open_alert && t.holding >= rc.raise_after_cycles) {
      Alert a;
      a.id = next_id_++;
      a.robot_id = robot;
      a.recogniser = rc.name;
      a.kind = rc.type;
      a.severity = rc.severity;
      a.message = v.message;
      a.evidence = v.evidence;
      a.raised_tick = tick;
      a.raised_at = now;
      t.open_alert = a.id;
      return &(alerts_[a.id] = std::move(a));
    }
    return nullptr;
  }
  t.holding = 0;
  if (!t.open_alert) return nullptr;
  if (++t.absent < rc.clear_after_cycles) return nullptr;
  Alert& a = alerts_[*t.open_alert];
  t.open_alert.reset();
  t.absent = 0;
  a.state = AlertState::kResolved;
  a.resolved_at = now;
  a.resolved_by = "auto";
  return &a;
}

}  // namespace usar::intervention
