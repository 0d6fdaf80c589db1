// Paired t, linear regression with bands, polynomial fits and the JSON/text renderers, on
// data whose results are known in closed form.
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>

#include "draftlab/core/error.hpp"
#include "draftlab/stats/stats.hpp"

using namespace draftlab;
using namespace draftlab::stats;

namespace {
const double kPi = std::acos(-1.0);
// Student t with 3 df: F(t) = 1/2 + (t / (sqrt 3 (1 + t^2/3)) + atan(t / sqrt 3)) / pi.
double t3_upper(double t) {
  return 0.5 - (t / (std::sqrt(3.0) * (1 + t * t / 3)) + std::atan(t / std::sqrt(3.0))) / kPi;
}
// 2 df: F(t) = 1/2 + t / (2 sqrt(2 + t^2)); quantile t_p = (2p - 1) / sqrt(2 p (1 - p)).
double t2_upper(double t) { return 0.5 - t / (2 * std::sqrt(2 + t * t)); }
double t2_quantile(double p) { return (2 * p - 1) / std::sqrt(2 * p * (1 - p)); }

QJsonObject parse(const std::string& s) {
  return QJsonDocument::fromJson(QByteArray(s.data(), static_cast<qsizetype>(s.size()))).object();
}
}  // namespace

TEST(PairedT, ThreePairsInClosedForm) {
  // d = a - b = {1, 2, 6}: mean 3, sd sqrt(7), se sqrt(7/3), df 2.
  const auto t = paired_t({2, 4, 10}, {1, 2, 4});
  EXPECT_DOUBLE_EQ(t.mean, 3.0);
  EXPECT_NEAR(t.sd, std::sqrt(7.0), 1e-15);
  EXPECT_NEAR(t.se, std::sqrt(7.0 / 3.0), 1e-15);
  EXPECT_EQ(t.df, 2);
  const double tv = 3.0 / std::sqrt(7.0 / 3.0);
  EXPECT_NEAR(t.t, tv, 1e-14);
  EXPECT_NEAR(t.p, 2 * t2_upper(tv), 1e-14);
  const double q = t2_quantile(0.975);
  EXPECT_NEAR(t.ci_lower, 3 - q * std::sqrt(7.0 / 3.0), 1e-12);
  EXPECT_NEAR(t.ci_upper, 3 + q * std::sqrt(7.0 / 3.0), 1e-12);
  const auto t90 = paired_t({2, 4, 10}, {1, 2, 4}, 0.90);
  EXPECT_NEAR(t90.ci_upper, 3 + t2_quantile(0.95) * std::sqrt(7.0 / 3.0), 1e-12);
}

TEST(PairedT, BadSamplesAreErrors) {
  EXPECT_THROW(paired_t({1, 2}, {1}), InputError);
  EXPECT_THROW(paired_t({1}, {1}), InputError);
  EXPECT_THROW(paired_t({2, 3, 4}, {1, 2, 3}), InputError);  // every difference 1: sd 0
}

