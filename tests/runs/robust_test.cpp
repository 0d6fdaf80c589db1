#include <gtest/gtest.h>

#include "draftlab/core/csv.hpp"
#include "draftlab/runs/robust.hpp"

using namespace draftlab::runs;

TEST(Robust, QuartilesAreType7) {
  // R: quantile(1:9, c(.25,.75)) = 3, 7; quantile(1:4, c(.25,.75)) = 1.75, 3.25 (type 7, R's default).
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4, 5, 6, 7, 8, 9}, 0.25), 3.0);
  EXPECT_DOUBLE_EQ(interquartile_range({9, 8, 7, 6, 5, 4, 3, 2, 1}), 4.0);
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4}, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(interquartile_range({1, 2, 3, 4}), 1.5);
}

TEST(Robust, SlidingMedianRemovesASingleSpike) {
  // Window 3, shrinking at the ends: {1,100} -> 50.5, then every window holds at most one 100.
  EXPECT_EQ(sliding_median({1, 100, 1, 1, 1}, 3), std::vector<double>({50.5, 1, 1, 1, 1}));
  EXPECT_EQ(sliding_median({1, 1, 100, 1, 1}, 3), std::vector<double>({1, 1, 1, 1, 1}));
  EXPECT_THROW(sliding_median({1, 2}, 2), std::invalid_argument);
}

TEST(Robust, SteadySpanDropsTheRampsAtBothEnds) {
  // Ramp 0,2,4,6,8 up to a steady 10 (20 readings), ramp 8,6,4,2,0 down. Level (median) 10,
  // threshold 5 with a baseline of 0: the steady span starts at the first smoothed value >= 5.
  std::vector<double> v = {0, 2, 4, 6, 8};
  for (int i = 0; i < 20; ++i) v.push_back(10);
  for (double x : {8, 6, 4, 2, 0}) v.push_back(x);
  auto [first, last] = steady_span(v, 0.0, 0.5, 1);
  EXPECT_EQ(first, 3u);  // 6 is the first value >= 5
  EXPECT_EQ(last, 27u);  // 6 at index 26 is the last
}
