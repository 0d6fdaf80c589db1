#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include "command.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/models/predict_table.hpp"
#include "draftlab/models/registry.hpp"
#include "draftlab/models/soil_file.hpp"
#include "draftlab/scenario/dem_model.hpp"
#include "draftlab/stats/replicate_noise.hpp"

namespace draftlab::app {

namespace {

// Every model `predict` can name. The DEM scenario registers "dem" here over its placeholder.
models::ModelRegistry prediction_models() { return models::analytical_models(); }

// The DEM's options (the analytical models ignore them).
scenario::DemModelOptions dem_options(const QCommandLineParser& p) {
  scenario::DemModelOptions o;
  o.fidelity = to_std(p.value("fidelity"));
  if (p.isSet("calibration")) o.calibration = to_std(p.value("calibration"));
  o.cache_dir = to_std(p.value("cache"));
  if (p.isSet("vtk")) o.vtk_dir = to_std(p.value("vtk"));
  if (p.isSet("tine-stl")) o.tine_stl = to_std(p.value("tine-stl"));
  if (p.isSet("beds")) o.beds = static_cast<int>(number_value(p, "beds"));
  o.threads = static_cast<int>(number_value(p, "threads"));
  o.progress = isatty(fileno(stderr)) ? stderr : nullptr;
  o.notes = stderr;
  o.engine_version = DRAFTLAB_VERSION;
  return o;
}

void print_score(std::FILE* to, const std::string& model, const csv::Table& table, const std::string& column,
                 const std::vector<models::PredictedRow>& rows) {
  const auto col = table.require_column(column);
  std::vector<double> measured;
  std::vector<double> predicted;
  std::vector<std::string> treatment;  // the runs of one treatment (the blocks) are replicates
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (table.cell(r, col).empty()) continue;
    measured.push_back(table.number(r, col));
    predicted.push_back(
        units::specific_draft_kN_per_cm(rows[r].prediction.draft_kN, rows[r].treatment.width_cm));
    treatment.push_back(stats::replicate_key(rows[r].treatment));
  }
  if (measured.empty()) throw InputError({table.file, std::nullopt, column}, "no values to score against");
  const auto s = models::summarise_errors(measured, predicted);
  // The scatter of the runs about their treatment means, which no prediction made once per
  // treatment gets under, and the prediction's own miss (stats/replicate_noise.hpp).
  const std::string replicates =
      stats::replicate_report_text(stats::replicate_report(measured, predicted, treatment));
  std::fprintf(
      to, "model=%s n=%zu rmse_kN_per_cm=%.4f mae_kN_per_cm=%.4f bias_kN_per_cm=%.4f r_squared=%.4f r=%.4f%s%s\n",
      model.c_str(), s.n, s.rmse, s.mae, s.bias, s.r_squared, s.correlation, replicates.empty() ? "" : " ",
      replicates.c_str());
}

}  // namespace

