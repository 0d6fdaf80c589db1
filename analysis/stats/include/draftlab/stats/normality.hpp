#pragma once
// One-sample Kolmogorov-Smirnov test against a normal distribution whose mean and sd are
// estimated from the sample, as SPSS NPAR TESTS /K-S(NORMAL) computes it (thesis Tables
// 5.3, 5.11): no Lilliefors correction, asymptotic p from the Kolmogorov distribution.
#include <cstddef>
#include <string>
#include <vector>

#include "draftlab/stats/dataset.hpp"

namespace draftlab::stats {

struct KsResult {
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;          // n-1 denominator
  double d_absolute = 0.0;  // max(d_positive, -d_negative)
  double d_positive = 0.0;  // max(i/n - F(x_(i)))
  double d_negative = 0.0;  // -max(F(x_(i)) - (i-1)/n): negative, as SPSS prints it
  double z = 0.0;           // sqrt(n) * d_absolute
  double p = 0.0;           // P(K > z), K the Kolmogorov limiting distribution
};

// Throws InputError (no location) when there are fewer than 2 values, a value is not
// finite, or all values are equal (no normal to compare with).
KsResult ks_normal(const std::vector<double>& values);

// P(K > z) for the Kolmogorov limiting distribution K: the theta-function series
// sqrt(2 pi)/z sum exp(-(2k-1)^2 pi^2 / (8 z^2)) for z < 1, the alternating series
// 2 sum (-1)^(k-1) exp(-2 k^2 z^2) otherwise; both summed to double precision.
double kolmogorov_survival(double z);

struct GroupKs {
  std::string variable;  // e.g. "measured_kN_per_cm"
  std::string group;     // "block=1", ..., and "all"
  KsResult ks;
};

// K-S of a variable in each level of a factor (levels without rows are skipped), then over
// all rows. An empty factor name gives only the "all" row.
std::vector<GroupKs> ks_normal_by(const Dataset& data, const std::string& variable,
                                  const std::string& factor);

}  // namespace draftlab::stats
