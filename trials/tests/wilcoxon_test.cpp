#include "trials/core/wilcoxon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace usar::trials {
namespace {

TEST(SignedRank, MatchesThePublishedExample) {
  // Hollander & Wolfe (1973), p. 29 (the example of scipy.stats.wilcoxon):
  // depression scores before and after treatment; one-sided W+ = 40, p = 10/512.
  const std::vector<double> x{1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> y{0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  const SignedRankResult r = signed_rank_greater(x, y);
  EXPECT_EQ(r.n, 9);
  EXPECT_DOUBLE_EQ(r.w_plus, 40.0);
  EXPECT_DOUBLE_EQ(r.w_minus, 5.0);
  EXPECT_NEAR(r.p_greater, 10.0 / 512.0, 1e-12);
  EXPECT_NEAR(r.rank_biserial, 35.0 / 45.0, 1e-12);
  // The other direction: P(W+ >= 5) = 1 - P(W+ <= 4) = 1 - 7/512 ({}, {1}, {2}, {3}, {4}, {1,2}, {1,3}).
  EXPECT_NEAR(signed_rank_greater(y, x).p_greater, 1.0 - 7.0 / 512.0, 1e-12);
}

TEST(SignedRank, FiveWorldsAllOneWayIsTheSmallestP) {
  const SignedRankResult r = signed_rank_greater({2, 3, 4, 5, 6}, {1, 1, 1, 1, 1});
  EXPECT_NEAR(r.p_greater, 1.0 / 32, 1e-12);
  EXPECT_DOUBLE_EQ(r.rank_biserial, 1.0);
  EXPECT_DOUBLE_EQ(r.median_difference, 3.0);
  // Four of five one way is not enough at 5 %: P(W+ >= 14) = P(W- <= 1) = 2/32 when the one against has rank 1.
  const SignedRankResult four = signed_rank_greater({2, 3, 4, 5, 0.5}, {0, 0, 0, 0, 1});
  EXPECT_NEAR(four.p_greater, 2.0 / 32, 1e-12);
  EXPECT_GT(four.p_greater, 0.05);
}

TEST(SignedRank, TiesShareTheirAverageRankAndZerosAreDropped) {
  // d = 2, 2, -1, 0: the zero is dropped; ranks 1 (for |-1|), 2.5, 2.5; W+ = 5.
  // Sign assignments of doubled ranks {2, 5, 5}: positive sums 0 2 5 5 7 7 10 12; P(>= 10) = 2/8.
  const SignedRankResult r = signed_rank_greater({3, 3, 0, 1}, {1, 1, 1, 1});
  EXPECT_EQ(r.pairs, 4);
  EXPECT_EQ(r.n, 3);
  EXPECT_DOUBLE_EQ(r.w_plus, 5.0);
  EXPECT_DOUBLE_EQ(r.w_minus, 1.0);
  EXPECT_NEAR(r.p_greater, 0.25, 1e-12);
}

TEST(SignedRank, NoDifferenceShowsNothing) {
  const SignedRankResult r = signed_rank_greater({1, 2, 3}, {1, 2, 3});
  EXPECT_EQ(r.n, 0);
  EXPECT_DOUBLE_EQ(r.p_greater, 1.0);
  EXPECT_DOUBLE_EQ(r.rank_biserial, 0.0);
  EXPECT_DOUBLE_EQ(signed_rank_greater({}, {}).p_greater, 1.0);
}

TEST(SignedRank, LargeSamplesStayProbabilities) {
  std::vector<double> a, b;
  for (int i = 0; i < 300; ++i) {
    a.push_back(i % 3 == 0 ? 0.0 : 1.0 + i);
    b.push_back(0.5);
  }
  const SignedRankResult r = signed_rank_greater(a, b);
  EXPECT_GE(r.p_greater, 0.0);
  EXPECT_LT(r.p_greater, 1e-6);
  EXPECT_DOUBLE_EQ(signed_rank_greater(b, a).p_greater > 0.99, true);
}

TEST(SignedRank, RefusesUnpairedOrNonFiniteInput) {
  EXPECT_THROW(signed_rank_greater({1, 2}, {1}), std::invalid_argument);
  EXPECT_THROW(signed_rank_greater({1, std::nan("")}, {1, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace usar::trials
