#pragma once
// Simple linear regression (thesis: measured on predicted, R^2 = .986) with confidence and
// prediction bands, and least-squares polynomials of any degree (the cubic trend lines of
// Tables 5.14, 5.15).
#include <cstddef>
#include <optional>
#include <vector>

namespace draftlab::stats {

struct LinearRegression {
  std::size_t n = 0;
  double intercept = 0.0;
  double slope = 0.0;
  double se_intercept = 0.0;
  double se_slope = 0.0;
  double t_intercept = 0.0;
  double p_intercept = 0.0;
  double t_slope = 0.0;
  double p_slope = 0.0;
  double r = 0.0;  // Pearson correlation of x and y
  double r2 = 0.0;
  double r2_adj = 0.0;
  double sigma = 0.0;  // residual standard error, df n-2
  double ss_regression = 0.0;
  double ss_residual = 0.0;
  double f = 0.0;  // regression F, df 1 and n-2
  double p = 0.0;
  int df_residual = 0;
  double x_mean = 0.0;
  double sxx = 0.0;  // sum((x - x_mean)^2), for the bands
};

// y = intercept + slope x. Throws InputError (no location) for unequal lengths, fewer than
// 3 points, non-finite values, or constant x. A perfect fit (sigma 0) gives infinite t and F.
LinearRegression linear_regression(const std::vector<double>& x, const std::vector<double>& y);

struct BandPoint {
  double x = 0.0;
  double fit = 0.0;
  double se_fit = 0.0;  // standard error of the mean response
  double confidence_lower = 0.0;
  double confidence_upper = 0.0;
  double prediction_lower = 0.0;  // for a new observation
  double prediction_upper = 0.0;
};

// Bands at the given x, as R's predict(lm, interval = "confidence" / "prediction").
std::vector<BandPoint> bands(const LinearRegression& fit, const std::vector<double>& at_x,
                             double confidence = 0.95);

struct PolynomialFit {
  int degree = 0;
  std::size_t n = 0;
  std::vector<double> coefficients;  // a0, a1, ..., a_degree: y = sum a_k x^k
  double ss_residual = 0.0;
  double r2 = 0.0;               // 1 - ss_residual / sum((y - mean)^2)
  std::optional<double> r2_adj;  // absent when n = degree + 1 (no residual df)
  std::optional<double> sigma;

  double operator()(double x) const;
};

// Least squares (QR) of y on 1, x, ..., x^degree, as lm(y ~ x + I(x^2) + ...) or an Excel
// trendline. Throws InputError (no location) when there are fewer distinct x than
// degree + 1, unequal lengths, non-finite values, or degree < 1.
PolynomialFit polynomial_fit(const std::vector<double>& x, const std::vector<double>& y, int degree);

}  // namespace draftlab::stats
