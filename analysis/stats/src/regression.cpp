#include "draftlab/stats/regression.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <set>

#include "summary.hpp"

namespace draftlab::stats {

namespace {

double two_sided_t_p(double t, int df) {
  if (std::isinf(t)) return 0.0;
  const boost::math::students_t_distribution<double> dist(df);
  return 2.0 * boost::math::cdf(boost::math::complement(dist, std::abs(t)));
}

}  // namespace

LinearRegression linear_regression(const std::vector<double>& x, const std::vector<double>& y) {
  require_same_length(x, y, "linear regression");
  if (x.size() < 3) throw InputError({}, "linear regression needs at least 3 points");
  const auto mx = mean_sd(x);
  const auto my = mean_sd(y);
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx.mean) * (x[i] - mx.mean);
    sxy += (x[i] - mx.mean) * (y[i] - my.mean);
    syy += (y[i] - my.mean) * (y[i] - my.mean);
  }
  if (!(sxx > 0.0)) throw InputError({}, "linear regression: x is constant, the slope is undefined");
  LinearRegression r;
  r.n = x.size();
  r.df_residual = static_cast<int>(r.n) - 2;
  r.x_mean = mx.mean;
  r.sxx = sxx;
  r.slope = sxy / sxx;
  r.intercept = my.mean - r.slope * mx.mean;
  double sse = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = y[i] - (r.intercept + r.slope * x[i]);
    sse += e * e;
  }
  const double n = static_cast<double>(r.n);
  r.sigma = std::sqrt(sse / r.df_residual);
  r.ss_residual = sse;
  r.ss_regression = r.slope * sxy;  // = sxy^2 / sxx
  r.se_slope = r.sigma / std::sqrt(sxx);
  r.se_intercept = r.sigma * std::sqrt(1.0 / n + mx.mean * mx.mean / sxx);
  const double inf = std::numeric_limits<double>::infinity();
  r.t_slope = r.se_slope > 0.0 ? r.slope / r.se_slope : (r.slope == 0.0 ? 0.0 : std::copysign(inf, r.slope));
  r.t_intercept = r.se_intercept > 0.0 ? r.intercept / r.se_intercept
                                       : (r.intercept == 0.0 ? 0.0 : std::copysign(inf, r.intercept));
  r.p_slope = two_sided_t_p(r.t_slope, r.df_residual);
  r.p_intercept = two_sided_t_p(r.t_intercept, r.df_residual);
  r.r2 = syy > 0.0 ? 1.0 - sse / syy : 0.0;
  r.r = syy > 0.0 ? sxy / std::sqrt(sxx * syy) : 0.0;
  r.r2_adj = 1.0 - (1.0 - r.r2) * (n - 1.0) / r.df_residual;
  r.f = r.t_slope * r.t_slope;
  r.p = r.p_slope;
  return r;
}

std::vector<BandPoint> bands(const LinearRegression& fit, const std::vector<double>& at_x,
                             double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0))
    throw InputError({}, "regression bands: confidence must be in (0, 1)");
  const boost::math::students_t_distribution<double> dist(fit.df_residual);
  const double q = boost::math::quantile(boost::math::complement(dist, (1.0 - confidence) / 2.0));
  const double n = static_cast<double>(fit.n);
  std::vector<BandPoint> out;
  out.reserve(at_x.size());
  for (double x : at_x) {
    BandPoint b;
    b.x = x;
    b.fit = fit.intercept + fit.slope * x;
    const double lever = 1.0 / n + (x - fit.x_mean) * (x - fit.x_mean) / fit.sxx;
    b.se_fit = fit.sigma * std::sqrt(lever);
    const double se_new = fit.sigma * std::sqrt(1.0 + lever);
    b.confidence_lower = b.fit - q * b.se_fit;
    b.confidence_upper = b.fit + q * b.se_fit;
    b.prediction_lower = b.fit - q * se_new;
    b.prediction_upper = b.fit + q * se_new;
    out.push_back(b);
  }
  return out;
}

double PolynomialFit::operator()(double x) const {
  double y = 0.0;
  for (auto it = coefficients.rbegin(); it != coefficients.rend(); ++it) y = y * x + *it;
  return y;
}

PolynomialFit polynomial_fit(const std::vector<double>& x, const std::vector<double>& y, int degree) {
  require_same_length(x, y, "polynomial fit");
  if (degree < 1) throw InputError({}, "polynomial fit: degree must be at least 1");
  mean_sd(x);  // finiteness
  const auto my = mean_sd(y);
  const std::set<double> distinct(x.begin(), x.end());
  if (distinct.size() < static_cast<std::size_t>(degree) + 1)
    throw InputError({}, "polynomial fit of degree " + std::to_string(degree) + " needs at least " +
                             std::to_string(degree + 1) + " distinct x, got " +
                             std::to_string(distinct.size()));
  // Powers of x are badly scaled (rake 75 deg cubed is 4e5); scaling x to [-1, 1] around its
  // centre keeps the QR well conditioned, and the coefficients are mapped back exactly.
  const double lo = *distinct.begin(), hi = *distinct.rbegin();
  const double centre = (lo + hi) / 2.0, half = (hi - lo) / 2.0;
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd V(n, degree + 1);
  Eigen::VectorXd Y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double u = (x[static_cast<std::size_t>(i)] - centre) / half;
    double p = 1.0;
    for (int k = 0; k <= degree; ++k, p *= u) V(i, k) = p;
    Y(i) = y[static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd c = V.colPivHouseholderQr().solve(Y);
  // y = sum c_k ((x - centre)/half)^k: expand each power binomially into powers of x.
  std::vector<double> a(static_cast<std::size_t>(degree) + 1, 0.0);
  for (int k = 0; k <= degree; ++k) {
    const double ck = c(k) / std::pow(half, k);
    double binom = 1.0;  // C(k, j)
    for (int j = 0; j <= k; ++j) {
      a[static_cast<std::size_t>(j)] += ck * binom * std::pow(-centre, k - j);
      binom = binom * (k - j) / (j + 1);
    }
  }
  PolynomialFit f;
  f.degree = degree;
  f.n = x.size();
  f.coefficients = a;
  const Eigen::VectorXd resid = Y - V * c;
  f.ss_residual = resid.squaredNorm();
  double sst = 0.0;
  for (double v : y) sst += (v - my.mean) * (v - my.mean);
  f.r2 = sst > 0.0 ? 1.0 - f.ss_residual / sst : 1.0;
  const long df = static_cast<long>(x.size()) - degree - 1;
  if (df > 0) {
    f.r2_adj = 1.0 - (1.0 - f.r2) * (static_cast<double>(x.size()) - 1.0) / static_cast<double>(df);
    f.sigma = std::sqrt(f.ss_residual / static_cast<double>(df));
  }
  return f;
}

}  // namespace draftlab::stats
