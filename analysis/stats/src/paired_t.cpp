#include "draftlab/stats/paired_t.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>

#include "summary.hpp"

namespace draftlab::stats {

PairedT paired_t(const std::vector<double>& a, const std::vector<double>& b, double confidence) {
  require_same_length(a, b, "paired t-test");
  if (a.size() < 2) throw InputError({}, "paired t-test needs at least 2 pairs");
  if (!(confidence > 0.0 && confidence < 1.0))
    throw InputError({}, "paired t-test: confidence must be in (0, 1)");
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  const auto m = mean_sd(d);
  if (!(m.sd > 0.0)) throw InputError({}, "paired t-test: every difference is the same, t is undefined");
  PairedT r;
  r.n = d.size();
  r.mean = m.mean;
  r.sd = m.sd;
  r.se = m.sd / std::sqrt(static_cast<double>(r.n));
  r.df = static_cast<int>(r.n) - 1;
  r.t = r.mean / r.se;
  r.confidence = confidence;
  const boost::math::students_t_distribution<double> dist(r.df);
  const double q = boost::math::quantile(boost::math::complement(dist, (1.0 - confidence) / 2.0));
  r.ci_lower = r.mean - q * r.se;
  r.ci_upper = r.mean + q * r.se;
  r.p = 2.0 * boost::math::cdf(boost::math::complement(dist, std::abs(r.t)));
  return r;
}

}  // namespace draftlab::stats
