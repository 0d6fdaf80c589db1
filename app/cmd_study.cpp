// `draftlab study`: the thesis study end to end on the embedded data (or a measured dataset
// of the same layout), using every part of draftlab that is built: statistics of measured and
// predicted, each analytical model's predictions and errors (draftlab::study does the work; the
// models and their cost come from the catalogue). Options and calls.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "command.hpp"
#include "model_catalogue.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/models/predict_table.hpp"
#include "draftlab/models/registry.hpp"
#include "draftlab/report/gui.hpp"
#include "draftlab/stats/measured.hpp"
#include "draftlab/study/study.hpp"

namespace draftlab::app {

namespace {

namespace fs = std::filesystem;

struct EstimateOnly {};  // --estimate-cost: the cost said, nothing run

// Each analytical model of the catalogue predicts every run, and a simulation model too when
// --model names it; predictions go to predicted_NAME.csv.
std::vector<study::ScoredModel> predict_with_each_model(const QCommandLineParser& p,
                                                        const stats::MeasuredDataset& measured, const fs::path& out_dir) {
  const auto treatments = study::treatments_of(measured);
  std::vector<study::ScoredModel> scored;
  const auto registry = model_catalogue(p);
  const std::string asked = p.isSet("model") ? to_std(p.value("model")) : "";
  if (!asked.empty()) (void)registry.entry(asked);  // an unknown name is bad input before any work
  for (const auto& entry : registry.entries()) {
    if (!entry.factory || entry.name == "analytical") continue;  // "analytical" is an alias of mckyes
    if (entry.inputs.simulation && entry.name != asked) continue;  // hours, not microseconds: only when asked
    const SelectedModel selected = select_model(p, entry.name, "study", entry.name == asked ? stderr : nullptr);
    if (!announce_cost(selected, treatments, "study")) throw EstimateOnly{};
    const auto rows = models::predict_table(*selected.model, treatments, entry.name == asked ? selected.soil : Soil{});
    report_cache_use(selected, "study");
    scored.push_back(study::write_and_score(entry.name, *selected.model, rows, measured, out_dir));
  }
  if (measured.has_predictions()) {
    std::vector<double> predicted;
    for (const auto& run : measured.runs) predicted.push_back(*run.predicted_kN_per_cm);
    scored.push_back(study::score("file's predicted_kN_per_cm (thesis: EDEM)", measured, predicted));
  }
  return scored;
}

}  // namespace

int cmd_study(const QStringList& args) {
  QCommandLineParser p;
  p.addOption({"measured",
               "measured dataset (DESIGN.md layout); default the thesis's Appendix B "
               "(thesis_appendix_b_specific_draft.csv in share/draftlab/thesis, or $DRAFTLAB_DATA_DIR)",
               "FILE"});
  p.addOption({"attained",
               "attained depths (rake_deg,nominal_depth_cm,attained_depth_cm) for the closed loop; default the "
               "thesis's (thesis_attained_depth.csv)",
               "FILE"});
  p.addOption({"out", "folder for the results (created)", "DIR"});
  add_model_options(p, "");  // --model NAME: also scored (the DEM only when named) and the loop's model
  int status = 0;
  if (!parse_or_exit(p, args,
                     "The study end to end: statistics of the measured (and predicted) specific draft as the "
                     "thesis's SPSS tables, every analytical model's prediction of each run and its error, and the side-by-side HTML reports (analytical model; the file's own predicted column when it has one), and the closed loop on both. "
                     "The DEM is run only when --model dem names it.",
                     status))
    return status;
  return guarded("study", [&] {
    const fs::path out_dir = to_std(required_value(p, "out"));
    const auto measured = csv::read_file(p.isSet("measured") ? to_std(p.value("measured"))
                                                             : data_file("thesis_appendix_b_specific_draft.csv", "measured"));
    const std::string attained =
        p.isSet("attained") ? to_std(p.value("attained")) : data_file("thesis_attained_depth.csv", "attained");
    const auto data = stats::read_measured_dataset(measured);
    const auto analysis = stats::analyse_measured(data);
    const stats::MeasuredDataset measured_set = stats::measured_dataset(measured);
    fs::create_directories(out_dir);
    std::vector<study::ScoredModel> scored;
    try {
      scored = predict_with_each_model(p, measured_set, out_dir);
    } catch (const EstimateOnly&) {
      return 0;
    }
    const std::string stats_text = stats::to_text(analysis);
    write_file_replacing(out_dir / "stats.txt", stats_text);
    write_file_replacing(out_dir / "stats.json", stats::to_json(analysis));
    const std::string errors = study::errors_table(scored);
    write_file_replacing(out_dir / "model_errors.csv", errors);

    report::GuiSession gui;
    std::vector<fs::path> reports;
    reports.push_back(study::write_report(
        measured_set, out_dir / ("predicted_" + std::string(models::kDefaultAnalyticalModel) + ".csv"),
        out_dir / "report_analytical"));
    if (measured.column(stats::kPredictedColumn))
      reports.push_back(study::write_report(measured_set, measured.file, out_dir / "report_file_predicted"));

    std::printf("draftlab study: %zu runs from %s\n\n%s\n", analysis.n, measured.file.c_str(), stats_text.c_str());
    std::printf("Measured against predicted, specific draft (kN/cm), no fitting:\n%s\n", errors.c_str());
    std::printf("Written to %s: stats.txt, stats.json, model_errors.csv, predicted_MODEL.csv\n",
                out_dir.string().c_str());
    for (const auto& r : reports) std::printf("Report: %s\n", r.string().c_str());

    // The closed loop, with the attained depths of the embedded study (thesis Table 5.16).
    stats::MeasuredDataset loop_data = measured_set;
    stats::join_attained_depths(loop_data, csv::read_file(attained));
    std::printf("\n");
    if (p.isSet("model") && select_model(p, to_std(p.value("model")), "study", nullptr).inputs.simulation) {
      // Its predictions were written above (cached); the loop extends that table.
      const std::string name = to_std(p.value("model"));
      stats::MeasuredDataset dem_data = loop_data;
      stats::join_predictions(dem_data, csv::read_file((out_dir / ("predicted_" + name + ".csv")).string()));
      std::printf("%s\n", study::write_loop(dem_data, *loop::table_baseline(dem_data, name), out_dir, name).c_str());
    } else {
      const SelectedModel m =
          select_model(p, p.isSet("model") ? to_std(p.value("model")) : models::kDefaultAnalyticalModel, "study", nullptr);
      std::printf("%s\n", study::write_loop(loop_data, *loop::model_baseline(m.model, m.soil, loop_data), out_dir,
                                             p.isSet("model") ? m.name : "analytical")
                              .c_str());
    }
    if (loop_data.has_predictions())
      std::printf("%s\n", study::write_loop(loop_data, *loop::table_baseline(loop_data, "file_predicted"), out_dir,
                                             "file_predicted")
                              .c_str());
    std::printf("Closed-loop results: %s/loop_*.json and loop_*/index.html\n", out_dir.string().c_str());
    return 0;
  });
}

}  // namespace draftlab::app
