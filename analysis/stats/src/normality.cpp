#include "draftlab/stats/normality.hpp"

#include <algorithm>
#include <boost/math/constants/constants.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>

#include "draftlab/core/error.hpp"
#include "summary.hpp"

namespace draftlab::stats {

double kolmogorov_survival(double z) {
  if (!(z > 0.0)) return 1.0;
  const double pi = boost::math::constants::pi<double>();
  if (z < 1.0) {
    // Theta-function form of K(z): converges fast where the alternating series does not.
    double sum = 0.0;
    for (int k = 1; k <= 100; ++k) {
      const double term = std::exp(-(2.0 * k - 1) * (2.0 * k - 1) * pi * pi / (8.0 * z * z));
      sum += term;
      if (term < 1e-300 || term < sum * 1e-17) break;
    }
    return 1.0 - std::sqrt(2.0 * pi) / z * sum;
  }
  double sum = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const double term = std::exp(-2.0 * k * k * z * z);
    sum += (k % 2 == 1) ? term : -term;
    if (term < 1e-300 || term < std::abs(sum) * 1e-17) break;
  }
  return std::clamp(2.0 * sum, 0.0, 1.0);
}

KsResult ks_normal(const std::vector<double>& values) {
  if (values.size() < 2)
    throw InputError({}, "K-S test needs at least 2 values, got " + std::to_string(values.size()));
  const auto m = mean_sd(values);
  if (!(m.sd > 0.0))
    throw InputError({}, "K-S test: all values are equal, no normal distribution to compare with");
  std::vector<double> x = values;
  std::sort(x.begin(), x.end());
  const boost::math::normal_distribution<double> normal(m.mean, m.sd);
  const double n = static_cast<double>(x.size());
  double d_plus = -1.0, d_minus = -1.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double F = boost::math::cdf(normal, x[i]);
    // On sorted data these two give the sup distance of the step ECDF, ties included.
    d_plus = std::max(d_plus, static_cast<double>(i + 1) / n - F);
    d_minus = std::max(d_minus, F - static_cast<double>(i) / n);
  }
  KsResult r;
  r.n = x.size();
  r.mean = m.mean;
  r.sd = m.sd;
  r.d_positive = d_plus;
  r.d_negative = -d_minus;
  r.d_absolute = std::max(d_plus, d_minus);
  r.z = std::sqrt(n) * r.d_absolute;
  r.p = kolmogorov_survival(r.z);
  return r;
}

std::vector<GroupKs> ks_normal_by(const Dataset& data, const std::string& variable,
                                  const std::string& factor) {
  const auto& y = data.variable(variable);
  std::vector<GroupKs> out;
  if (!factor.empty()) {
    const Factor& f = data.factor(factor);
    for (std::size_t level = 0; level < f.levels.size(); ++level) {
      std::vector<double> group;
      for (std::size_t r = 0; r < y.size(); ++r)
        if (f.codes[r] == level) group.push_back(y[r]);
      if (group.empty()) continue;
      const std::string name = f.name + "=" + f.levels[level];
      try {
        out.push_back({variable, name, ks_normal(group)});
      } catch (const InputError& e) {
        throw InputError(e.where(), std::string(e.what()) + " (group " + name + ")");
      }
    }
  }
  out.push_back({variable, "all", ks_normal(y)});
  return out;
}

}  // namespace draftlab::stats
