#include "draftlab/compare/statistics.hpp"

#include <gtest/gtest.h>

#include "draftlab/compare/compare.hpp"

using namespace draftlab;
using namespace draftlab::compare;

namespace {

const std::string kThesis =
    std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv";

Comparison thesis() { return join(stats::read_measured(kThesis), stats::read_prediction_table(kThesis)); }

const Trend& trend(const std::vector<Trend>& trends, double panel, double group, bool measured) {
  for (const auto& t : trends)
    if (t.panel == panel && t.group == group && t.measured == measured) return t;
  throw std::out_of_range("no such trend");
}

}  // namespace

// Regression of measured on predicted, R^2 = .986 (thesis Sec. 5.5); paired t, Table 5.13:
// mean .0063, t .613, df 95, sig .541. Full digits from R: oracle-thesis/out_thesis/
// regression.csv and paired_t.csv.
TEST(Analysis, ReproducesTheThesisComparisonStatistics) {
  const auto a = analyse(thesis());
  ASSERT_TRUE(a.result) << a.not_available;
  ASSERT_TRUE(a.result->regression);
  EXPECT_NEAR(a.result->regression->r2, 0.986280133735021, 1e-9);
  EXPECT_NEAR(a.result->regression->slope, 1.0166035172314, 1e-9);
  EXPECT_NEAR(a.result->regression->intercept, -0.0130308343849639, 1e-9);
  ASSERT_TRUE(a.result->paired);
  EXPECT_NEAR(a.result->paired->mean, 0.00625, 1e-12);
  EXPECT_NEAR(a.result->paired->t, 0.6133902164946, 1e-9);
  EXPECT_EQ(a.result->paired->df, 95);
  EXPECT_NEAR(a.result->paired->p, 0.541084211974027, 1e-9);
  // Tables: K-S, ANOVA of measured and of predicted, paired t, regression.
  EXPECT_EQ(analysis_tables(*a.result).size(), 5u);
}

// Cubic trendlines through four rake angles (Excel-style, R^2 = 1): the thesis's Table 5.14
// row 3 km/h / 40 cm (-7E-05, .0123, -.6304, 11.59) is the fit to the predictions; digits from
// R, oracle-thesis/out_thesis/cubic_fits.csv.
TEST(Trends, RakeCubicsMatchTheThesisTable) {
  const auto trends = rake_trends(per_treatment(thesis()));
  EXPECT_EQ(trends.size(), 12u);  // 2 speeds x 3 depths x (measured, predicted)
  const auto& p = trend(trends, 3, 40, false);
  ASSERT_TRUE(p.fit) << p.problem;
  ASSERT_EQ(p.fit->coefficients.size(), 4u);
  EXPECT_NEAR(p.fit->coefficients[3], -7.35802469135816e-05, 1e-12);
  EXPECT_NEAR(p.fit->coefficients[2], 0.0122888888888891, 1e-10);
  EXPECT_NEAR(p.fit->coefficients[1], -0.630444444444456, 1e-8);
  EXPECT_NEAR(p.fit->coefficients[0], 11.5900000000002, 1e-7);
  EXPECT_NEAR(p.fit->r2, 1.0, 1e-9);
  EXPECT_EQ(equation(*p.fit), "y = -7.358e-05 x^3 + 0.01229 x^2 - 0.6304 x + 11.59");
  // The measured block means, 3 km/h / 15 cm: same file, row "measured_blockmean".
  const auto& m = trend(trends, 3, 15, true);
  ASSERT_TRUE(m.fit);
  EXPECT_NEAR(m.fit->coefficients[3], -1.6666666666667e-05, 1e-12);
  EXPECT_NEAR(m.fit->coefficients[0], 3.41750000000005, 1e-7);
}

// Least-squares line through (15, .4025), (25, .9725), (40, 1.73) (measured means at 3 km/h,
// 30 deg, depth_increase.csv): slope = Sxy/Sxx = 16.75/316.667 = 0.052895 kN/cm per cm.
TEST(Trends, DepthLinesAreLeastSquares) {
  const auto trends = depth_trends(per_treatment(thesis()));
  EXPECT_EQ(trends.size(), 16u);  // 4 rakes x 2 speeds x 2
  const auto& t = trend(trends, 30, 3, true);
  ASSERT_TRUE(t.fit);
  EXPECT_EQ(t.fit->degree, 1);
  EXPECT_NEAR(t.fit->coefficients[1], 16.75 / (950.0 / 3.0), 1e-12);
}

// With two rake angles only, the "cubic" drops to a straight line; with one, no line and why.
TEST(Trends, DegreeFollowsTheLevelsAvailable) {
  std::vector<TreatmentSummary> cells;
  for (double rake : {30.0, 45.0}) {
    TreatmentSummary c;
    c.treatment.speed_kph = 3;
    c.treatment.depth_cm = 15;
    c.treatment.rake_deg = rake;
    c.measured_mean_kN_per_cm = rake / 100.0;
    c.predicted_kN_per_cm = rake / 90.0;
    cells.push_back(c);
  }
  auto trends = rake_trends(cells);
  ASSERT_TRUE(trends[0].fit);
  EXPECT_EQ(trends[0].fit->degree, 1);
  cells.pop_back();
  trends = rake_trends(cells);
  EXPECT_FALSE(trends[0].fit);
  EXPECT_FALSE(trends[0].problem.empty());
}

// The replicate table of the thesis's own comparison: floor 0.0960, lack 0.0262, P(F <= f) 6.24e-05
// (R: tests/stats/reference/replicate_noise/replicate_noise.csv, row thesis_edem).
TEST(Replicates, TheThesisEdemColumnSplit) {
  const report::Table t = replicate_table(thesis());
  ASSERT_EQ(t.rows.size(), 1u) << t.note;
  EXPECT_EQ(t.rows[0][0], "96");
  EXPECT_EQ(t.rows[0][1], "24");
  EXPECT_EQ(t.rows[0][3], "0.0960");
  EXPECT_EQ(t.rows[0][4], "0.0262");
  EXPECT_EQ(t.rows[0][5], "0.0995");
  EXPECT_EQ(t.rows[0][9], "6.24e-05");
}

// A prediction per block leaves only the floor, and says why.
TEST(Replicates, PerBlockPredictionsGiveOnlyTheFloor) {
  Comparison c = thesis();
  for (auto& p : c.pairs) p.prediction.predicted_kN_per_cm += 0.001 * p.run.treatment.block;
  const report::Table t = replicate_table(c);
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][3], "0.0960");
  EXPECT_EQ(t.rows[0][4], "");
  EXPECT_NE(t.note.find("differs within treatment"), std::string::npos) << t.note;
}
