#include "draftlab/scenario/steady_state.hpp"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace draftlab::scenario {
namespace {

std::vector<double> batch_means(std::span<const double> x, std::size_t batch) {
  std::vector<double> out;
  for (std::size_t i = 0; i + batch <= x.size(); i += batch)
    out.push_back(std::accumulate(x.begin() + i, x.begin() + i + batch, 0.0) / static_cast<double>(batch));
  return out;
}

double mean_of(std::span<const double> x) {
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

double variance_of(std::span<const double> x, double m) {
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size() - 1);
}

}  // namespace

namespace {

// Integrated autocorrelation time and variance of the residuals about the least-squares line.
struct Detrended {
  double tau = 0.5;
  double variance = 0;
};

Detrended detrended_correlation(std::span<const double> values) {
  const std::size_t n = values.size();
  if (n < 4) return {};
  // Residuals from the least-squares line: a trend is what the drift test looks for, so it must
  // not be counted as correlation (a ramp would otherwise look like slow noise).
  const double tm = (static_cast<double>(n) - 1) / 2, ym = mean_of(values);
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dt = static_cast<double>(i) - tm;
    sxy += dt * (values[i] - ym);
    sxx += dt * dt;
  }
  const double slope = sxy / sxx;
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = values[i] - ym - slope * (static_cast<double>(i) - tm);
  auto autocovariance = [&](std::size_t k) {
    double c = 0;
    for (std::size_t i = 0; i + k < n; ++i) c += r[i] * r[i + k];
    return c / static_cast<double>(n);
  };
  const double c0 = autocovariance(0);
  if (!(c0 > 0)) return {};
  // Sokal's automatic window: the smallest M with M >= 5 tau(M).
  double tau = 0.5;
  for (std::size_t m = 1; m < n / 2; ++m) {
    tau += autocovariance(m) / c0;
    if (static_cast<double>(m) >= 5 * tau) break;
  }
  return {std::max(0.5, tau), c0 * static_cast<double>(n) / static_cast<double>(n - 2)};
}

}  // namespace

double integrated_autocorrelation_time(std::span<const double> values) { return detrended_correlation(values).tau; }

std::size_t mser_truncation(std::span<const double> values, std::size_t batch) {
  if (batch == 0) throw std::invalid_argument("MSER batch must be positive");
  const std::vector<double> z = batch_means(values, batch);
  const std::size_t k = z.size();
  if (k < 4) return 0;
  // Suffix sums let each candidate d be scored in O(1). MSER only looks at the first half:
  // beyond it the statistic rewards discarding data it should keep (White 1997).
  std::vector<double> s1(k + 1, 0.0), s2(k + 1, 0.0);
  for (std::size_t i = k; i-- > 0;) {
    s1[i] = s1[i + 1] + z[i];
    s2[i] = s2[i + 1] + z[i] * z[i];
  }
  std::size_t best = 0;
  double best_score = std::numeric_limits<double>::infinity();
  for (std::size_t d = 0; d <= k / 2; ++d) {
    const double n = static_cast<double>(k - d);
    const double ss = s2[d] - s1[d] * s1[d] / n;
    const double score = ss / (n * n);
    if (score < best_score) {
      best_score = score;
      best = d;
    }
  }
  return best * batch;
}

MeanInterval batch_means_interval(std::span<const double> values, std::size_t batches, double confidence) {
  if (values.size() < 2 * batches || batches < 2)
    throw std::invalid_argument("too few samples for a batch-means interval");
  const std::size_t per = values.size() / batches;
  const std::vector<double> z = batch_means(values.subspan(values.size() - per * batches), per);
  MeanInterval out;
  out.mean = mean_of(z);
  out.std_error = std::sqrt(variance_of(z, out.mean) / static_cast<double>(z.size()));
  const boost::math::students_t t(static_cast<double>(z.size() - 1));
  const double q = boost::math::quantile(t, 0.5 + confidence / 2);
  out.low = out.mean - q * out.std_error;
  out.high = out.mean + q * out.std_error;
  return out;
}

SteadyStateResult find_steady_window(std::span<const double> times_s, std::span<const double> values,
                                     const SteadyStateOptions& o) {
  if (times_s.size() != values.size()) throw std::invalid_argument("times and values differ in length");
  SteadyStateResult r;
  const std::size_t n = values.size();
  const std::size_t min_len = std::max<std::size_t>(
      {2 * o.ci_batches, 3 * o.batch, static_cast<std::size_t>(std::ceil(o.min_window_fraction * n))});
  if (n < min_len || n < 8) {
    r.reason = "series too short (" + std::to_string(n) + " samples) for a steady-state window";
    return r;
  }
  // Each transient hides the other from MSER (an untrimmed exit inflates the variance the start
  // is scored on), so the two ends are trimmed in turn until neither moves.
  std::size_t begin = 0, end = n;
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<double> reversed(values.begin() + static_cast<std::ptrdiff_t>(begin), values.end());
    std::reverse(reversed.begin(), reversed.end());
    const std::size_t new_end = n - mser_truncation(reversed, o.batch);
    const std::size_t new_begin = mser_truncation(values.first(new_end), o.batch);
    const bool stable = new_end == end && new_begin == begin;
    begin = new_begin;
    end = new_end;
    if (stable || end <= begin) break;
  }
  if (end <= begin || end - begin < min_len) {
    r.reason = "no steady plateau: the transients leave " + std::to_string(end > begin ? end - begin : 0) +
               " of " + std::to_string(n) + " samples";
    return r;
  }
  const std::span<const double> w = values.subspan(begin, end - begin);
  // Drift test: a window whose level still moves is a trend, not a steady state.
  const std::size_t third = w.size() / 3;
  const std::size_t cb = std::max<std::size_t>(2, std::min(o.ci_batches / 2, third / 2));
  const MeanInterval first = batch_means_interval(w.first(third), cb, o.confidence);
  const MeanInterval last = batch_means_interval(w.last(third), cb, o.confidence);
  // Batches of a third are short against a slow granular fluctuation (a heap ahead of a tine
  // avalanching), which makes their standard errors too small; the error from the window's
  // integrated autocorrelation time, var x 2 tau / n (Sokal 1997), allows for it. The larger wins.
  const Detrended d = detrended_correlation(w);
  const double se_tau = std::sqrt(d.variance * 2 * d.tau / static_cast<double>(third));
  const double se = std::max(std::hypot(first.std_error, last.std_error), std::sqrt(2.0) * se_tau);
  const double diff = std::abs(last.mean - first.mean);
  const double level = std::abs(mean_of(w));
  if (diff > o.drift_sigmas * se && diff > o.drift_fraction * level) {
    r.reason = "no steady plateau: the level drifts from " + std::to_string(first.mean) + " to " +
               std::to_string(last.mean) + " across the window";
    return r;
  }
  const MeanInterval m = batch_means_interval(w, o.ci_batches, o.confidence);
  SteadyWindow sw;
  sw.begin = begin;
  sw.end = end;
  sw.t_begin_s = times_s[begin];
  sw.t_end_s = times_s[end - 1];
  sw.mean = mean_of(w);
  sw.std_error = m.std_error;
  sw.ci_low = sw.mean - (m.mean - m.low);
  sw.ci_high = sw.mean + (m.high - m.mean);
  r.window = sw;
  return r;
}

}  // namespace draftlab::scenario