TEST(LinearRegression, FivePointTextbookExample) {
  // x = 1..5, y = 2,4,5,4,5: slope .6, intercept 2.2, SSE 2.4 on 3 df, SST 6, R^2 .6,
  // se(slope) = sqrt(.8/10), se(intercept) = sqrt(.8 (1/5 + 9/10)), F = 3.6/.8 = 4.5.
  const auto r = linear_regression({1, 2, 3, 4, 5}, {2, 4, 5, 4, 5});
  EXPECT_NEAR(r.slope, 0.6, 1e-15);
  EXPECT_NEAR(r.intercept, 2.2, 1e-14);
  EXPECT_NEAR(r.r2, 0.6, 1e-15);
  EXPECT_NEAR(r.r2_adj, 1 - 0.4 * 4 / 3, 1e-15);
  EXPECT_NEAR(r.r, std::sqrt(0.6), 1e-15);
  EXPECT_NEAR(r.sigma, std::sqrt(0.8), 1e-15);
  EXPECT_NEAR(r.se_slope, std::sqrt(0.08), 1e-15);
  EXPECT_NEAR(r.se_intercept, std::sqrt(0.88), 1e-15);
  EXPECT_NEAR(r.f, 4.5, 1e-13);
  EXPECT_NEAR(r.ss_regression, 3.6, 1e-14);
  EXPECT_NEAR(r.ss_residual, 2.4, 1e-14);
  EXPECT_EQ(r.df_residual, 3);
  EXPECT_NEAR(r.p, 2 * t3_upper(std::sqrt(4.5)), 1e-13);
  EXPECT_NEAR(r.p_intercept, 2 * t3_upper(2.2 / std::sqrt(0.88)), 1e-13);

  // Bands at the mean of x: se_fit = sigma/sqrt(n) = .4; new observation sigma sqrt(1 + 1/n).
  // qt(.975, 3) = 3.182446305 (tables); checked through the closed form of t3.
  const auto b = bands(r, {3.0, 0.0});
  const double q = 3.182446305284263;
  EXPECT_NEAR(t3_upper(q), 0.025, 1e-12);
  EXPECT_NEAR(b[0].fit, 4.0, 1e-14);
  EXPECT_NEAR(b[0].se_fit, 0.4, 1e-15);
  EXPECT_NEAR(b[0].confidence_lower, 4 - q * 0.4, 1e-9);
  EXPECT_NEAR(b[0].prediction_upper, 4 + q * std::sqrt(0.8 * 1.2), 1e-9);
  EXPECT_NEAR(b[1].se_fit, r.se_intercept, 1e-15);  // at x = 0 the fit is the intercept
}

TEST(LinearRegression, BadInputsAreErrors) {
  EXPECT_THROW(linear_regression({1, 2}, {1, 2}), InputError);
  EXPECT_THROW(linear_regression({1, 1, 1}, {1, 2, 3}), InputError);
  EXPECT_THROW(linear_regression({1, 2, 3}, {1, 2}), InputError);
}

TEST(PolynomialFit, RecoversAnExactCubic) {
  // y = 2 - x + 0.5 x^3 sampled at the thesis rake angles and one more point.
  std::vector<double> x{30, 45, 60, 75, 90}, y;
  for (double v : x) y.push_back(2 - v + 0.5 * v * v * v);
  const auto f = polynomial_fit(x, y, 3);
  ASSERT_EQ(f.coefficients.size(), 4u);
  EXPECT_NEAR(f.coefficients[0], 2.0, 1e-7);
  EXPECT_NEAR(f.coefficients[1], -1.0, 1e-9);
  EXPECT_NEAR(f.coefficients[2], 0.0, 1e-10);
  EXPECT_NEAR(f.coefficients[3], 0.5, 1e-13);
  EXPECT_NEAR(f.r2, 1.0, 1e-15);
  EXPECT_NEAR(f(50.0), 2 - 50 + 0.5 * 125000, 1e-6);
  ASSERT_TRUE(f.sigma.has_value());  // 5 points, 4 coefficients: 1 residual df
  // With as many points as coefficients there is no residual df.
  const auto exact = polynomial_fit({1, 2, 3}, {1, 4, 9}, 2);
  EXPECT_NEAR(exact.coefficients[2], 1.0, 1e-14);
  EXPECT_FALSE(exact.r2_adj.has_value());
  EXPECT_THROW(polynomial_fit({1, 2, 2}, {1, 2, 3}, 2), InputError);  // 2 distinct x
  EXPECT_THROW(polynomial_fit({1, 2, 3}, {1, 2, 3}, 0), InputError);
}

TEST(PolynomialFit, DegreeOneIsTheLinearRegression) {
  const std::vector<double> x{1, 2, 3, 4, 5}, y{2, 4, 5, 4, 5};
  const auto f = polynomial_fit(x, y, 1);
  EXPECT_NEAR(f.coefficients[0], 2.2, 1e-14);
  EXPECT_NEAR(f.coefficients[1], 0.6, 1e-14);
  EXPECT_NEAR(f.r2, 0.6, 1e-14);
  EXPECT_NEAR(*f.sigma, std::sqrt(0.8), 1e-14);
}

