// `draftlab study`: the thesis study end to end on the embedded data (or a measured dataset
// of the same layout), using every part of draftlab that is built: statistics of measured and
// predicted, each analytical model's predictions and errors. It orchestrates the libraries and
// computes nothing of its own.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "command.hpp"
#include "model_catalogue.hpp"
#include "draftlab/compare/compare.hpp"
#include "draftlab/compare/report_page.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/loop/html.hpp"
#include "draftlab/loop/loop.hpp"
#include "draftlab/models/predict_table.hpp"
#include "draftlab/models/registry.hpp"
#include "draftlab/report/gui.hpp"
#include "draftlab/stats/measured.hpp"
#include "draftlab/stats/replicate_noise.hpp"

namespace draftlab::app {

namespace {

namespace fs = std::filesystem;

void write_text(const fs::path& path, const std::string& text) { write_file_replacing(path, text); }

std::vector<double> column_values(const csv::Table& table, const std::string& column) {
  const auto c = table.require_column(column);
  std::vector<double> v;
  v.reserve(table.rows.size());
  for (std::size_t r = 0; r < table.rows.size(); ++r) v.push_back(table.number(r, c));
  return v;
}

struct EstimateOnly {};  // --estimate-cost: the cost said, nothing run

struct ScoredModel {
  std::string name;
  models::ErrorSummary errors;
  stats::ReplicateReport replicates;  // the runs' floor, and the model's lack of fit above it
};

// Each analytical model of the catalogue predicts every run, and a simulation model too when
// --model names it; predictions go to predicted_NAME.csv.
std::vector<ScoredModel> predict_with_each_model(const QCommandLineParser& p, const csv::Table& measured,
                                                 const fs::path& out_dir) {
  const auto treatments = csv::read_treatments(measured);
  const auto observed = column_values(measured, stats::kMeasuredColumn);
  std::vector<std::string> treatment_keys;  // the blocks of one treatment are its replicates
  for (const auto& t : treatments) treatment_keys.push_back(stats::replicate_key(t));
  auto score = [&](const std::string& name, const std::vector<double>& predicted) {
    return ScoredModel{name, models::summarise_errors(observed, predicted),
                       stats::replicate_report(observed, predicted, treatment_keys)};
  };
  std::vector<ScoredModel> scored;
  const auto registry = model_catalogue(p);
  const std::string asked = p.isSet("model") ? to_std(p.value("model")) : "";
  if (!asked.empty()) (void)registry.entry(asked);  // an unknown name is bad input before any work
  for (const auto& entry : registry.entries()) {
    if (!entry.factory || entry.name == "analytical") continue;  // "analytical" is an alias of mckyes
    if (entry.inputs.simulation && entry.name != asked) continue;  // hours, not microseconds: only when asked
    const SelectedModel selected = select_model(p, entry.name, "study", entry.name == asked ? stderr : nullptr);
    const auto& model = selected.model;
    if (!announce_cost(selected, treatments, "study")) throw EstimateOnly{};
    const auto rows = models::predict_table(*model, treatments, entry.name == asked ? selected.soil : Soil{});
    report_cache_use(selected, "study");
    std::ostringstream csv_text;
    models::write_predictions_csv(csv_text, model->name(), rows, models::PowerAssumptions{});
    write_text(out_dir / ("predicted_" + entry.name + ".csv"), csv_text.str());
    std::vector<double> predicted;
    for (const auto& row : rows)
      predicted.push_back(units::specific_draft_kN_per_cm(row.prediction.draft_kN, row.treatment.width_cm));
    scored.push_back(score(entry.name, predicted));
  }
  if (measured.column(stats::kPredictedColumn))
    scored.push_back(score("file's predicted_kN_per_cm (thesis: EDEM)", column_values(measured, stats::kPredictedColumn)));
  return scored;
}

// The side-by-side report of measured against one predictions file, in out_dir/NAME/.
fs::path write_report(const stats::MeasuredDataset& measured, const fs::path& predictions, const fs::path& dir) {
  const auto comparison = compare::join(measured, stats::read_prediction_table(predictions.string()));
  return compare::build_report(comparison).write(dir);
}

// The closed loop on one baseline: residuals, calibration, effects; JSON and HTML in out_dir.
void write_loop(const stats::MeasuredDataset& data, const loop::Baseline& baseline, const fs::path& out_dir,
                const std::string& name) {
  const auto result = loop::run_loop(data, baseline, loop::LoopOptions{});
  write_text(out_dir / ("loop_" + name + ".json"), loop::to_json(result, data));
  loop::write_html(result, data, (out_dir / ("loop_" + name)).string());
  std::printf("Closed loop, %s: cv_rmse %.4f -> %.4f kN/cm;", name.c_str(), result.before.metrics.cv_rmse,
              result.after.metrics.cv_rmse);
  for (const auto& e : result.effects) std::printf(" + %s", e.name.c_str());
  if (result.effects.empty()) std::printf(" no effect added");
  std::printf("\n");
}

// The replicate columns stay empty where the data have no replicated treatment (no floor) or the
// model's prediction varies within a treatment (no split); never a number that does not hold.
std::string errors_table(const std::vector<ScoredModel>& scored) {
  std::string text =
      "model,n,rmse_kN_per_cm,mae_kN_per_cm,bias_kN_per_cm,r_squared,r,replicate_floor_rmse_kN_per_cm,"
      "lack_of_fit_rms_kN_per_cm,lack_of_fit_F,lack_of_fit_df,p_farther,p_closer\n";
  char line[512];
  for (const auto& s : scored) {
    std::snprintf(line, sizeof line, "%s,%zu,%.4f,%.4f,%.4f,%.4f,%.4f,", csv::escape(s.name).c_str(), s.errors.n,
                  s.errors.rmse, s.errors.mae, s.errors.bias, s.errors.r_squared, s.errors.correlation);
    text += line;
    const auto& r = s.replicates;
    if (r.floor) {
      std::snprintf(line, sizeof line, "%.4f", r.floor->floor_rmse);
      text += line;
    }
    if (r.split) {
      std::snprintf(line, sizeof line, ",%.4f,%.4g,%zu:%d,%.3g,%.3g\n", r.split->lack_rms, r.split->f,
                    r.split->floor.treatments, r.split->floor.df_within, r.split->p_farther, r.split->p_closer);
      text += line;
    } else {
      text += ",,,,,\n";
    }
  }
  return text;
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
    fs::create_directories(out_dir);
    std::vector<ScoredModel> scored;
    try {
      scored = predict_with_each_model(p, measured, out_dir);
    } catch (const EstimateOnly&) {
      return 0;
    }
    const std::string stats_text = stats::to_text(analysis);
    write_text(out_dir / "stats.txt", stats_text);
    write_text(out_dir / "stats.json", stats::to_json(analysis));
    const std::string errors = errors_table(scored);
    write_text(out_dir / "model_errors.csv", errors);

    report::GuiSession gui;
    const stats::MeasuredDataset measured_set = stats::measured_dataset(measured);
    std::vector<fs::path> reports;
    reports.push_back(write_report(measured_set, out_dir / ("predicted_" + std::string(models::kDefaultAnalyticalModel) + ".csv"),
                                   out_dir / "report_analytical"));
    if (measured.column(stats::kPredictedColumn))
      reports.push_back(write_report(measured_set, measured.file, out_dir / "report_file_predicted"));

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
      stats::MeasuredDataset dem_data = loop_data;
      stats::join_predictions(dem_data, csv::read_file((out_dir / ("predicted_" + to_std(p.value("model")) + ".csv")).string()));
      write_loop(dem_data, *loop::table_baseline(dem_data, to_std(p.value("model"))), out_dir, to_std(p.value("model")));
    } else {
      const SelectedModel m =
          select_model(p, p.isSet("model") ? to_std(p.value("model")) : models::kDefaultAnalyticalModel, "study", nullptr);
      write_loop(loop_data, *loop::model_baseline(m.model, m.soil, loop_data), out_dir,
                 p.isSet("model") ? m.name : "analytical");
    }
    if (loop_data.has_predictions())
      write_loop(loop_data, *loop::table_baseline(loop_data, "file_predicted"), out_dir, "file_predicted");
    std::printf("Closed-loop results: %s/loop_*.json and loop_*/index.html\n", out_dir.string().c_str());
    return 0;
  });
}

}  // namespace draftlab::app
