#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "command.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/loop/html.hpp"
#include "draftlab/loop/loop.hpp"
#include "draftlab/models/registry.hpp"
#include "draftlab/models/soil_file.hpp"
#include "draftlab/report/gui.hpp"

namespace draftlab::app {

namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s + ",") {
    if (c == ',' || c == ' ') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  return out;
}

void print_summary(const loop::LoopResult& r) {
  auto line = [](const char* label, const loop::Metrics& m) {
    std::printf("%-11s rmse %.4f  mae %.4f  bias %+.4f  r2 %.4f  cv_rmse %.4f kN/cm\n", label, m.rmse, m.mae, m.bias,
                m.r2, m.cv_rmse);
  };
  std::printf("model %s, %zu runs, cross-validation: %s\n", r.model.c_str(), r.n_runs, r.cross_validation.c_str());
  line("before", r.before.metrics);
  if (r.calibrated) {
    line("calibrated", r.calibrated->metrics);
    for (const auto& p : r.calibrated->calibration)
      std::printf("  %s = %.4g +- %.2g %s\n", p.name.c_str(), p.value, p.standard_error, p.unit.c_str());
  }
  for (const auto& e : r.effects) {
    std::printf("+ %s (p = %.3g, cv_rmse %.4f -> %.4f):", e.name.c_str(), e.p, e.cv_rmse_before, e.cv_rmse_after);
    for (const auto& p : e.parameters) std::printf(" %s = %.4g +- %.2g", p.name.c_str(), p.value, p.standard_error);
    std::printf("\n");
  }
  line("after", r.after.metrics);
  for (const auto& x : r.rejected) std::printf("- %s: %s\n", x.name.c_str(), x.reason.c_str());
}

}  // namespace

int cmd_loop(const QStringList& args) {
  QCommandLineParser p;
  p.addOption({"measured", "measured dataset (block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm, other columns)", "FILE"});
  p.addOption({"model", "the model to extend: " + QString::fromStdString(models::analytical_models().names()), "NAME"});
  p.addOption({"soil", "the model's declared soil, key,value CSV (default: the thesis's site, Table 5.1)", "FILE"});
  p.addOption({"predicted",
               "predictions to extend: a CSV with the treatment columns and predicted_kN_per_cm (the measured file "
               "itself to use its own predicted_kN_per_cm column)",
               "FILE"});
  p.addOption({"attained", "side table of attained depths (rake_deg,nominal_depth_cm,attained_depth_cm)", "FILE"});
  p.addOption({"json", "write the result as JSON to FILE", "FILE"});
  p.addOption({"html", "write an HTML page with the residual plots into DIR", "DIR"});
  p.addOption({"no-calibration", "skip the calibration stage (the model's soil strength as given)"});
  p.addOption({"effects", "only try these effects (comma-separated names)", "LIST"});
  int status = 0;
  if (!parse_or_exit(p, args,
                     "Closed loop: residuals of a model against measured draft, the model's soil strength "
                     "recalibrated, then effects the model lacks (attained_depth, soil_layer, spatial_strength, "
                     "tool_adhesion, speed_inertia, instrument_drift) added while they lower the cross-validated "
                     "error; errors before and after.",
                     status))
    return status;
  return guarded("loop", [&] {
    const std::string measured_path = to_std(required_value(p, "measured"));
    const std::string json_path = to_std(required_value(p, "json"));
    if (p.isSet("predicted") == p.isSet("model"))
      throw InputError({"", std::nullopt, "--model"}, "give either --model NAME or --predicted FILE");
    loop::Dataset data = loop::read_measured(measured_path);
    if (p.isSet("attained")) loop::join_attained_depths(data, csv::read_file(to_std(p.value("attained"))));

    std::unique_ptr<loop::Baseline> baseline;
    if (p.isSet("model")) {
      const Soil soil = p.isSet("soil") ? models::read_soil_file(to_std(p.value("soil"))) : Soil{};
      std::shared_ptr<const DraftModel> model = models::make_model(to_std(p.value("model")));
      baseline = loop::model_baseline(model, soil, data);
    } else {
      const std::string predicted_path = to_std(p.value("predicted"));
      std::error_code ec;
      if (!std::filesystem::equivalent(predicted_path, measured_path, ec))
        loop::join_predictions(data, csv::read_file(predicted_path));
      else if (!data.has_predictions())
        throw InputError({measured_path, std::nullopt, "predicted_kN_per_cm"},
                         "the file has no predicted_kN_per_cm column to extend");
      baseline = loop::table_baseline(data, std::filesystem::path(predicted_path).filename().string());
    }

    loop::LoopOptions options;
    options.calibrate = !p.isSet("no-calibration");
    if (p.isSet("effects")) {
      options.effects = split_list(to_std(p.value("effects")));
      const auto known = loop::effect_names();
      for (const auto& e : options.effects)
        if (std::find(known.begin(), known.end(), e) == known.end())
          throw InputError({"", std::nullopt, "--effects"}, "unknown effect '" + e + "'");
    }
    const auto result = loop::run_loop(data, *baseline, options);
    write_file_replacing(json_path, loop::to_json(result, data), "--json");
    if (p.isSet("html")) {
      const report::GuiSession gui;
      loop::write_html(result, data, to_std(p.value("html")));
    }
    print_summary(result);
    return 0;
  });
}

}  // namespace draftlab::app
