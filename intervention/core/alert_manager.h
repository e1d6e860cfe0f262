#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/core/sim_time.h"
#include "intervention/core/intervention_config.h"
#include "intervention/core/recogniser.h"

namespace usar::intervention {

enum class AlertState { kRaised, kAcknowledged, kResolved };

struct Alert {
  std::uint64_t id = 0;
  std::string robot_id;
  std::string recogniser;  ///< configured name
  std::string kind;        ///< recogniser type
  Severity severity = Severity::kWarning;
  AlertState state = AlertState::kRaised;
  std::string message;
  std::vector<Evidence> evidence;
  Tick raised_tick = 0;
  SimTime raised_at;
  SimTime acknowledged_at;
  std::string acknowledged_by;
  SimTime resolved_at;
  std::string resolved_by;
  std::uint32_t escalations = 0;

  bool open() const { return state != AlertState::kResolved; }
};

/// Alert lifecycle with hysteresis: a condition must hold for
/// raise_after_cycles consecutive cycles to raise an alert and be absent for
/// clear_after_cycles to resolve it; while it is open, the same condition
/// never raises a duplicate.
class AlertManager {
 public:
  explicit AlertManager(std::uint64_t first_id = 1) : next_id_(first_id) {}

  /// Feeds recogniser `rc`'s verdict for `robot` in this cycle. Returns the
  /// alert if this changed it (raised or resolved), else nullptr.
  const Alert* update(const std::string& robot, const RecogniserConfig& rc, const Verdict& v, Tick tick, SimTime now);

  const std::map<std::uint64_t, Alert>& alerts() const { return alerts_; }

 private:
  struct Track {
    int holding = 0;
    int absent = 0;
    std::optional<std::uint64_t> open_alert;
  };
  std::uint64_t next_id_;
  std::map<std::pair<std::string, std::string>, Track> tracks_;
  std::map<std::uint64_t, Alert> alerts_;
};

}  // namespace usar::intervention
