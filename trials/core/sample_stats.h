#pragma once

#include <vector>

namespace usar::trials {

/// Mean and sample standard deviation (n - 1; 0 with fewer than two values).
struct MeanSd {
  double mean = 0.0;
  double sd = 0.0;
};
MeanSd mean_sd(const std::vector<double>& xs);

/// The median (the mean of the middle two for an even count); 0 for none.
double median(std::vector<double> xs);

/// The `q`-quantile (0..1) by linear interpolation between order statistics (q = 0.5 is the
/// median); 0 for none.
double quantile(std::vector<double> xs, double q);

}  // namespace usar::trials
