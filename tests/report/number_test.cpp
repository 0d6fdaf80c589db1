// The report's number formatter: printf's %f and %g (C standard 7.21.6.1), with "n/a" for a value
// that is not finite and no minus sign on a value that rounds to zero.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "draftlab/report/number.hpp"

using namespace draftlab::report;

TEST(ReportNumber, FixedRoundsToTheDecimalsAndNeverPrintsMinusZero) {
  EXPECT_EQ(fixed(1.23456, 3), "1.235");
  EXPECT_EQ(fixed(-1.23456, 3), "-1.235");
  EXPECT_EQ(fixed(-0.0004, 3), "0.000");
  EXPECT_EQ(fixed(-0.0, 2), "0.00");
  EXPECT_EQ(fixed(95.0, 0), "95");
  EXPECT_EQ(signed_fixed(0.5, 1), "+0.5");
  EXPECT_EQ(signed_fixed(-0.5, 1), "-0.5");
  EXPECT_EQ(signed_fixed(-0.00001, 4), "+0.0000");
}

TEST(ReportNumber, SignificantIsPrintfG) {
  EXPECT_EQ(significant(2.5), "2.5");
  EXPECT_EQ(significant(1.0 / 3.0), "0.333333");
  EXPECT_EQ(significant(6.2391e-05, 3), "6.24e-05");
  EXPECT_EQ(significant(-1e-20, 3), "-1e-20");  // not zero: the exponent keeps its size
  EXPECT_EQ(signed_significant(-3.514, 3), "-3.51");
  EXPECT_EQ(signed_significant(2.0), "+2");
}

TEST(ReportNumber, ANumberThatIsNotFiniteIsNotAvailable) {
  EXPECT_EQ(fixed(std::nan(""), 3), "n/a");
  EXPECT_EQ(signed_fixed(std::numeric_limits<double>::infinity(), 1), "n/a");
  EXPECT_EQ(significant(-std::numeric_limits<double>::infinity()), "n/a");
}
