// The thesis's SPSS tables reproduced from Appendix B (data/thesis/thesis_appendix_b_specific_draft.csv).
// Sources: the printed tables of the thesis (Tables 5.3, 5.4, 5.11, 5.12, 5.13, 5.14/5.15 and the
// regression R^2 = .986 of section 5.6), and the R reproduction of every table in
// tests/stats/reference/thesis/ (copied from the project's oracle; see the README there).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "draftlab/stats/stats.hpp"
#include "reference_csv.hpp"

using namespace draftlab;
using namespace draftlab::stats;
using draftlab::testing::close;
using draftlab::testing::matches_printed;
using draftlab::testing::reference_path;
using draftlab::testing::ReferenceCsv;

namespace {

Dataset thesis() {
  return read_measured_dataset(
      csv::read_file(std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv"));
}

std::vector<double> values_of(const Dataset& d, const std::string& variable, int block) {
  const auto& f = d.factor("block");
  const auto& v = d.variable(variable);
  std::vector<double> out;
  for (std::size_t r = 0; r < d.rows(); ++r)
    if (f.levels[f.codes[r]] == std::to_string(block)) out.push_back(v[r]);
  return out;
}

const AnovaRow& term(const GlmResult& g, const std::string& name) {
  for (const auto& t : g.terms)
    if (t.source == name) return t;
  throw std::runtime_error("no term " + name);
}

struct PrintedAnovaRow {
  const char* term;
  double ss;
  int df;
  double ms;
  double f;
  double sig;
};

void expect_printed(const AnovaRow& r, const PrintedAnovaRow& p) {
  SCOPED_TRACE(p.term);
  EXPECT_TRUE(matches_printed(r.ss, p.ss, 3)) << r.ss;
  EXPECT_EQ(r.df, p.df);
  EXPECT_TRUE(matches_printed(*r.ms, p.ms, 3)) << *r.ms;
  EXPECT_TRUE(matches_printed(*r.f, p.f, 3)) << *r.f;
  EXPECT_TRUE(matches_printed(*r.p, p.sig, 3)) << *r.p;
}

}  // namespace

TEST(ThesisTable5_3, KsOfMeasuredPerBlockMatchesPrintedDigits) {
  // Table 5.3 (SPSS One-Sample K-S, measured specific draft, per block).
  struct Printed {
    int block;
    double mean, sd, d_abs, d_pos, d_neg, z, p;
  };
  const Printed printed[] = {{1, 1.1192, .81692, .249, .249, -.125, 1.218, .103},
                             {2, 1.1392, .82774, .238, .238, -.118, 1.167, .131},
                             {3, 1.1904, .83387, .238, .238, -.130, 1.167, .131},
                             {4, 1.2212, .94309, .264, .264, -.142, 1.291, .071}};
  const Dataset d = thesis();
  for (const auto& p : printed) {
    SCOPED_TRACE(p.block);
    const auto ks = ks_normal(values_of(d, kMeasuredColumn, p.block));
    EXPECT_EQ(ks.n, 24u);
    // Block 4's mean is 1.22125 exactly in decimal; SPSS printed 1.2212 (the double lies
    // below the half-way point), so the tolerance of half a unit covers it.
    EXPECT_TRUE(matches_printed(ks.mean, p.mean, 4)) << ks.mean;
    EXPECT_TRUE(matches_printed(ks.sd, p.sd, 5)) << ks.sd;
    EXPECT_TRUE(matches_printed(ks.d_absolute, p.d_abs, 3));
    EXPECT_TRUE(matches_printed(ks.d_positive, p.d_pos, 3));
    EXPECT_TRUE(matches_printed(ks.d_negative, p.d_neg, 3));
    EXPECT_TRUE(matches_printed(ks.z, p.z, 3)) << ks.z;
    EXPECT_TRUE(matches_printed(ks.p, p.p, 3)) << ks.p;
  }
}

TEST(ThesisTable5_3, KsAgreesWithRToDoublePrecision) {
  // tests/stats/reference/thesis/ks.csv: common.R::spss_ks (asymp_sig = exact Kolmogorov series).
  const ReferenceCsv ref(reference_path("thesis/ks.csv"));
  const Dataset d = thesis();
  std::map<std::string, KsResult> ours;
  for (const char* v : {kMeasuredColumn, kPredictedColumn})
    for (const auto& g : ks_normal_by(d, v, "block")) ours[g.variable + "/" + g.group] = g.ks;
  ASSERT_EQ(ref.rows(), 10u);
  for (std::size_t r = 0; r < ref.rows(); ++r) {
    const std::string block = ref.text(r, "block");
    const std::string key = ref.text(r, "variable") + "/" + (block == "all96" ? "all" : "block=" + block);
    SCOPED_TRACE(key);
    ASSERT_TRUE(ours.count(key));
    const KsResult& k = ours[key];
    EXPECT_EQ(static_cast<double>(k.n), ref.at(r, "N"));
    EXPECT_TRUE(close(k.mean, ref.at(r, "mean"), 1e-9));
    EXPECT_TRUE(close(k.sd, ref.at(r, "sd"), 1e-9));
    EXPECT_TRUE(close(k.d_absolute, ref.at(r, "absolute"), 1e-9));
    EXPECT_TRUE(close(k.d_positive, ref.at(r, "positive"), 1e-9));
    EXPECT_TRUE(close(k.d_negative, ref.at(r, "negative"), 1e-9));
    EXPECT_TRUE(close(k.z, ref.at(r, "KS_Z"), 1e-9));
    EXPECT_NEAR(k.p, ref.at(r, "asymp_sig"), 1e-7 * ref.at(r, "asymp_sig"));
    // R's own ks.test(exact = FALSE) sums the series only to 1e-6 (REPORT.md of the oracle).
    EXPECT_NEAR(k.p, ref.at(r, "R_ks_p_asymp"), 1e-4);
  }
}

TEST(ThesisTable5_11, PrintedKsOfPredictedIsNotReproducedByAppendixB) {
  // Table 5.11 printed mean 1.1667, sd .83622, D .255, Z 1.249, p .088; Appendix B gives
  // mean 1.16125, D .252, Z 1.236, p .094 (oracle ks.csv). The thesis ran it on another
  // version of the predicted column (see the next test), so draftlab reports what the data give.
  const auto ks = ks_normal(values_of(thesis(), kPredictedColumn, 1));
  EXPECT_FALSE(matches_printed(ks.mean, 1.1667, 4));
  EXPECT_FALSE(matches_printed(ks.p, .088, 3));
  EXPECT_TRUE(matches_printed(ks.p, .094, 3));
}

TEST(ThesisTable5_11, ReproducedWhenPredictedAt3kph75deg25cmIs095) {
  // The oracle's ks_pred_search.R: the only one-value edit of the predicted column that
  // reproduces all of Table 5.11 is predicted(3 km/h, 75 deg, 25 cm) = 0.95 instead of 0.82.
  const Dataset d = thesis();
  std::vector<double> pred;
  const auto& v = d.variable(kPredictedColumn);
  for (std::size_t r = 0; r < d.rows(); ++r) {
    if (d.factor("block").codes[r] != 0) continue;
    const bool edited =
        d.variable("speed_kph")[r] == 3 && d.variable("rake_deg")[r] == 75 && d.variable("depth_cm")[r] == 25;
    pred.push_back(edited ? 0.95 : v[r]);
  }
  const auto ks = ks_normal(pred);
  EXPECT_TRUE(matches_printed(ks.mean, 1.1667, 4));
  EXPECT_TRUE(matches_printed(ks.sd, .83622, 5));
  EXPECT_TRUE(matches_printed(ks.d_absolute, .255, 3));
  EXPECT_TRUE(matches_printed(ks.d_positive, .255, 3));
  EXPECT_TRUE(matches_printed(ks.d_negative, -.124, 3));
  EXPECT_TRUE(matches_printed(ks.z, 1.249, 3));
  EXPECT_TRUE(matches_printed(ks.p, .088, 3));
}

TEST(ThesisTable5_4, AnovaOfMeasuredMatchesPrintedTable) {
  const auto g = glm_type3(thesis(), kMeasuredColumn, main_effects_and_two_way(design_factors()));
  // Table 5.4 as printed (SPSS UNIANOVA, Type III).
  const PrintedAnovaRow printed[] = {
      {"block", .157, 3, .052, 4.930, .004},         {"speed", 1.247, 1, 1.247, 117.239, .000},
      {"rake", 4.263, 3, 1.421, 133.635, .000},      {"depth", 56.774, 2, 28.387, 2669.513, .000},
      {"block:depth", .177, 6, .029, 2.771, .020},   {"block:rake", .011, 9, .001, .112, .999},
      {"block:speed", .092, 3, .031, 2.899, .043},   {"rake:depth", 2.385, 6, .398, 37.386, .000},
      {"speed:depth", 1.950, 2, .975, 91.666, .000}, {"speed:rake", .052, 3, .017, 1.633, .192}};
  for (const auto& p : printed) expect_printed(term(g, p.term), p);
  // "Model 197.962 39 5.076 477.339": the uncorrected model (corrected model + intercept).
  expect_printed(g.model, {"Model", 197.962, 39, 5.076, 477.339, .000});
  EXPECT_TRUE(matches_printed(g.error.ss, .606, 3));
  EXPECT_EQ(g.error.df, 57);
  EXPECT_TRUE(matches_printed(*g.error.ms, .011, 3));
  EXPECT_TRUE(matches_printed(g.total.ss, 198.568, 3));
  EXPECT_EQ(g.total.df, 96);
  // R^2 = .997 (Adjusted .995) is the uncorrected form; the corrected one is .991 / .985.
  EXPECT_TRUE(matches_printed(g.r2_uncorrected, .997, 3));
  EXPECT_TRUE(matches_printed(g.r2_adj_uncorrected, .995, 3));
  EXPECT_TRUE(matches_printed(g.r2, .991, 3));
  EXPECT_TRUE(matches_printed(g.r2_adj, .985, 3));
}

TEST(ThesisTable5_12, AnovaOfPredictedMatchesPrintedTable) {
  const auto g = glm_type3(thesis(), kPredictedColumn, main_effects_and_two_way(design_factors()));
  // Table 5.12 as printed.
  expect_printed(g.corrected_model, {"Corrected Model", 64.531, 38, 1.698, 1062.916, .000});
  EXPECT_TRUE(matches_printed(g.intercept.ss, 129.456, 3));
  EXPECT_EQ(g.intercept.df, 1);
  const PrintedAnovaRow printed[] = {
      {"speed", 1.101, 1, 1.101, 689.018, .000},      {"rake", 4.108, 3, 1.369, 857.069, .000},
      {"depth", 55.091, 2, 27.545, 17241.081, .000},  {"rake:depth", 2.513, 6, .419, 262.147, .000},
      {"speed:depth", 1.672, 2, .836, 523.307, .000}, {"speed:rake", .046, 3, .015, 9.636, .000}};
  for (const auto& p : printed) expect_printed(term(g, p.term), p);
  // The prediction does not depend on the block: every block term is 0.000.
  for (const char* b : {"block", "block:speed", "block:rake", "block:depth"}) {
    EXPECT_NEAR(term(g, b).ss, 0.0, 1e-12) << b;
    EXPECT_TRUE(matches_printed(*term(g, b).p, 1.0, 3)) << b;
  }
  EXPECT_TRUE(matches_printed(g.error.ss, .091, 3));
  EXPECT_TRUE(matches_printed(*g.error.ms, .002, 3));
  EXPECT_TRUE(matches_printed(g.total.ss, 194.078, 3));
  EXPECT_TRUE(matches_printed(g.corrected_total.ss, 64.622, 3));
  EXPECT_EQ(g.corrected_total.df, 95);
  EXPECT_TRUE(matches_printed(g.r2, .999, 3));
  EXPECT_TRUE(matches_printed(g.r2_adj, .998, 3));
}

namespace {

void expect_anova_matches_r(const std::string& variable) {
  SCOPED_TRACE(variable);
  const auto g = glm_type3(thesis(), variable, main_effects_and_two_way(design_factors()));
  // tests/stats/reference/thesis/anova_*.csv: common.R::spss_anova (lm + drop1, contr.sum).
  const ReferenceCsv ref(reference_path("thesis/anova_" + variable + ".csv"));
  auto check = [&](const AnovaRow& r, const std::string& source) {
    SCOPED_TRACE(source);
    EXPECT_TRUE(close(r.ss, ref.at("source", source, "SS"), 1e-9)) << r.ss;
    EXPECT_EQ(r.df, ref.at("source", source, "df"));
    const double f = ref.at("source", source, "F");
    if (std::isnan(f)) {
      EXPECT_FALSE(r.f.has_value());
    } else {
      ASSERT_TRUE(r.f.has_value());
      EXPECT_TRUE(close(*r.f, f, 1e-9)) << *r.f;
      const double p = ref.at("source", source, "Sig");
      EXPECT_NEAR(*r.p, p, 1e-7 * p);
    }
  };
  for (const auto& t : g.terms) check(t, t.source);
  check(g.intercept, "Intercept");
  check(g.corrected_model, "Corrected Model");
  check(g.model, "Model (uncorrected, intercept incl.)");
  check(g.error, "Error");
  check(g.total, "Total");
  check(g.corrected_total, "Corrected Total");
  const ReferenceCsv r2(reference_path("thesis/anova_R2_" + variable + ".csv"));
  EXPECT_TRUE(close(g.r2, r2.at(0, "R2"), 1e-9));
  EXPECT_TRUE(close(g.r2_adj, r2.at(0, "R2_adj"), 1e-9));
  EXPECT_TRUE(close(g.r2_uncorrected, r2.at(0, "R2_uncorrected"), 1e-9));
  EXPECT_TRUE(close(g.r2_adj_uncorrected, r2.at(0, "R2_adj_uncorrected"), 1e-9));
  // car::Anova(type = 3) gives the same term table (car_anova3_*.csv).
  const ReferenceCsv car(reference_path("thesis/car_anova3_" + variable + ".csv"));
  for (const auto& t : g.terms) {
    EXPECT_TRUE(close(t.ss, car.at("source", t.source, "SS"), 1e-9)) << t.source;
    EXPECT_NEAR(*t.p, car.at("source", t.source, "Sig"), 1e-7 * car.at("source", t.source, "Sig"))
        << t.source;
  }
  EXPECT_TRUE(close(g.intercept.ss, car.at("source", "(Intercept)", "SS"), 1e-9));
}

}  // namespace

TEST(ThesisTable5_4, AnovaOfMeasuredAgreesWithR) { expect_anova_matches_r(kMeasuredColumn); }
TEST(ThesisTable5_12, AnovaOfPredictedAgreesWithR) { expect_anova_matches_r(kPredictedColumn); }

TEST(ThesisTable5_13, PairedTMatchesPrintedTableAndR) {
  const Dataset d = thesis();
  const auto t = paired_t(d.variable(kMeasuredColumn), d.variable(kPredictedColumn));
  // Table 5.13 as printed.
  EXPECT_TRUE(matches_printed(t.mean, .0063, 4)) << t.mean;
  EXPECT_TRUE(matches_printed(t.sd, .0998, 4));
  EXPECT_TRUE(matches_printed(t.se, .01019, 5));
  EXPECT_TRUE(matches_printed(t.ci_lower, -.014, 3));
  EXPECT_TRUE(matches_printed(t.ci_upper, .02648, 5));
  EXPECT_TRUE(matches_printed(t.t, .613, 3));
  EXPECT_EQ(t.df, 95);
  EXPECT_TRUE(matches_printed(t.p, .541, 3));
  // tests/stats/reference/thesis/paired_t.csv: t.test(measured, predicted, paired = TRUE).
  const ReferenceCsv ref(reference_path("thesis/paired_t.csv"));
  EXPECT_TRUE(close(t.mean, ref.at(0, "mean"), 1e-9));
  EXPECT_TRUE(close(t.sd, ref.at(0, "sd"), 1e-9));
  EXPECT_TRUE(close(t.se, ref.at(0, "se"), 1e-9));
  EXPECT_TRUE(close(t.ci_lower, ref.at(0, "ci_lower"), 1e-9));
  EXPECT_TRUE(close(t.ci_upper, ref.at(0, "ci_upper"), 1e-9));
  EXPECT_TRUE(close(t.t, ref.at(0, "t"), 1e-9));
  EXPECT_NEAR(t.p, ref.at(0, "sig_2tailed"), 1e-7);
}

TEST(ThesisRegression, MeasuredOnPredictedR2Is0986AndAgreesWithR) {
  const Dataset d = thesis();
  const auto r = linear_regression(d.variable(kPredictedColumn), d.variable(kMeasuredColumn));
  EXPECT_TRUE(matches_printed(r.r2, .986, 3));  // thesis section 5.6: R^2 = 0.986
  // tests/stats/reference/thesis/regression.csv: summary(lm(measured ~ predicted)).
  const ReferenceCsv ref(reference_path("thesis/regression.csv"));
  EXPECT_TRUE(close(r.intercept, ref.at(0, "intercept"), 1e-9));
  EXPECT_TRUE(close(r.slope, ref.at(0, "slope"), 1e-9));
  EXPECT_TRUE(close(r.se_intercept, ref.at(0, "se_intercept"), 1e-9));
  EXPECT_TRUE(close(r.se_slope, ref.at(0, "se_slope"), 1e-9));
  EXPECT_TRUE(close(r.t_slope, ref.at(0, "t_slope"), 1e-9));
  EXPECT_TRUE(close(r.r, ref.at(0, "R"), 1e-9));
  EXPECT_TRUE(close(r.r2, ref.at(0, "R2"), 1e-9));
  EXPECT_TRUE(close(r.r2_adj, ref.at(0, "R2_adj"), 1e-9));
  EXPECT_TRUE(close(r.sigma, ref.at(0, "sigma"), 1e-9));
  EXPECT_TRUE(close(r.f, ref.at(0, "F"), 1e-9));
  EXPECT_NEAR(r.p, ref.at(0, "p_slope"), 1e-7 * ref.at(0, "p_slope"));
}

namespace {

// The four rake angles' values of one speed-depth cell (block 1 for predicted, which is
// block-invariant), or their mean over the blocks for measured.
std::pair<std::vector<double>, std::vector<double>> cell_curve(const Dataset& d, const std::string& variable,
                                                               double speed, double depth) {
  std::vector<double> x, y;
  for (double rake : {30.0, 45.0, 60.0, 75.0}) {
    double sum = 0.0;
    int count = 0;
    for (std::size_t r = 0; r < d.rows(); ++r)
      if (d.variable("speed_kph")[r] == speed && d.variable("depth_cm")[r] == depth &&
          d.variable("rake_deg")[r] == rake) {
        sum += d.variable(variable)[r];
        ++count;
      }
    x.push_back(rake);
    y.push_back(sum / count);
  }
  return {x, y};
}

}  // namespace

TEST(ThesisTables5_14_15, CubicFitsAgreeWithR) {
  // tests/stats/reference/thesis/cubic_fits.csv: lm(y ~ x + I(x^2) + I(x^3)) on the 4 rake
  // angles of each speed-depth cell, y = predicted or measured block mean.
  const ReferenceCsv ref(reference_path("thesis/cubic_fits.csv"));
  const Dataset d = thesis();
  int checked = 0;
  for (std::size_t r = 0; r < ref.rows(); ++r) {
    const std::string data = ref.text(r, "data");
    if (data != "predicted" && data != "measured_blockmean") continue;
    const auto [x, y] = cell_curve(d, data == "predicted" ? kPredictedColumn : kMeasuredColumn,
                                   ref.at(r, "speed"), ref.at(r, "depth"));
    const auto fit = polynomial_fit(x, y, 3);
    SCOPED_TRACE(data + " " + ref.text(r, "speed") + "/" + ref.text(r, "depth"));
    EXPECT_NEAR(fit.coefficients[3], ref.at(r, "a3"), 1e-9 * 1e-4);  // a3 is O(1e-5): relative 1e-9
    EXPECT_NEAR(fit.coefficients[2], ref.at(r, "a2"), 1e-9 * 1e-2);
    EXPECT_TRUE(close(fit.coefficients[1], ref.at(r, "a1"), 1e-9));
    EXPECT_TRUE(close(fit.coefficients[0], ref.at(r, "a0"), 1e-9));
    EXPECT_NEAR(fit.r2, 1.0, 1e-12);  // 4 points, 4 coefficients
    ++checked;
  }
  EXPECT_EQ(checked, 12);
}

TEST(ThesisTables5_14_15, PrintedCubicsThatTheDataReproduce) {
  // Printed trend lines (Excel style, vs rake angle), thesis Tables 5.14/5.15. Reproduced by
  // the predicted values: 3 km/h 40 cm and 5 km/h 25 cm.
  const Dataset d = thesis();
  {
    auto [x, y] = cell_curve(d, kPredictedColumn, 3, 40);
    const auto f = polynomial_fit(x, y, 3);  // printed: -7E-05x^3 + .0123x^2 - .6304x + 11.59
    EXPECT_TRUE(matches_printed(f.coefficients[3], -7e-5, 5));
    EXPECT_TRUE(matches_printed(f.coefficients[2], .0123, 4));
    EXPECT_TRUE(matches_printed(f.coefficients[1], -.6304, 4));
    EXPECT_TRUE(matches_printed(f.coefficients[0], 11.59, 2));
  }
  {
    auto [x, y] = cell_curve(d, kPredictedColumn, 5, 25);
    const auto f = polynomial_fit(x, y, 3);  // printed: -2E-05x^3 + .003x^2 - .1679x + 3.77
    EXPECT_TRUE(matches_printed(f.coefficients[3], -2e-5, 5));
    EXPECT_TRUE(matches_printed(f.coefficients[2], .003, 3));
    EXPECT_TRUE(matches_printed(f.coefficients[1], -.1679, 4));
    EXPECT_TRUE(matches_printed(f.coefficients[0], 3.77, 2));
  }
  {
    // 3 km/h 25 cm: printed -1E-05x^3 + .0025x^2 - .1538x + 3.65, reproduced with the same
    // predicted(3, 75, 25) = 0.95 that explains Table 5.11, not with Appendix B's 0.82.
    auto [x, y] = cell_curve(d, kPredictedColumn, 3, 25);
    EXPECT_FALSE(matches_printed(polynomial_fit(x, y, 3).coefficients[1], -.1538, 4));
    y[3] = 0.95;
    const auto f = polynomial_fit(x, y, 3);
    EXPECT_TRUE(matches_printed(f.coefficients[3], -1e-5, 5));
    EXPECT_TRUE(matches_printed(f.coefficients[2], .0025, 4));
    EXPECT_TRUE(matches_printed(f.coefficients[1], -.1538, 4));
    EXPECT_TRUE(matches_printed(f.coefficients[0], 3.65, 2));
  }
}

TEST(ThesisTables5_14_15, PrintedCubicsThatTheDataDoNotReproduce) {
  // 3 km/h 15 cm printed -2E-05x^3 + .0037x^2 - .2038x + 3.77 and 5 km/h 15 cm printed as
  // 5 km/h 40 cm (-1E-04x^3 + .0188x^2 - .9578x + 17.23): no version of the data in hand
  // (predicted, measured per block, measured block means) gives them (oracle cubic_search.txt).
  const Dataset d = thesis();
  for (const char* v : {kPredictedColumn, kMeasuredColumn}) {
    auto [x, y] = cell_curve(d, v, 3, 15);
    EXPECT_FALSE(matches_printed(polynomial_fit(x, y, 3).coefficients[1], -.2038, 4)) << v;
    auto [x5, y5] = cell_curve(d, v, 5, 15);
    EXPECT_FALSE(matches_printed(polynomial_fit(x5, y5, 3).coefficients[0], 17.23, 2)) << v;
    auto [x40, y40] = cell_curve(d, v, 5, 40);
    EXPECT_FALSE(matches_printed(polynomial_fit(x40, y40, 3).coefficients[1], -.9578, 4)) << v;
  }
}
