#pragma once
// Private helpers shared by the analyses.
#include <cmath>
#include <string>
#include <vector>

#include "draftlab/core/error.hpp"

namespace draftlab::stats {

struct MeanSd {
  double mean = 0.0;
  double sd = 0.0;  // n-1 denominator
};

// Two-pass mean and sd: the data are small and the second pass keeps the sd exact for
// values far from zero.
inline MeanSd mean_sd(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) {
    if (!std::isfinite(x)) throw InputError({}, "a value is not a finite number");
    sum += x;
  }
  MeanSd r;
  r.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - r.mean) * (x - r.mean);
  r.sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  return r;
}

inline void require_same_length(const std::vector<double>& a, const std::vector<double>& b,
                                const std::string& what) {
  if (a.size() != b.size())
    throw InputError({}, what + ": the two samples have different lengths (" + std::to_string(a.size()) +
                             " and " + std::to_string(b.size()) + ")");
}

}  // namespace draftlab::stats
