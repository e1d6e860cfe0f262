#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/core/sim_time.h"

namespace usar::trials {

// Alert precision and recall against ground truth (docs/intervention.md,
// "Measuring alerts"): the simulation knows when a robot is wedged
// (commanded to move, in contact, not moving); the intervention service must
// find that out from what robots perceive. This matches one recogniser's
// alerts to the wedged episodes of the truth.

/// One tick of one robot's ground truth.
struct TruthSample {
  Tick tick = 0;
  SimTime stamp;        ///< sim time of the tick
  bool wedged = false;
};

/// One alert's lifetime.
struct AlertSpan {
  std::uint64_t id = 0;
  std::string robot_id;
  SimTime raised;
  std::optional<SimTime> resolved;  ///< nullopt = still open at the end of the run
};

struct ScoreConfig {
  /// Wedged runs separated by less than this are one episode (contact jitter).
  double merge_gap_s = 1.0;
  /// Episodes shorter than this are brief contacts: an alert for one is not a
  /// false alarm, but missing one is not a miss either.
  double min_episode_s = 1.0;
  /// An alert raised within this of a wedged episode (before or after) matches it.
  double slack_s = 1.0;
  /// Latency that counts as timely detection (reported separately).
  double timely_s = 2.0;
  /// Episodes that began, and alerts raised, before this sim time are left
  /// out (a warm-up while DDS discovery completes).
  double from_s = 0.0;
};

struct Episode {
  std::string robot_id;
  SimTime start;
  SimTime end;               ///< end of the last wedged tick
  bool counted = false;      ///< long enough to count for recall (and after the warm-up)
  bool detected = false;
  double latency_s = 0.0;    ///< first matching alert's raise - start (0 if already open)
  std::uint64_t alert_id = 0;
};

struct AlertVerdict {
  AlertSpan alert;
  bool true_positive = false;
};

struct Score {
  std::vector<Episode> episodes;  ///< every wedged episode, counted or not
  std::vector<AlertVerdict> alerts;
  int counted_episodes = 0;
  int detected_episodes = 0;
  int timely_episodes = 0;        ///< detected within timely_s
  int true_alerts = 0;
  double recall = 0.0;            ///< detected / counted (1 if none counted)
  double precision = 0.0;         ///< true alerts / alerts (1 if no alerts)
  double median_latency_s = 0.0;
  double max_latency_s = 0.0;
};

/// Wedged episodes of one robot from its truth series (sorted by tick).
std::vector<Episode> wedged_episodes(const std::string& robot_id, const std::vector<TruthSample>& series,
                                     double tick_period_s, const ScoreConfig& cfg);

/// Scores `alerts` (one recogniser's) against the truth of every robot.
Score score_alerts(const std::map<std::string, std::vector<TruthSample>>& truth, const std::vector<AlertSpan>& alerts,
                   double tick_period_s, const ScoreConfig& cfg = {});

/// Adds b's counts to a (several runs, one figure).
Score combine(const Score& a, const Score& b);

/// Appends `s` to one robot's truth `series` if it is of a later tick than the
/// last (a repeated or late tick is dropped); returns whether it did.
bool append_truth(std::vector<TruthSample>& series, const TruthSample& s);

/// One alert as the intervention service last published it.
struct RaisedAlert {
  std::string kind;        ///< e.g. "stuck"
  std::string recogniser;  ///< the recogniser that raised it
  AlertSpan span;
};

/// The spans of the alerts of `kind`, per recogniser, in the order given;
/// `kind` itself with no spans when no alert is of that kind (so it is still scored).
std::map<std::string, std::vector<AlertSpan>> alerts_by_recogniser(const std::vector<RaisedAlert>& alerts,
                                                                   const std::string& kind);

}  // namespace usar::trials
