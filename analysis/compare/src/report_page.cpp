#include "draftlab/compare/report_page.hpp"

#include "draftlab/compare/figures.hpp"
#include "draftlab/compare/statistics.hpp"

namespace draftlab::compare {

namespace {

void add_figures(report::Page& page, std::vector<report::Figure> figures) {
  for (auto& f : figures) page.figure(f);
}

}  // namespace

report::Page build_report(const Comparison& comparison, const std::vector<ForceTrace>& traces) {
  const auto cells = per_treatment(comparison);
  const auto analysis = analyse(comparison);
  report::Page page("draftlab: measured against predicted specific draft");
  page.paragraph("Measured: " + comparison.measured_file + " (" + std::to_string(comparison.pairs.size()) +
                 " runs). Predicted: " + comparison.predicted_file + " (model: " + comparison.model + "). " + std::to_string(cells.size()) +
                 " treatments.");

  page.heading("Measured against predicted");
  std::optional<stats::LinearRegression> regression;
  if (analysis.result) regression = analysis.result->regression;
  page.figure(measured_against_predicted(comparison, regression));

  page.heading("Per treatment");
  page.table(treatment_table(cells));

  page.heading("Statistics");
  if (analysis.result)
    for (const auto& t : analysis_tables(*analysis.result)) page.table(t);
  else
    page.paragraph("Not available: " + analysis.not_available);
  page.table(replicate_table(comparison));

  page.heading("Specific draft against rake angle");
  add_figures(page, against_rake(cells, comparison.model));
  page.table(trend_table(rake_trends(cells),
                         "Equations of best fit against rake angle x (deg), cubic (thesis Tables 5.14, 5.15)",
                         "Speed (km/h)", "Depth (cm)"));
  page.heading("Specific draft against depth");
  add_figures(page, against_depth(cells, comparison.model));
  page.table(trend_table(depth_trends(cells), "Straight lines against depth x (cm) (thesis Sec. 5.6.2)",
                         "Rake (deg)", "Speed (km/h)"));
  page.heading("Specific draft against speed");
  add_figures(page, against_speed(cells, comparison.model));
  if (!traces.empty()) {
    page.heading("Force traces");
    page.paragraph(
        "Each run's readings as stored, its median and the rolling resistance subtracted from it (as "
        "draftlab runs computes them), and the steady window between the tine's entry and exit transients.");
    for (const auto& t : traces) page.figure(trace_figure(t));
  }
  return page;
}

}  // namespace draftlab::compare
