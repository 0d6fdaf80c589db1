#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "command.hpp"
#include "model_catalogue.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/loop/html.hpp"
#include "draftlab/loop/loop.hpp"
#include "draftlab/report/gui.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/models/predict_table.hpp"

namespace draftlab::app {

namespace {

// Writes beside the target and renames over it, so a failed run leaves an old file as it was.
void write_atomically(const std::string& path, const std::string& text, const std::string& option) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError({path, std::nullopt, option}, "cannot write the file");
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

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
  if (r.unexplained) {
    std::printf("%s\nresidual (measured - predicted) per treatment, kN/cm:\n  speed_kph rake_deg depth_cm runs mean     sd\n",
                r.unexplained->reason.c_str());
    for (const auto& c : r.unexplained->residuals)
      std::printf("  %9g %8g %8g %4zu %+.4f  %.4f\n", c.speed_kph, c.rake_deg, c.depth_cm, c.runs, c.mean_kN_per_cm,
                  c.sd_kN_per_cm);
  }
}

}  // namespace

int cmd_loop(const QStringList& args) {
  QCommandLineParser p;
  p.addOption({"measured", "measured dataset (block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm, other columns)", "FILE"});
  add_model_options(p, "");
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
      const SelectedModel m = select_model(p, to_std(p.value("model")), "loop");
      if (m.inputs.simulation) {
        // A simulation cannot be re-run at every evaluation of every fit: each treatment is
        // simulated once (cached) and the loop extends that table; the model ignores the Soil,
        // so its calibration is a strength scale on the predictions.
        std::vector<Treatment> nominal;
        for (const auto& run : data.runs) nominal.push_back(run.treatment);
        if (!announce_cost(m, nominal, "loop")) return 0;
        const auto rows = models::predict_table(*m.model, nominal, m.soil);
        report_cache_use(m, "loop");
        for (std::size_t i = 0; i < rows.size(); ++i)
          data.runs[i].predicted_kN_per_cm =
              units::specific_draft_kN_per_cm(rows[i].prediction.draft_kN, rows[i].treatment.width_cm);
        std::fprintf(stderr,
                     "draftlab loop: %s reads no Soil (%s): its calibration here is one strength_scale on its "
                     "predictions\n",
                     m.name.c_str(), m.inputs.other.c_str());
        baseline = loop::table_baseline(data, m.name);
      } else {
        baseline = loop::model_baseline(m.model, m.soil, data);
      }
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
    write_atomically(json_path, loop::to_json(result, data), "--json");
    if (p.isSet("html")) {
      const report::GuiSession gui;
      loop::write_html(result, data, to_std(p.value("html")));
    }
    print_summary(result);
    return 0;
  });
}

}  // namespace draftlab::app
