
#include <cstdio>
#include <fstream>
#include <memory>
#include <map>
#include <sstream>

#include "command.hpp"
#include "model_catalogue.hpp"
#include "ranks.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/models/predict_table.hpp"
#include "draftlab/stats/replicate_noise.hpp"

namespace draftlab::app {

namespace {

void print_score(std::FILE* to, const std::string& model, const csv::Table& table, const std::string& column,
                 const std::vector<models::PredictedRow>& rows) {
  const auto col = table.require_column(column);
  std::vector<double> measured;
  std::vector<double> predicted;
  std::vector<std::string> treatment;  // the runs of one treatment (the blocks) are replicates
  std::size_t not_ready = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (table.cell(r, col).empty()) continue;
    if (rows[r].not_ready) {
      ++not_ready;  // no figure to score
      continue;
    }
    measured.push_back(table.number(r, col));
    predicted.push_back(
        units::specific_draft_kN_per_cm(rows[r].prediction.draft_kN, rows[r].treatment.width_cm));
    treatment.push_back(stats::replicate_key(rows[r].treatment));
  }
  if (measured.empty()) {
    if (not_ready) {
      std::fprintf(to, "model=%s n=0: no run has a prediction to score (%zu not ready)\n", model.c_str(), not_ready);
      return;
    }
    throw InputError({table.file, std::nullopt, column}, "no values to score against");
  }
  const auto s = models::summarise_errors(measured, predicted);
  // The scatter of the runs about their treatment means, which no prediction made once per
  // treatment gets under, and the prediction's own miss (stats/replicate_noise.hpp).
  const std::string replicates =
      stats::replicate_report_text(stats::replicate_report(measured, predicted, treatment));
  std::fprintf(
      to, "model=%s n=%zu rmse_kN_per_cm=%.4f mae_kN_per_cm=%.4f bias_kN_per_cm=%.4f r_squared=%.4f r=%.4f%s%s%s\n",
      model.c_str(), s.n, s.rmse, s.mae, s.bias, s.r_squared, s.correlation, replicates.empty() ? "" : " ",
      replicates.c_str(), not_ready ? (" not_ready_runs=" + std::to_string(not_ready)).c_str() : "");
}

}  // namespace

int cmd_predict(const QStringList& args) {
  QCommandLineParser p;
  add_model_options(p, "analytical", true);
  p.addOption({"treatments",
               "CSV with the treatment columns block,speed_kph,rake_deg,depth_cm "
               "(block, width_cm, attained_depth_cm optional; other columns ignored)",
               "file"});
  p.addOption({"out", "output CSV, '-' for standard output", "file"});
  p.addOption({"width-cm", "tool width for rows without width_cm (default 5, the thesis tine)", "cm", "5"});
  p.addOption({"power-delivery-efficiency",
               "drawbar / PTO power of the tractor (default 0.72: 2WD on firm soil, ASAE D497)", "ratio",
               "0.72"});
  p.addOption({"tractor-pto-kW", "tractor PTO power; adds the column tractor_share", "kW"});
  p.addOption({"score-against",
               "a column of measured kN/cm in the treatments file: print RMSE, MAE, bias, R^2", "column"});
  p.addOption({"list-models", "list the models and exit"});
  int status = 0;
  if (!parse_or_exit(
          p, args,
          "Predict the draft of each treatment with an analytical model (McKyes-Ali, Godwin-O'Dogherty, "
          "ASABE D497) or the DEM tine in a soil bin (--model dem), with drawbar power, tractor power and "
          "energy per hectare.",
          status))
    return status;
  return guarded("predict", [&] {
    if (p.isSet("list-models")) {
      const auto catalogue = model_catalogue(p);
      for (const auto& e : catalogue.entries())
        std::printf("%-18s %s%s\n", e.name.c_str(), e.summary.c_str(), e.factory ? "" : " [not available]");
      return 0;
    }
    const SelectedModel selected = select_model(p, to_std(p.value("model")), "predict", rank0_stderr());
    const auto& model = selected.model;
    const std::string treatments_path = to_std(required_value(p, "treatments"));
    const std::string out_path = to_std(required_value(p, "out"));
    const double width_cm = number_value(p, "width-cm");
    if (!(width_cm > 0.0)) throw InputError({"", std::nullopt, "--width-cm"}, "must be a positive width");
    models::PowerAssumptions power;
    power.power_delivery_efficiency = number_value(p, "power-delivery-efficiency");
    if (!(power.power_delivery_efficiency > 0.0 && power.power_delivery_efficiency <= 1.0))
      throw InputError({"", std::nullopt, "--power-delivery-efficiency"}, "must be in (0, 1]");
    if (p.isSet("tractor-pto-kW")) {
      power.tractor_pto_kW = number_value(p, "tractor-pto-kW");
      if (!(*power.tractor_pto_kW > 0.0))
        throw InputError({"", std::nullopt, "--tractor-pto-kW"}, "must be positive");
    }
    const Soil& soil = selected.soil;
    const auto table = csv::read_file(treatments_path);
    const auto treatments = csv::read_treatments(table, width_cm);
    if (!announce_cost(selected, treatments, "predict", rank0_stderr())) return 0;
    if (selected.dem) {
      // Every row checked before the first bed is made, its file and line named.
      for (std::size_t r = 0; r < treatments.size(); ++r) {
        try {
          selected.dem->check(treatments[r]);
        } catch (const InputError& e) {
          const std::string prefix = format_input_error(e.where(), "");
          const std::string message = std::string(e.what()).substr(prefix.size());
          throw InputError({table.file, table.row_lines.at(r), e.where().field}, message);
        }
      }
    }
    // With several ranks, each simulates its share into the cache; rank 0 writes the output.
    DemShare shared(selected, "predict");
    if (!shared.run(treatments, soil)) return 0;
    // A treatment the DEM could not bring to a steady draft is a row that says so; the study goes on.
    const auto rows = models::predict_table(*model, treatments, soil, true);
    shared.report();

    // Everything is computed before the output is touched, so bad input leaves it as it was.
    std::ostringstream text;
    models::write_predictions_csv(text, model->name(), rows, power);
    if (out_path == "-") {
      std::fputs(text.str().c_str(), stdout);
    } else {
      write_file_replacing(out_path, text.str(), "--out");
    }
    if (p.isSet("score-against"))
      print_score(out_path == "-" ? stderr : stdout, model->name(), table, to_std(p.value("score-against")),
                  rows);
    // Written whole, and still a failure: some treatments have no prediction (exit 1, each named
    // once, whatever its blocks).
    std::map<std::string, std::string> not_ready;
    for (const auto& r : rows)
      if (r.not_ready) not_ready.emplace(stats::replicate_key(r.treatment), *r.not_ready);
    if (!not_ready.empty()) {
      std::fprintf(stderr, "draftlab predict: %zu treatment%s not ready (no prediction in its rows, the reason in not_ready):\n",
                   not_ready.size(), not_ready.size() == 1 ? "" : "s");
      for (const auto& [treatment, why] : not_ready) std::fprintf(stderr, "  %s\n", why.c_str());
      return 1;
    }
    return 0;
  });
}

}  // namespace draftlab::app
