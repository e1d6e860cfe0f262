#pragma once

#include <cstddef>
#include <vector>

/// The statistics every bench prints: nearest-rank percentiles, a run's summary, and the ratio
/// of a figure to a baseline measured in the same run.
namespace usar::bench {

/// The `p` quantile (0..1) of `v` by the nearest rank (index round(p * (n - 1)) of the sorted
/// samples); 0 for no samples. p = 1 is the largest sample.
double percentile(std::vector<double> v, double p);

/// n, p50, p99 and max of one series of samples, in the samples' unit.
struct Summary {
  std::size_t n = 0;
  double p50 = 0, p99 = 0, max = 0;
};

/// The summary of `v` (all zero for no samples), each percentile as percentile() gives it.
Summary summarize(std::vector<double> v);

/// `v` with every sample multiplied by `factor` (e.g. 1e-3 for us -> ms).
std::vector<double> scaled(std::vector<double> v, double factor);

/// value / baseline, both measured in the same run (so the machine's load is in both); 0 if the
/// baseline is not positive (nothing to compare with).
double ratio(double value, double baseline);

}  // namespace usar::bench
