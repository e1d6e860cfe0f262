#include "bench/support/stats.h"

#include <algorithm>

namespace usar::bench {

namespace {

// v sorted, not empty.
double nearest_rank(const std::vector<double>& v, double p) {
  const double rank = std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1) + 0.5;
  return v[std::min(v.size() - 1, static_cast<std::size_t>(rank))];
}

}  // namespace

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return nearest_rank(v, p);
}

Summary summarize(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  return {v.size(), nearest_rank(v, 0.5), nearest_rank(v, 0.99), v.back()};
}

std::vector<double> scaled(std::vector<double> v, double factor) {
  for (double& x : v) x *= factor;
  return v;
}

double ratio(double value, double baseline) { return baseline > 0 ? value / baseline : 0.0; }

}  // namespace usar::bench
