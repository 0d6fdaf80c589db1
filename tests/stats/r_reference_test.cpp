// draftlab::stats against R on datasets of draftlab's own: tests/stats/reference/datasets/*.csv
// (unbalanced: the thesis design with 7 runs missing; tied: values to one decimal; replicated:
// two runs per cell, 5 missing, columns reordered, extra columns). Every expected value is
// in tests/stats/reference/<dataset>/*.csv, written by tests/stats/reference/make_reference.R
// (R 4.2.2 + car 3.1.1: drop1 / car::Anova type 3 with contr.sum, t.test, lm, predict).
// Values agree to 1e-9 (relative above 1), p-values to 1e-7 relative.
#include <gtest/gtest.h>

#include <cmath>

#include "draftlab/stats/stats.hpp"
#include "reference_csv.hpp"

using namespace draftlab;
using namespace draftlab::stats;
using draftlab::testing::close;
using draftlab::testing::reference_path;
using draftlab::testing::ReferenceCsv;

namespace {

class RReference : public ::testing::TestWithParam<std::string> {
 protected:
  Dataset data() const {
    return read_measured_dataset(csv::read_file(reference_path("datasets/" + GetParam() + ".csv")));
  }
  ReferenceCsv ref(const std::string& file) const {
    return ReferenceCsv(reference_path(GetParam() + "/" + file));
  }
};

bool p_close(double actual, double expected) {
  return std::abs(actual - expected) <= 1e-7 * std::max(std::abs(expected), 1e-300);
}

void expect_row(const AnovaRow& row, const ReferenceCsv& ref, const std::string& source) {
  SCOPED_TRACE(source);
  EXPECT_TRUE(close(row.ss, ref.at("source", source, "ss"), 1e-9)) << row.ss;
  EXPECT_EQ(row.df, ref.at("source", source, "df"));
  const double ms = ref.at("source", source, "ms");
  EXPECT_EQ(row.ms.has_value(), !std::isnan(ms));
  if (row.ms && !std::isnan(ms)) {
    EXPECT_TRUE(close(*row.ms, ms, 1e-9));
  }
  const double f = ref.at("source", source, "f");
  ASSERT_EQ(row.f.has_value(), !std::isnan(f));
  if (!row.f) return;
  EXPECT_TRUE(close(*row.f, f, 1e-9)) << *row.f << " vs " << f;
  EXPECT_TRUE(p_close(*row.p, ref.at("source", source, "p"))) << *row.p;
  const double car_p = ref.at("source", source, "car_p");
  if (!std::isnan(car_p)) {
    EXPECT_TRUE(p_close(*row.p, car_p)) << "car::Anova";
  }
}

}  // namespace

TEST_P(RReference, KsPerBlockAndOverall) {
  const auto ref = this->ref("ks.csv");
  const Dataset d = data();
  std::vector<GroupKs> ours;
  for (const char* v : {kMeasuredColumn, kPredictedColumn}) {
    auto rows = ks_normal_by(d, v, "block");
    ours.insert(ours.end(), rows.begin(), rows.end());
  }
  ASSERT_EQ(ours.size(), ref.rows());
  for (std::size_t r = 0; r < ref.rows(); ++r) {
    const auto& o = ours[r];
    SCOPED_TRACE(o.variable + " " + o.group);
    EXPECT_EQ(o.variable, ref.text(r, "variable"));
    EXPECT_EQ(o.group, ref.text(r, "group"));
    EXPECT_EQ(static_cast<double>(o.ks.n), ref.at(r, "n"));
    EXPECT_TRUE(close(o.ks.mean, ref.at(r, "mean"), 1e-9));
    EXPECT_TRUE(close(o.ks.sd, ref.at(r, "sd"), 1e-9));
    EXPECT_TRUE(close(o.ks.d_absolute, ref.at(r, "d_absolute"), 1e-9));
    EXPECT_TRUE(close(o.ks.d_positive, ref.at(r, "d_positive"), 1e-9));
    EXPECT_TRUE(close(o.ks.d_negative, ref.at(r, "d_negative"), 1e-9));
    EXPECT_TRUE(close(o.ks.z, ref.at(r, "z"), 1e-9));
    EXPECT_TRUE(p_close(o.ks.p, ref.at(r, "p"))) << o.ks.p;
    // R's ks.test finds the same D (ties included); its asymptotic p is summed to 1e-6 only.
    EXPECT_TRUE(close(o.ks.d_absolute, ref.at(r, "ks_test_d"), 1e-9));
    EXPECT_NEAR(o.ks.p, ref.at(r, "ks_test_p"), 1e-4);
  }
}

TEST_P(RReference, Type3AnovaOfEveryModel) {
  const auto models = ref("models.csv");
  const Dataset d = data();
  ASSERT_GT(models.rows(), 0u);
  for (std::size_t m = 0; m < models.rows(); ++m) {
    const std::string model = models.text(m, "model");
    const std::string spec = models.text(m, "terms");
    const auto terms = spec.empty() ? main_effects_and_two_way(design_factors()) : parse_terms(spec, d);
    for (const char* v : {kMeasuredColumn, kPredictedColumn}) {
      SCOPED_TRACE(model + " " + v + " (R: " + models.text(m, "formula") + ")");
      const auto g = glm_type3(d, v, terms);
      const auto ref = this->ref("anova_" + model + "_" + v + ".csv");
      ASSERT_EQ(g.terms.size() + 6, ref.rows());
      // Same terms (R lists them by order of interaction; draftlab keeps the order asked for).
      for (const auto& t : g.terms) expect_row(t, ref, t.source);
      expect_row(g.intercept, ref, "Intercept");
      expect_row(g.corrected_model, ref, "Corrected Model");
      expect_row(g.model, ref, "Model");
      expect_row(g.error, ref, "Error");
      expect_row(g.total, ref, "Total");
      expect_row(g.corrected_total, ref, "Corrected Total");
      const auto r2 = this->ref("anova_r2_" + model + "_" + v + ".csv");
      EXPECT_TRUE(close(g.r2, r2.at(0, "r2"), 1e-9));
      EXPECT_TRUE(close(g.r2_adj, r2.at(0, "r2_adj"), 1e-9));
      EXPECT_TRUE(close(g.r2_uncorrected, r2.at(0, "r2_uncorrected"), 1e-9));
      EXPECT_TRUE(close(g.r2_adj_uncorrected, r2.at(0, "r2_adj_uncorrected"), 1e-9));
    }
  }
}

