#pragma once

#include <string>
#include <vector>

#include "trials/core/findings.h"
#include "trials/core/study.h"

namespace usar::trials {

/// One CSV per trial: a header comment with the trial's description, then one
/// row per sample (time_s, coverage, victims_correct, real_correct,
/// negative_correct, misclassified, time_immobile_s, interactions,
/// thesis_interactions, then one column per interaction kind seen).
std::string trial_csv(const TrialResult& r);
/// Parses trial_csv()'s output back (used to rebuild a report from a results folder).
TrialResult parse_trial_csv(const std::string& text, const std::string& origin);

/// Appendix-A-like tables: per coverage level and metric, rows every sample
/// step, columns mean and standard deviation per control system.
std::string tables_markdown(const std::vector<TrialResult>& results, const StudyConfig& s);

/// One line chart (figures 5.12-5.15): a metric over time for one coverage
/// level, one line per control system with a +/- 1 sd band.
std::string plot_svg(const std::vector<TrialResult>& results, const StudyConfig& s, double level, Metric m);

/// The one-page report: setup, timing, which findings hold, links to the
/// tables and plots.
struct RunInfo {
  double wall_s = 0.0;
  double sim_s = 0.0;
  int parallel = 1;
  std::string command;
  std::vector<std::string> plots;  ///< file names, relative to the results folder
};
std::string report_markdown(const std::vector<TrialResult>& results, const StudyConfig& s, const RunInfo& info);

/// Figure 5.15: time immobile at the end of the trials by obstacle coverage,
/// one bar per control system (mean over worlds, with the sd as a whisker).
std::string immobile_by_level_svg(const std::vector<TrialResult>& results, const StudyConfig& s);

/// The mechanism behind the numbers: what the simulated operator's commands
/// were for (stuck alerts answered with an escape, guidance routes, behaviour
/// tuning, teleoperation routes and replans) and the commands by kind, per
/// control system and coverage level (means over worlds).
std::string mechanism_markdown(const std::vector<TrialResult>& results, const StudyConfig& s);

/// Our means beside the thesis's, for every metric, level and system: the
/// thesis's value where its text (5.6-5.7) gives one, "figure only" where only
/// its figures (not in the text we have) do.
std::string thesis_comparison_markdown(const std::vector<TrialResult>& results, const StudyConfig& s);

/// The fleet-size view: per fleet size, final coverage and interactions per robot.
std::string fleet_table_markdown(const std::vector<TrialResult>& results, const StudyConfig& s);

/// Robustness: for each (seed, laser noise) condition, whether each finding's ordering holds.
std::string robustness_markdown(const std::vector<TrialResult>& results, const StudyConfig& s);

}  // namespace usar::trials
