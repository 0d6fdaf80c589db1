#include "draftlab/study/study.hpp"

#include <cstdio>
#include <sstream>

#include "draftlab/compare/compare.hpp"
#include "draftlab/compare/report_page.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/loop/html.hpp"
#include "draftlab/loop/loop.hpp"

namespace draftlab::study {

namespace fs = std::filesystem;

std::vector<Treatment> treatments_of(const stats::MeasuredDataset& measured) {
  std::vector<Treatment> out;
  out.reserve(measured.runs.size());
  for (const auto& run : measured.runs) {
    Treatment t = run.treatment;
    t.attained_depth_cm = run.attained_depth_cm;
    out.push_back(t);
  }
  return out;
}

ScoredModel score(const std::string& name, const stats::MeasuredDataset& measured,
                  const std::vector<double>& predicted_kN_per_cm) {
  std::vector<double> observed;
  std::vector<std::string> treatment_keys;
  for (const auto& t : treatments_of(measured)) treatment_keys.push_back(stats::replicate_key(t));
  for (const auto& run : measured.runs) observed.push_back(run.measured_kN_per_cm);
  return {name, models::summarise_errors(observed, predicted_kN_per_cm),
          stats::replicate_report(observed, predicted_kN_per_cm, treatment_keys)};
}

ScoredModel write_and_score(const std::string& name, const DraftModel& model,
                            const std::vector<models::PredictedRow>& rows, const stats::MeasuredDataset& measured,
                            const fs::path& out_dir) {
  std::ostringstream csv_text;
  models::write_predictions_csv(csv_text, model.name(), rows, models::PowerAssumptions{});
  write_file_replacing(out_dir / ("predicted_" + name + ".csv"), csv_text.str());
  std::vector<double> predicted;
  for (const auto& row : rows)
    predicted.push_back(units::specific_draft_kN_per_cm(row.prediction.draft_kN, row.treatment.width_cm));
  return score(name, measured, predicted);
}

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

fs::path write_report(const stats::MeasuredDataset& measured, const fs::path& predictions, const fs::path& dir) {
  const auto comparison = compare::join(measured, stats::read_prediction_table(predictions.string()));
  return compare::build_report(comparison).write(dir);
}

std::string write_loop(const stats::MeasuredDataset& data, const loop::Baseline& baseline, const fs::path& out_dir,
                       const std::string& name) {
  const auto result = loop::run_loop(data, baseline, loop::LoopOptions{});
  write_file_replacing(out_dir / ("loop_" + name + ".json"), loop::to_json(result, data));
  loop::write_html(result, data, (out_dir / ("loop_" + name)).string());
  char text[160];
  std::snprintf(text, sizeof text, "Closed loop, %s: cv_rmse %.4f -> %.4f kN/cm;", name.c_str(),
                result.before.metrics.cv_rmse, result.after.metrics.cv_rmse);
  std::string line = text;
  for (const auto& e : result.effects) line += " + " + e.name;
  if (result.effects.empty()) line += " no effect added";
  return line;
}

}  // namespace draftlab::study
