#include <cstdio>
#include <filesystem>
#include <optional>

#include "draftlab/core/error.hpp"

#include "cmd_runs.hpp"
#include "command.hpp"
#include "model_catalogue.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/models/predict_table.hpp"
#include "draftlab/compare/compare.hpp"
#include "draftlab/compare/report_page.hpp"
#include "draftlab/compare/traces.hpp"
#include "draftlab/report/gui.hpp"
#include "draftlab/store/store.hpp"

namespace draftlab::app {

namespace {

// --model NAME: the catalogue's model predicts each measured treatment once (block-free rows).
std::optional<compare::Predictions> model_predictions(const QCommandLineParser& p, const stats::MeasuredDataset& measured) {
  const SelectedModel m = select_model(p, to_std(p.value("model")), "compare");
  std::vector<Treatment> treatments;
  for (const auto& run : measured.runs) {
    Treatment t = run.treatment;
    t.attained_depth_cm = run.attained_depth_cm;  // a model predicts the depth the tine reached
    t.block = 0;
    treatments.push_back(t);
  }
  treatments = distinct_treatments(treatments);
  if (!announce_cost(m, treatments, "compare")) return std::nullopt;
  const auto rows = models::predict_table(*m.model, treatments, m.soil);
  report_cache_use(m, "compare");
  std::vector<compare::Prediction> out;
  for (const auto& row : rows)
    out.push_back({row.treatment, units::specific_draft_kN_per_cm(row.prediction.draft_kN, row.treatment.width_cm), 0});
  return compare::Predictions("model " + m.name, std::move(out));
}

}  // namespace

int cmd_compare(const QStringList& args) {
  QCommandLineParser p;
  p.addOption(
      {"measured", "measured dataset (CSV: block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm)", "FILE"});
  p.addOption({"predicted",
               "predictions (CSV: the treatment columns and predicted_kN_per_cm; block optional)", "FILE"});
  add_model_options(p, "");  // --model NAME instead of --predicted: the model predicts each treatment
  p.addOption({"html", "folder for the report: index.html and figures/*.png, *.svg", "DIR"});
  p.addOption({"db",
               "a store: add each run's force trace with its median, rolling resistance and steady window",
               "DB"});
  add_summary_options(p);
  int status = 0;
  if (!parse_or_exit(
          p, args,
          "Compare measured with predicted specific draft, treatment by treatment, in a self-contained "
          "HTML report with figures (also written as PNG and SVG for papers).",
          status))
    return status;
  return guarded("compare", [&] {
    const auto measured = stats::read_measured(to_std(required_value(p, "measured")));
    if (p.isSet("predicted") == p.isSet("model"))
      throw InputError({"", std::nullopt, "--predicted"}, "give either --predicted FILE or --model NAME");
    const auto predicted = p.isSet("predicted") ? stats::read_prediction_table(to_std(p.value("predicted")))
                                                : model_predictions(p, measured);
    if (!predicted) return 0;  // --estimate-cost
    const std::filesystem::path dir = to_std(required_value(p, "html"));
    const auto comparison = compare::join(measured, *predicted);
    std::vector<compare::ForceTrace> traces;
    if (p.isSet("db")) {
      const auto store = store::Store::open_read_only(to_std(p.value("db")));
      traces = compare::force_traces(store, summary_options(p));
    }
    report::GuiSession gui;
    const auto page = compare::build_report(comparison, traces);
    const auto index = page.write(dir);
    const auto cells = compare::per_treatment(comparison);
    std::printf("runs=%zu treatments=%zu traces=%zu figures=%zu\nreport=%s\n", comparison.pairs.size(),
                cells.size(), traces.size(), page.figure_count(), index.string().c_str());
    return 0;
  });
}

}  // namespace draftlab::app
