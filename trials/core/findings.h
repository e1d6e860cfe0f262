#pragma once

#include <string>
#include <vector>

#include "trials/core/study.h"

namespace usar::trials {

/// A statement of the thesis (5.6-5.7) checked against the data by a paired
/// test over worlds: each world run under both control systems is one pair
/// (trials are paired by world, run seed, fleet size and laser noise), the
/// values compared are the trials' final values (at the end of the trial,
/// halted trials carrying their last values), and the claim holds only when a
/// one-sided exact Wilcoxon signed-rank test (wilcoxon.h) in the thesis's
/// direction gives p < 0.05; otherwise it is "not shown".
struct Finding {
  std::string claim;     ///< "blending covers more than autonomy"
  std::string scope;     ///< "10 % worlds" or "all worlds"
  bool holds = false;    ///< p < kFindingAlpha
  int pairs = 0;         ///< worlds run under both systems
  double p = 1.0;        ///< one-sided exact p-value of the signed-rank test
  double effect = 0.0;   ///< matched-pairs rank-biserial correlation, in the claim's direction
  double mean_better = 0.0, sd_better = 0.0, mean_worse = 0.0, sd_worse = 0.0;
  double median_difference = 0.0;  ///< in the claim's direction (positive: as the thesis says)
  std::string evidence;  ///< the numbers, in words
};

inline constexpr double kFindingAlpha = 0.05;

/// The thesis's comparative claims, per coverage level and over all worlds:
/// coverage teleoperation > blending > autonomy (and teleoperation > autonomy),
/// victims blending > teleoperation > autonomy (and blending > autonomy), time
/// immobile blending < autonomy and teleoperation < blending, operator
/// interactions (the thesis's subset) blending < teleoperation. Claims whose
/// systems are not both in the study are left out.
std::vector<Finding> thesis_findings(const std::vector<TrialResult>& results, const StudyConfig& s);

/// A property of the study's shape that the reproduction issue asks for, with
/// its measured figure: e.g. autonomous time immobile at 20 % >= 1,000 s and
/// >= 4x its 5 % value. Only computed for the levels that are in the study.
struct ShapeCheck {
  std::string check;
  bool met = false;
  std::string measured;
};
std::vector<ShapeCheck> thesis_shape_checks(const std::vector<TrialResult>& results, const StudyConfig& s);

/// A p-value as the report prints it: 3 decimals, or 2 significant digits below 0.001.
std::string p_text(double p);

/// "yes (p = 0.031)" / "not shown (p = 0.41)", for tables and the runner's summary.
std::string verdict(const Finding& f);

}  // namespace usar::trials
