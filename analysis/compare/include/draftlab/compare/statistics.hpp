#pragma once
// The statistics of the side-by-side report, all computed by draftlab::stats: the analyses of
// `draftlab stats` on the joined runs, and the trend lines of the figures (cubic in rake angle,
// thesis Tables 5.14, 5.15; straight lines in depth, Sec. 5.6.2).
#include <optional>
#include <string>
#include <vector>

#include "draftlab/compare/compare.hpp"
#include "draftlab/report/html.hpp"
#include "draftlab/stats/stats.hpp"

namespace draftlab::compare {

// block, speed, rake, depth as factors; measured_kN_per_cm, predicted_kN_per_cm per run.
stats::Dataset dataset_of(const Comparison& comparison);

struct Analysis {
  std::optional<stats::MeasuredAnalysis> result;
  std::string not_available;  // why result is absent (the InputError of the analysis)
};
// K-S, Type III ANOVA (main effects and two-way interactions of the design factors that
// have more than one level), paired t and regression of measured on predicted.
Analysis analyse(const Comparison& comparison);

// The measured runs' scatter about their treatment means (blocks as replicates), which no
// prediction made once per treatment gets under, and the prediction's miss split from it
// (stats::against_replicates); only the floor when the prediction differs between blocks, and a
// note instead of numbers without replicated treatments.
report::Table replicate_table(const Comparison& comparison);

// HTML tables of an analysis: K-S, one ANOVA per variable, paired t, regression.
std::vector<report::Table> analysis_tables(const stats::MeasuredAnalysis& analysis);

// One trend line: a polynomial in x through the treatment means (measured) or predictions.
struct Trend {
  double panel = 0.0;  // the figure's level: speed (rake trends) or rake (depth trends)
  double group = 0.0;  // the series' level: depth (rake trends) or speed (depth trends)
  bool measured = true;
  std::optional<stats::PolynomialFit> fit;
  std::string problem;  // why fit is absent
};
// Cubic in rake angle per speed and depth (Excel-style, as the thesis's trendlines); with
// fewer than four rake angles the degree drops to the number of angles less one.
std::vector<Trend> rake_trends(const std::vector<TreatmentSummary>& cells);
// Straight line in depth per rake angle and speed.
std::vector<Trend> depth_trends(const std::vector<TreatmentSummary>& cells);

// The equations of best fit and their R^2, one row per trend.
report::Table trend_table(const std::vector<Trend>& trends, const std::string& caption,
                          const std::string& panel_name, const std::string& group_name);
// "y = -7.358e-05 x^3 + 0.01229 x^2 - 0.6304 x + 11.59"
std::string equation(const stats::PolynomialFit& fit);

}  // namespace draftlab::compare
