#include <cstdio>
#include <filesystem>

#include "cmd_runs.hpp"
#include "command.hpp"
#include "draftlab/compare/compare.hpp"
#include "draftlab/compare/report_page.hpp"
#include "draftlab/compare/traces.hpp"
#include "draftlab/report/gui.hpp"
#include "draftlab/store/store.hpp"

namespace draftlab::app {

int cmd_compare(const QStringList& args) {
  QCommandLineParser p;
  p.addOption(
      {"measured", "measured dataset (CSV: block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm)", "FILE"});
  p.addOption({"predicted",
               "predictions (CSV: the treatment columns and predicted_kN_per_cm; block optional)", "FILE"});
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
    const auto measured = compare::read_measured(to_std(required_value(p, "measured")));
    const auto predicted = compare::read_predictions(to_std(required_value(p, "predicted")));
    const std::filesystem::path dir = to_std(required_value(p, "html"));
    const auto comparison = compare::join(measured, predicted);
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
