#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "system/profile/profile.h"
#include "trials/core/study.h"
#include "trials/core/study_run.h"
#include "trials/node/trial_runner.h"

namespace usar::trials {

/// What the command line asks of a study run.
struct StudyOptions {
  std::string study = "thesis";  ///< a study's name (in config_dir) or file
  std::string config_dir;        ///< the studies and the default operator profile
  std::string out;               ///< the results folder, or empty: results/<study name>
  int parallel = 0;              ///< trials at once, or 0: the study's
  int domain_base = 60;
  std::vector<int> domains;      ///< explicit DDS domain per slot (instead of domain_base)
  bool report_only = false;      ///< rewrite tables, plots and report from out/trials/*.csv
  bool keep_logs = false;
  bool record = false;           ///< record each trial to MCAP (out/trials/<trial>.mcap)
  bool digest = false;           ///< lockstep digests of each trial to out/digests/<trial>/ (usar_lockstep_diff)
  bool secure = false;           ///< DDS Security for every trial (docs/trials.md, "Secure trials")
  std::string command;           ///< the command line, for the report
};

/// Live figures of the running trials, for the progress line; thread-safe.
class StudyProgress {
 public:
  explicit StudyProgress(int total) { figures_.total = total; }
  /// Slot `slot`'s running trial has reached `sim_s` sim seconds.
  void running(int slot, double sim_s);
  /// Slot `slot`'s trial ended with `r`; prints its failure, if any, to stderr.
  void finished(int slot, const TrialResult& r);
  /// The figures now (finished and running trials' sim seconds summed).
  ProgressFigures figures() const;

 private:
  mutable std::mutex mutex_;
  ProgressFigures figures_;            // sim_s: of finished trials
  std::map<int, double> running_sim_;  // slot -> sim seconds of its running trial
};

/// A study of the thesis's chapter-5 experiment: chooses the worlds, runs the
/// planned trials in parallel slots (each on its own DDS domain), writes one
/// CSV per trial, the tables, plots and report, and prints a summary.
class StudyRunner {
 public:
  /// Loads the study and the operator profile (throws now rather than in the first trial).
  explicit StudyRunner(const StudyOptions& options);

  /// Runs (or, report-only, re-reads) the study and writes its report; the exit
  /// code: 0 when every trial ran, 3 when any failed. Throws when interrupted.
  int run();

 private:
  std::vector<TrialResult> read_results() const;
  std::vector<TrialResult> run_trials();
  std::map<double, std::vector<std::string>> prepare_worlds(const Profile& base) const;
  void make_trials_kit(const std::vector<TrialSpec>& plan);
  void run_slot(int slot, const std::vector<TrialSpec>& plan, TrialQueue& queue, std::vector<TrialResult>& results,
                StudyProgress& progress);
  void show_progress(const StudyProgress& progress) const;
  int write_report(const std::vector<TrialResult>& results, double wall_s) const;

  StudyOptions options_;
  TrialSettings settings_;
  SlotPlan slots_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace usar::trials
