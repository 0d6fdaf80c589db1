#include "draftlab/runs/robust.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace draftlab::runs {

double quantile(std::vector<double> values, double p) {
  if (values.empty()) throw std::invalid_argument("quantile of an empty sample");
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const auto hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

double interquartile_range(const std::vector<double>& values) {
  return quantile(values, 0.75) - quantile(values, 0.25);
}

std::vector<double> sliding_median(const std::vector<double>& values, int window) {
  if (window < 1 || window % 2 == 0) throw std::invalid_argument("the sliding-median window must be odd and positive");
  const auto half = static_cast<std::ptrdiff_t>(window / 2);
  const auto n = static_cast<std::ptrdiff_t>(values.size());
  std::vector<double> out(values.size());
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const auto a = std::max<std::ptrdiff_t>(0, i - half);
    const auto b = std::min<std::ptrdiff_t>(n, i + half + 1);
    out[static_cast<std::size_t>(i)] = median(std::vector<double>(values.begin() + a, values.begin() + b));
  }
  return out;
}

std::pair<std::size_t, std::size_t> steady_span(const std::vector<double>& values, double baseline, double fraction,
                                                int smoothing_window) {
  if (values.empty()) return {0, 0};
  const auto smooth = sliding_median(values, smoothing_window);
  const double level = median(values);
  const double threshold = baseline + fraction * (level - baseline);
  const bool rising = level >= baseline;
  auto steady = [&](double v) { return rising ? v >= threshold : v <= threshold; };
  std::size_t first = 0;
  while (first < smooth.size() && !steady(smooth[first])) ++first;
  std::size_t last = smooth.size();
  while (last > first && !steady(smooth[last - 1])) --last;
  return {first, last};
}

}  // namespace draftlab::runs
