#include "core/statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace yardstick {
namespace {

TEST(QuantileTest, InterpolatesBetweenTheOrderStatistics) {
  const std::vector<double> sorted = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(Quantile(sorted, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(sorted, 0.5), 2.5);    // between 2 and 3, not either
  EXPECT_NEAR(Quantile(sorted, 0.9), 3.7, 1e-12);  // at 2.7: 3 + 0.7 (a truncating index would give 3)
  EXPECT_NEAR(Quantile(sorted, 0.1), 1.3, 1e-12);
  EXPECT_DOUBLE_EQ(Quantile(sorted, 1.0), 4.0);
}

TEST(QuantileTest, OddCountMedianIsTheMiddleValue) {
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4, 5}, 0.5), 3.0);
  EXPECT_NEAR(Quantile({1, 2, 3, 4, 5}, 0.9), 4.6, 1e-12);
}

TEST(QuantileTest, EdgeCases) {
  EXPECT_EQ(Quantile({}, 0.5), 0.0);
  EXPECT_EQ(Quantile({7.5}, 0.0), 7.5);
  EXPECT_EQ(Quantile({7.5}, 0.9), 7.5);
  // Outside [0, 1]: the nearer end, never past the array.
  EXPECT_EQ(Quantile({1, 2, 3}, -0.5), 1.0);
  EXPECT_EQ(Quantile({1, 2, 3}, 1.5), 3.0);
}

// The order of the operations is part of the contract: ablation.csv's medians and p90s are
// printed from it and must not move by a bit.
TEST(QuantileTest, SameOperationsAsTheTables) {
  const std::vector<double> sorted = {0.013, 0.0171, 0.02093, 0.1, 0.31};
  for (const double q : {0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.95}) {
    const double at = q * (sorted.size() - 1);
    const size_t lo = static_cast<size_t>(at);
    const size_t hi = std::min(lo + 1, sorted.size() - 1);
    EXPECT_EQ(Quantile(sorted, q), sorted[lo] + (sorted[hi] - sorted[lo]) * (at - lo)) << q;
  }
}

}  // namespace
}  // namespace yardstick