int cmd_predict(const QStringList& args) {
  const auto registry = prediction_models();
  QCommandLineParser p;
  p.addOption({"model",
               QString::fromStdString("model: " + registry.names() +
                                      " (default analytical = " + models::kDefaultAnalyticalModel + ")"),
               "name", "analytical"});
  p.addOption({"treatments",
               "CSV with the treatment columns block,speed_kph,rake_deg,depth_cm "
               "(block, width_cm, attained_depth_cm optional; other columns ignored)",
               "file"});
  p.addOption({"out", "output CSV, '-' for standard output", "file"});
  p.addOption({"soil", "soil parameters as key,value CSV (README); default the thesis's Table 5.1", "file"});
  p.addOption({"width-cm", "tool width for rows without width_cm (default 5, the thesis tine)", "cm", "5"});
  p.addOption({"power-delivery-efficiency",
               "drawbar / PTO power of the tractor (default 0.72: 2WD on firm soil, ASAE D497)", "ratio",
               "0.72"});
  p.addOption({"tractor-pto-kW", "tractor PTO power; adds the column tractor_share", "kW"});
  p.addOption({"score-against",
               "a column of measured kN/cm in the treatments file: print RMSE, MAE, bias, R^2", "column"});
  p.addOption({"list-models", "list the models and exit"});
  p.addOption({"fidelity", "dem: fast (coarse, quick) or thesis (the thesis's bin and particles)", "name", "fast"});
  p.addOption({"calibration", "dem: calibration file from `draftlab calibrate repose` (default thesis Table 5.10)",
               "file"});
  p.addOption({"cache", "dem: folder of cached beds and results (a rerun resumes from it)", "dir", "dem-cache"});
  p.addOption({"vtk", "dem: write ParaView frames of each treatment under this folder", "dir"});
  p.addOption({"tine-stl",
               "dem: any tine as a closed STL surface in metres (tip at the origin, travel +x, z up, "
               "mid-plane y = 0)",
               "file"});
  p.addOption({"threads", "dem: OpenMP threads (0: the default)", "n", "0"});
  p.addOption({"beds", "dem: beds per treatment, the draft their mean (default: the preset's; fast 2)", "n"});
  int status = 0;
  if (!parse_or_exit(
          p, args,
          "Predict the draft of each treatment with an analytical model (McKyes-Ali, Godwin-O'Dogherty, "
          "ASABE D497) or the DEM tine in a soil bin (--model dem), with drawbar power, tractor power and "
          "energy per hectare.",
          status))
    return status;
  return guarded("predict", [&] {
    auto models_now = registry;
    models_now.add("dem", "discrete element model of the tine in a soil bin (dem/scenario)",
                   [&] { return std::make_unique<scenario::DemDraftModel>(dem_options(p)); });
    if (p.isSet("list-models")) {
      for (const auto& e : models_now.entries())
        std::printf("%-18s %s%s\n", e.name.c_str(), e.summary.c_str(), e.factory ? "" : " [not available]");
      return 0;
    }
    const auto model = models_now.make(to_std(p.value("model")));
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
    const Soil soil = p.isSet("soil") ? models::read_soil_file(to_std(p.value("soil"))) : Soil{};
    const auto table = csv::read_file(treatments_path);
    const auto treatments = csv::read_treatments(table, width_cm);
    if (const auto* dem = dynamic_cast<const scenario::DemDraftModel*>(model.get())) {
      std::set<std::string> distinct;
      for (const auto& t : treatments)
        distinct.insert(treatment_key(t, true) + "@" + std::to_string(t.working_depth_cm()));
      dem->expect(static_cast<int>(distinct.size()));
      // Every row checked before the first bed is made, its file and line named.
      for (std::size_t r = 0; r < treatments.size(); ++r) {
        try {
          dem->check(treatments[r]);
        } catch (const InputError& e) {
          const std::string prefix = format_input_error(e.where(), "");
          const std::string message = std::string(e.what()).substr(prefix.size());
          throw InputError({table.file, table.row_lines.at(r), e.where().field}, message);
        }
      }
    }
    const auto rows = models::predict_table(*model, treatments, soil);
    if (const auto* dem = dynamic_cast<const scenario::DemDraftModel*>(model.get()))
      std::fprintf(stderr, "%s[dem] %s\n", isatty(fileno(stderr)) ? "\r\x1b[K" : "", dem->summary().c_str());

    // Everything is computed before the output is touched, so bad input leaves it as it was.
    std::ostringstream text;
    models::write_predictions_csv(text, model->name(), rows, power);
    if (out_path == "-") {
      std::fputs(text.str().c_str(), stdout);
    } else {
      std::ofstream out(out_path, std::ios::binary | std::ios::trunc);
      if (!out) throw std::runtime_error("cannot write " + out_path);
      out << text.str();
      if (!out.flush()) throw std::runtime_error("cannot write " + out_path);
    }
    if (p.isSet("score-against"))
      print_score(out_path == "-" ? stderr : stdout, model->name(), table, to_std(p.value("score-against")),
                  rows);
    return 0;
  });
}

}  // namespace draftlab::app
