#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "trials/core/metrics.h"
#include "trials/core/operator_stats.h"

namespace usar::trials {

enum class ControlSystem { kAutonomous, kTeleoperated, kBlending };
const char* name(ControlSystem s);

/// A study (trials/config/*.yaml): which worlds, which control systems, how
/// long, how many in parallel. The thesis's chapter-5 experiment is
/// trials/config/thesis.yaml; the quick CI subset, the fleet-size sweep and the
/// robustness runs are other files of the same shape.
struct StudyConfig {
  std::string name = "thesis";
  std::string description;
  std::vector<double> coverage_levels{0.05, 0.10, 0.15, 0.20};
  int worlds_per_level = 5;        ///< chosen per level (thesis 5.3.3: 5 of 20)
  int candidates_per_level = 20;   ///< generated per level to choose from
  int first_seed = 1;              ///< generator seeds first_seed .. first_seed + candidates - 1
  int selection_band = 2;
  std::vector<ControlSystem> control_systems{ControlSystem::kAutonomous, ControlSystem::kTeleoperated,
                                             ControlSystem::kBlending};
  std::vector<int> robots{3};      ///< fleet sizes (the sweep lists several)
  int real_victims = 10;
  int negative_victims = 5;
  /// The fleet sweep: the arena's area, its victims and voids grow in proportion to the fleet
  /// (from those of the first fleet size), so every robot has as much to search at every size.
  bool arena_scales_with_robots = false;
  std::vector<std::uint32_t> run_seeds{1};   ///< sensor-noise / operator seeds per world (robustness: several)
  std::vector<double> laser_noise_sd_m{0.0}; ///< laser range noise levels (robustness: several)
  double duration_s = 1800.0;      ///< sim seconds per trial (thesis: 30 min)
  double sample_period_s = 60.0;
  double halt_coverage_low = 0.85; ///< halting coverage on the 5 % worlds
  double halt_coverage = 0.80;     ///< halting coverage on the others
  int parallel = 2;                ///< trials at once
  double trial_timeout_s = 900.0;  ///< wall seconds before a trial is declared failed
  std::string operator_file;       ///< the simulated operator's profile (relative to the study file)
  std::string profile = "lockstep";///< the system profile every trial starts from

  double halting_coverage(double level) const { return level <= 0.05 + 1e-9 ? halt_coverage_low : halt_coverage; }
};

/// One trial of a study.
struct TrialSpec {
  std::string id;          ///< e.g. "c10_w3_blending_r3_s1_n0"
  double level = 0.0;      ///< obstacle coverage of the world
  std::string world;       ///< world name
  std::string world_file;  ///< YAML written by the runner
  ControlSystem system = ControlSystem::kBlending;
  int robots = 3;
  std::uint32_t seed = 1;
  double laser_noise_sd_m = 0.0;
};

/// What one trial produced: its samples every sample period, and why it ended.
struct TrialResult {
  TrialSpec spec;
  std::vector<TrialSample> samples;  ///< t = 0, period, 2 period, ... up to the halt
  bool halted_on_coverage = false;
  bool failed = false;
  std::string failure;               ///< why, when failed
  double wall_s = 0.0;
  double sim_s = 0.0;
  std::uint64_t lockstep_timeouts = 0;
  std::uint64_t operator_commands = 0;
  OperatorActivity operator_activity;  ///< what the operator's commands were for (operator_stats.yaml)
  /// Ground-truth ticks the runner had to take without every robot's sample
  /// (lockstep::WholeTicks); 0 in a sound run: a row taken from such a tick may differ between runs.
  std::uint64_t truth_ticks_incomplete = 0;
  /// The world's free area that coverage is a fraction of (m^2; sim::CoverageTracker's free cells).
  double free_area_m2 = 0.0;
};

/// The file name of world `world` with a fleet of `robots`: "<world>_r<robots>.yaml".
std::string world_file_name(const std::string& world, int robots);

/// The study's trials, in the order the runner starts them (levels, worlds,
/// then control systems, so that parallel trials mix the systems).
std::vector<TrialSpec> plan_trials(const StudyConfig& s, const std::map<double, std::vector<std::string>>& worlds,
                                   const std::string& world_dir);

/// The order in which the runner starts the planned trials (indices into
/// `plan`): the likely longest first (most robots, then densest worlds, which
/// seldom halt early), keeping the plan's order otherwise, so that the last
/// trials, which may run alone, are short ones (longest-processing-time first).
std::vector<std::size_t> execution_order(const std::vector<TrialSpec>& plan);

/// Mean and standard deviation (sample, n-1) of one metric at each step.
struct Series {
  std::vector<double> time_s;
  std::vector<double> mean;
  std::vector<double> sd;
  std::vector<int> n;
};

enum class Metric { kCoverage, kVictims, kInteractions, kThesisInteractions, kTimeImmobile };
const char* name(Metric m);
const char* title(Metric m);
double value(const TrialSample& s, Metric m);
const std::vector<Metric>& all_metrics();

/// A trial's value at time t: the last sample at or before t; a trial that
/// halted early keeps its final values (as the thesis's tables do).
double value_at(const TrialResult& r, Metric m, double t);

/// Aggregates the trials of one group (e.g. one coverage level and one control
/// system) at every sample step up to `duration_s`.
Series aggregate(const std::vector<const TrialResult*>& trials, Metric m, double duration_s, double period_s);


}  // namespace usar::trials