TEST_P(RReference, PairedT) {
  const auto ref = this->ref("paired_t.csv");
  const Dataset d = data();
  const auto t = paired_t(d.variable(kMeasuredColumn), d.variable(kPredictedColumn));
  EXPECT_EQ(static_cast<double>(t.n), ref.at(0, "n"));
  EXPECT_EQ(t.df, ref.at(0, "df"));
  for (auto [ours, col] : {std::pair{t.mean, "mean"},
                           {t.sd, "sd"},
                           {t.se, "se"},
                           {t.ci_lower, "ci_lower"},
                           {t.ci_upper, "ci_upper"},
                           {t.t, "t"}})
    EXPECT_TRUE(close(ours, ref.at(0, col), 1e-9)) << col;
  EXPECT_TRUE(p_close(t.p, ref.at(0, "p")));
}

TEST_P(RReference, RegressionAndBands) {
  const auto ref = this->ref("regression.csv");
  const Dataset d = data();
  const auto r = linear_regression(d.variable(kPredictedColumn), d.variable(kMeasuredColumn));
  EXPECT_EQ(static_cast<double>(r.n), ref.at(0, "n"));
  for (auto [ours, col] : {std::pair{r.intercept, "intercept"},
                           {r.slope, "slope"},
                           {r.se_intercept, "se_intercept"},
                           {r.se_slope, "se_slope"},
                           {r.t_intercept, "t_intercept"},
                           {r.t_slope, "t_slope"},
                           {r.r, "r"},
                           {r.r2, "r2"},
                           {r.r2_adj, "r2_adj"},
                           {r.sigma, "sigma"},
                           {r.f, "f"}})
    EXPECT_TRUE(close(ours, ref.at(0, col), 1e-9)) << col;
  EXPECT_TRUE(p_close(r.p_intercept, ref.at(0, "p_intercept")));
  EXPECT_TRUE(p_close(r.p_slope, ref.at(0, "p_slope")));
  EXPECT_TRUE(p_close(r.p, ref.at(0, "p")));

  const auto band_ref = this->ref("bands.csv");
  std::vector<double> at;
  for (std::size_t i = 0; i < band_ref.rows(); ++i) at.push_back(band_ref.at(i, "x"));
  const auto b = bands(r, at);
  ASSERT_EQ(b.size(), band_ref.rows());
  for (std::size_t i = 0; i < b.size(); ++i) {
    SCOPED_TRACE(b[i].x);
    EXPECT_TRUE(close(b[i].fit, band_ref.at(i, "fit"), 1e-9));
    EXPECT_TRUE(close(b[i].se_fit, band_ref.at(i, "se_fit"), 1e-9));
    EXPECT_TRUE(close(b[i].confidence_lower, band_ref.at(i, "confidence_lower"), 1e-9));
    EXPECT_TRUE(close(b[i].confidence_upper, band_ref.at(i, "confidence_upper"), 1e-9));
    EXPECT_TRUE(close(b[i].prediction_lower, band_ref.at(i, "prediction_lower"), 1e-9));
    EXPECT_TRUE(close(b[i].prediction_upper, band_ref.at(i, "prediction_upper"), 1e-9));
  }
}

TEST_P(RReference, PolynomialsOfEachDegree) {
  const auto ref = this->ref("polynomial.csv");
  const Dataset d = data();
  ASSERT_GT(ref.rows(), 0u);
  for (std::size_t i = 0; i < ref.rows(); ++i) {
    const std::string x_name = ref.text(i, "x");
    const int degree = static_cast<int>(ref.at(i, "degree"));
    SCOPED_TRACE(x_name + " degree " + std::to_string(degree));
    const auto f = polynomial_fit(d.variable(x_name), d.variable(kMeasuredColumn), degree);
    ASSERT_EQ(f.coefficients.size(), static_cast<std::size_t>(degree) + 1);
    // Each coefficient to 1e-9 of itself (they span 1e-7 to 10, so an absolute bound says little).
    const char* names[] = {"a0", "a1", "a2", "a3", "a4"};
    for (int k = 0; k <= degree; ++k) {
      const double expected = ref.at(i, names[k]);
      EXPECT_NEAR(f.coefficients[static_cast<std::size_t>(k)], expected, 1e-9 * std::abs(expected))
          << names[k];
    }
    EXPECT_TRUE(close(f.ss_residual, ref.at(i, "ss_residual"), 1e-9));
    EXPECT_TRUE(close(f.r2, ref.at(i, "r2"), 1e-9));
    ASSERT_TRUE(f.r2_adj.has_value());
    EXPECT_TRUE(close(*f.r2_adj, ref.at(i, "r2_adj"), 1e-9));
    EXPECT_TRUE(close(*f.sigma, ref.at(i, "sigma"), 1e-9));
  }
}

INSTANTIATE_TEST_SUITE_P(Datasets, RReference, ::testing::Values("unbalanced", "tied", "replicated"));
