#pragma once

#include <vector>

namespace usar::trials {

/// The Wilcoxon signed-rank test on paired differences d_i = a_i - b_i (the
/// same world run under two control systems), one-sided: the alternative is
/// that a tends to be greater than b. Exact, so it is right for the 5 paired
/// worlds of one coverage level as well as for all 20.
///
/// Zero differences are dropped (Wilcoxon's convention), tied |d| share their
/// average rank, and the p-value is the exact probability, over the 2^n
/// equally likely sign assignments of those ranks, of a positive-rank sum W+
/// at least as large as the one observed (computed by counting subsets of the
/// doubled ranks, which are integers; n up to a few hundred). With n pairs the
/// smallest possible one-sided p is 2^-n: 5 worlds can show p = 0.031 only if
/// every world points the same way.
///
/// Effect size: the matched-pairs rank-biserial correlation
/// r = (W+ - W-) / (W+ + W-), in [-1, 1] (1: every pair favours a), and the
/// median of the differences (Hodges-Lehmann would be an alternative; the
/// median is easier to read beside the means).
struct SignedRankResult {
  int n = 0;                  ///< pairs with a non-zero difference
  int pairs = 0;              ///< pairs given
  double w_plus = 0.0;        ///< sum of the ranks of positive differences
  double w_minus = 0.0;
  double p_greater = 1.0;     ///< one-sided exact p for "a > b"; 1 when n == 0
  double rank_biserial = 0.0; ///< effect size in [-1, 1]; 0 when n == 0
  double median_difference = 0.0;
};

/// `a` and `b` are paired element by element (same size, else std::invalid_argument).
/// Differences smaller than `zero` in magnitude count as zero.
SignedRankResult signed_rank_greater(const std::vector<double>& a, const std::vector<double>& b, double zero = 1e-9);

}  // namespace usar::trials
