#pragma once

#include <string>
#include <vector>

#include "common/core/params.h"

namespace usar::intervention {

/// How urgently an alert needs the operator. Ordered: a larger value is more urgent.
enum class Severity { kInfo = 0, kWarning = 1, kCritical = 2 };

/// "info", "warning", "critical".
const char* severity_name(Severity s);

/// One configured recogniser: a registered type under a user-chosen name, with
/// its parameters and hysteresis. A profile may configure the same type twice
/// under different names (e.g. stuck and stuck_strict).
struct RecogniserConfig {
  std::string name;
  std::string type;
  bool enabled = true;
  Severity severity = Severity::kWarning;
  int raise_after_cycles = 1;   ///< the condition must hold this many consecutive cycles
  int clear_after_cycles = 10;  ///< and be absent this many before the alert resolves itself
  /// After an alert resolved itself, the same condition does not raise it
  /// again for this long (sim seconds) unless the recogniser says something
  /// changed (Recogniser::changed); 0 = no hold-off.
  double hold_off_s = 0.0;
  ParamSet params;
};

/// The intervention service's profile section (`intervention:`).
struct InterventionConfig {
  int memory_cycles = 5;                       ///< perception memory depth (thesis 4.7.4: five)
  std::vector<RecogniserConfig> recognisers;   ///< filled with default_recognisers() by the profile loader
  /// Append-only alert journal; relative paths are relative to the working
  /// directory. Empty = no journal (alerts do not survive a restart).
  std::string journal_path = "run/alerts.journal";
  /// Flush each journal record to the disk (fdatasync) before publishing it:
  /// survives a power loss, not only a killed process.
  bool journal_sync = true;
  /// Resolved alerts kept (newest first) for consoles that join late; older
  /// ones are unregistered from DDS and forgotten (the journal keeps them).
  int resolved_history = 200;
  /// The running service compacts its journal (atomically) once the file
  /// holds more than this many KiB, so a long mission's journal stays bounded.
  int journal_compact_kib = 1024;
  /// Real time: once the service is this many ticks behind (a drained batch holds more than
  /// ticks x robots x 5 inputs), superseded periodic inputs are dropped (conflate_backlog());
  /// 0 = never. Lockstep never drops.
  int lag_conflate_ticks = 10;
};

}  // namespace usar::intervention
