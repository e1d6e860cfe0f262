#pragma once

#include <atomic>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "trials/core/findings.h"
#include "trials/core/study.h"

namespace usar::trials {

/// How the runner spreads a study over its parallel slots: slot s runs on
/// `domains[s % size]` when domains are given (tests), else on `domain_base + s`.
struct SlotPlan {
  int parallel = 1;          ///< slots (trials at once), >= 1
  int domain_base = 60;
  std::vector<int> domains;  ///< explicit DDS domain per slot, or empty
};

/// The slots of `study_parallel` overridden by `requested` (> 0) and capped at
/// the number of explicit `domains`, when any are given.
SlotPlan slot_plan(int study_parallel, int requested, int domain_base, const std::vector<int>& domains);

/// The DDS domain slot `slot` runs its trials on.
int slot_domain(const SlotPlan& plan, int slot);

/// Hands out the trials to the slots in execution order (execution_order),
/// each once; thread-safe.
class TrialQueue {
 public:
  explicit TrialQueue(std::vector<std::size_t> order) : order_(std::move(order)) {}

  /// The next trial (an index into the plan), or none when all are handed out.
  std::optional<std::size_t> next();

 private:
  std::vector<std::size_t> order_;
  std::atomic<std::size_t> next_{0};
};

/// The operator's decision period in whole sim ticks (>= 1), the period the sim waits for it.
int decision_every_ticks(double decision_period_s, double tick_s);

/// The study file `name_or_file` names: a path (has a '/' or ends in .yaml) as
/// given, else `<config_dir>/<name>.yaml`.
std::string study_file(const std::string& name_or_file, const std::string& config_dir);

/// A failed trial's result: `spec`, failed, `why`, nothing measured.
TrialResult failed_trial(const TrialSpec& spec, const std::string& why);
/// Why a trial failed when one of its processes exited first.
std::string exited_failure(const std::string& process, const std::string& exit, const std::string& log_file);
/// Why a trial failed when it ran out of wall time.
std::string timeout_failure(double trial_timeout_s);

/// The results folder's trial CSV of `spec`, relative to the folder: "trials/<id>.csv".
std::string trial_csv_file(const TrialSpec& spec);

/// One plot of the report: a metric on one coverage level.
struct PlotFile {
  double level = 0.0;
  Metric metric = Metric::kCoverage;
  std::string file;  ///< relative to the results folder, e.g. "plots/coverage_c10.svg"
};
/// The report's plots, per coverage level: coverage, victims, the thesis's interactions, time immobile.
std::vector<PlotFile> study_plots(const StudyConfig& s);

/// Live figures of a running study, for the progress line.
struct ProgressFigures {
  int done = 0, total = 0, failed = 0;  ///< trials finished, planned, failed
  double sim_s = 0.0;          ///< sim seconds run so far, finished and running trials
  double trial_wall_sum = 0.0; ///< wall seconds of the finished trials, summed
};
/// "[####....] 3/9 trials  sim 12x real time  elapsed 1:02  left ~2:04" after `wall_s`
/// wall seconds with `parallel` slots; "(n failed)" after the count when any failed.
std::string progress_line(const ProgressFigures& p, double wall_s, int parallel);
/// `fraction` (0..1) as a bar of `width` characters ('#' done, '.' to do).
std::string progress_bar(double fraction, int width);
/// `s` seconds as m:ss (negative as 0:00).
std::string minutes_seconds(double s);

/// The results sorted by trial id (the order report-only reads them in).
void sort_by_id(std::vector<TrialResult>& results);
/// The study's wall seconds estimated from its trials' (report-only: no clock to read).
double estimated_wall_s(const std::vector<TrialResult>& results, int parallel);
/// Sim seconds of all trials.
double total_sim_s(const std::vector<TrialResult>& results);
/// Failed trials.
int failed_count(const std::vector<TrialResult>& results);
/// The runner's exit code: 0 when every trial ran, 3 when any failed.
int study_exit_code(const std::vector<TrialResult>& results);
/// The summary printed at the end: the report line, then the findings over all worlds.
std::string study_summary(const std::string& report_file, const std::vector<TrialResult>& results, double wall_s,
                          const std::vector<Finding>& findings);

}  // namespace usar::trials
