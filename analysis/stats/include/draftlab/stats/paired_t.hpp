#pragma once
// Paired-samples t-test (SPSS T-TEST PAIRS, thesis Table 5.13): differences a - b.
#include <cstddef>
#include <vector>

namespace draftlab::stats {

struct PairedT {
  std::size_t n = 0;
  double mean = 0.0;  // mean of a - b
  double sd = 0.0;
  double se = 0.0;
  double ci_lower = 0.0;  // confidence interval of the mean difference
  double ci_upper = 0.0;
  double confidence = 0.95;
  double t = 0.0;
  int df = 0;
  double p = 0.0;  // two-tailed
};

// Throws InputError (no location) for unequal lengths, fewer than 2 pairs, non-finite
// values, or differences that are all equal (t undefined).
PairedT paired_t(const std::vector<double>& a, const std::vector<double>& b, double confidence = 0.95);

}  // namespace draftlab::stats