TEST(Render, JsonOfSingleResultsRoundTripsAndWritesNullForMissing) {
  // Values from the closed-form cases above.
  const auto reg = parse(regression_json(linear_regression({1, 2, 3, 4, 5}, {2, 4, 5, 4, 5})));
  EXPECT_EQ(reg["slope"].toDouble(),
            linear_regression({1, 2, 3, 4, 5}, {2, 4, 5, 4, 5}).slope);  // shortest round trip
  EXPECT_EQ(reg["df2"].toInt(), 3);
  const auto poly = parse(polynomial_json(polynomial_fit({1, 2, 3}, {1, 4, 9}, 2)));
  EXPECT_TRUE(poly["r2_adj"].isNull());
  EXPECT_EQ(poly["coefficients"].toArray().size(), 3);
  Dataset d;
  d.add_variable("y", {1, 2, 4, 8})
      .add_factor("a", {"1", "1", "2", "2"})
      .add_factor("b", {"1", "2", "1", "2"});
  const auto glm = parse(glm_json(glm_type3(d, "y", {{"a"}, {"b"}, {"a", "b"}})));
  EXPECT_TRUE(glm["r2_adj"].isNull());  // saturated: no error df
  EXPECT_TRUE(glm["terms"].toArray()[0].toObject()["f"].isNull());
  EXPECT_EQ(glm["terms"].toArray()[2].toObject()["term"].toString(), "a:b");
}

TEST(Render, SpssNumberStyle) {
  // SPSS drops the leading zero and never prints a negative zero.
  EXPECT_EQ(spss_number(0.99695, 3), ".997");
  EXPECT_EQ(spss_number(-0.1251, 3), "-.125");
  EXPECT_EQ(spss_number(-0.0001, 3), ".000");
  EXPECT_EQ(spss_number(2669.51329, 3), "2669.513");
  EXPECT_EQ(spss_number(NAN, 3), "");
}

TEST(Render, TablesAreValuesWithEqualLengthRows) {
  const auto tables = regression_tables(linear_regression({1, 2, 3, 4, 5}, {2, 4, 5, 4, 5}), "y", "x");
  ASSERT_EQ(tables.size(), 3u);
  for (const auto& t : tables)
    for (const auto& row : t.rows) EXPECT_EQ(row.size(), t.columns.size()) << t.title;
  EXPECT_EQ(tables[1].rows[0][1], "3.600");  // regression SS of the textbook example
  EXPECT_EQ(tables[1].rows[1][1], "2.400");
  Dataset d;
  d.add_variable("y", {1, 2, 4, 3, 5, 9}).add_factor("g", {"a", "a", "a", "b", "b", "b"});
  auto more = ks_tables(ks_normal_by(d, "y", "g"));
  more.push_back(anova_table(glm_type3(d, "y", {{"g"}})));
  for (const auto& t : more)
    for (const auto& row : t.rows) EXPECT_EQ(row.size(), t.columns.size()) << t.title;
  EXPECT_EQ(more[0].columns, (std::vector<std::string>{"", "g=a", "g=b", "all"}));
}

TEST(Render, TextUsesSpssNumberStyle) {
  const auto t = paired_t({2, 4, 10}, {1, 2, 4});
  const auto text = paired_t_text(t, "a", "b");
  EXPECT_NE(text.find("Paired Samples Test: a - b"), std::string::npos);
  EXPECT_NE(text.find("1.964"), std::string::npos) << text;  // t = 3/sqrt(7/3)
  const auto poly = polynomial_text(polynomial_fit({1, 2, 3}, {1, 4, 9}, 2));
  EXPECT_NE(poly.find("x^2"), std::string::npos) << poly;
  EXPECT_NE(poly.find("R^2 = 1.0000"), std::string::npos) << poly;
}
