#include "draftlab/compare/report_page.hpp"

#include "draftlab/compare/figures.hpp"

namespace draftlab::compare {

namespace {

void add_figures(report::Page& page, std::vector<report::Figure> figures) {
  for (auto& f : figures) page.figure(f);
}

}  // namespace

report::Page build_report(const Comparison& comparison) {
  const auto cells = per_treatment(comparison);
  report::Page page("draftlab: measured against predicted specific draft");
  page.paragraph("Measured: " + comparison.measured_file + " (" + std::to_string(comparison.pairs.size()) +
                 " runs). Predicted: " + comparison.predicted_file + ". " + std::to_string(cells.size()) +
                 " treatments.");

  page.heading("Measured against predicted");
  page.figure(measured_against_predicted(comparison));

  page.heading("Per treatment");
  page.table(treatment_table(cells));

  page.heading("Specific draft against rake angle");
  add_figures(page, against_rake(cells));
  page.heading("Specific draft against depth");
  add_figures(page, against_depth(cells));
  page.heading("Specific draft against speed");
  add_figures(page, against_speed(cells));
  return page;
}

}  // namespace draftlab::compare
