#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/median.hpp"

using draftlab::median;

TEST(Median, ThesisRollingResistanceSampleHasMedian107) {
  // Thesis Table 5.2: seven rolling-resistance readings, median 1.07 kN.
  auto t = draftlab::csv::read_file(std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_rolling_resistance_kN.csv");
  std::vector<double> kN;
  for (std::size_t r = 0; r < t.rows.size(); ++r) kN.push_back(t.number(r, t.require_column("rolling_resistance_kN")));
  ASSERT_EQ(kN.size(), 7u);
  EXPECT_DOUBLE_EQ(median(kN), 1.07);
}

TEST(Median, OfAnEvenCountIsTheMeanOfTheMiddleTwo) {
  // By definition: sorted 1 2 3 4, middle two 2 and 3.
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(median({5}), 5.0);
  EXPECT_DOUBLE_EQ(median({2, 2, 1, 9, 2, 2}), 2.0);  // ties
  EXPECT_THROW(median({}), std::invalid_argument);
}
