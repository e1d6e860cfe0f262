#include "trials/core/wilcoxon.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "trials/core/sample_stats.h"

namespace usar::trials {

SignedRankResult signed_rank_greater(const std::vector<double>& a, const std::vector<double>& b, double zero) {
  if (a.size() != b.size())
    throw std::invalid_argument("signed-rank test: " + std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                                " values are not pairs");
  SignedRankResult r;
  r.pairs = static_cast<int>(a.size());
  std::vector<double> all, d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double x = a[i] - b[i];
    if (!std::isfinite(x)) throw std::invalid_argument("signed-rank test: a difference is not finite");
    all.push_back(x);
    if (std::fabs(x) >= zero) d.push_back(x);
  }
  r.median_difference = median(all);
  r.n = static_cast<int>(d.size());
  if (d.empty()) return r;

  // Average ranks of |d|, doubled so that they are integers (a tie of k values
  // starting at rank s has average rank s + (k-1)/2).
  std::vector<std::size_t> order(d.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return std::fabs(d[i]) < std::fabs(d[j]); });
  std::vector<int> rank2(d.size());
  for (std::size_t s = 0; s < order.size();) {
    std::size_t e = s;
    while (e + 1 < order.size() && std::fabs(std::fabs(d[order[e + 1]]) - std::fabs(d[order[s]])) < zero) ++e;
    const int r2 = static_cast<int>(s + 1 + e + 1);  // 2 * average of ranks s+1 .. e+1
    for (std::size_t k = s; k <= e; ++k) rank2[order[k]] = r2;
    s = e + 1;
  }
  int w_plus2 = 0, total2 = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    total2 += rank2[i];
    if (d[i] > 0) w_plus2 += rank2[i];
  }
  r.w_plus = w_plus2 / 2.0;
  r.w_minus = (total2 - w_plus2) / 2.0;
  r.rank_biserial = (r.w_plus - r.w_minus) / (r.w_plus + r.w_minus);

  // ways[s]: how many sign assignments give a doubled positive-rank sum of s;
  // as probabilities (each count / 2^n) so that large n does not overflow.
  std::vector<double> ways(static_cast<std::size_t>(total2) + 1, 0.0);
  ways[0] = 1.0;
  int reach = 0;
  for (int r2 : rank2) {
    for (int s = reach; s >= 0; --s)
      if (ways[s] != 0.0) ways[s + r2] += ways[s];
    reach += r2;
    for (double& w : ways) w *= 0.5;
  }
  double p = 0.0;
  for (int s = w_plus2; s <= total2; ++s) p += ways[s];
  r.p_greater = std::min(1.0, p);
  return r;
}

}  // namespace usar::trials
