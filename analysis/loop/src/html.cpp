#include "draftlab/loop/html.hpp"

#include <cmath>
#include <cstdio>
#include <map>

#include "draftlab/report/html.hpp"
#include "draftlab/report/number.hpp"
#include "draftlab/report/plot.hpp"

namespace draftlab::loop {

namespace {

using report::fixed;
using report::signed_fixed;
using report::significant;

std::vector<std::string> metric_row(const std::string& label, const Metrics& m) {
  return {label, fixed(m.rmse, 4), fixed(m.mae, 4), signed_fixed(m.bias, 4), fixed(m.r2, 4), fixed(m.cv_rmse, 4), fixed(m.cv_r2, 4)};
}

// Residuals of one stage against x, one series per block.
report::Plot residual_plot(const std::string& title, const std::string& x_label, const stats::MeasuredDataset& data,
                           const std::vector<double>& x, const std::vector<double>& residual) {
  report::Plot plot;
  plot.title = title;
  plot.x.label = x_label;
  plot.y.label = "residual, measured - predicted (kN/cm)";
  plot.references.push_back({"", 0.0, 0.0});
  std::map<int, report::Series> by_block;
  for (std::size_t i = 0; i < data.runs.size(); ++i) {
    const int b = data.runs[i].treatment.block;
    auto& s = by_block[b];
    if (s.label.empty()) {
      s.label = b == 0 ? "runs" : "block " + std::to_string(b);
      s.colour = report::palette(by_block.size() - 1);
    }
    s.x.push_back(x[i]);
    s.y.push_back(residual[i]);
  }
  for (auto& [b, s] : by_block) plot.series.push_back(std::move(s));
  plot.legend = report::LegendPlace::outside_right;
  return plot;
}

}  // namespace

std::filesystem::path write_html(const LoopResult& r, const stats::MeasuredDataset& data, const std::filesystem::path& dir) {
  report::Page page("draftlab loop: " + r.model);
  page.paragraph(std::to_string(r.n_runs) + " runs of " + data.file + "; cross-validation: " + r.cross_validation +
                 ". Residual = measured - predicted (kN/cm); every fit uses the Huber loss, outliers are reported, "
                 "not removed.");

  report::Table errors;
  errors.caption = "Errors at each stage (in sample and cross-validated)";
  errors.header = {"stage", "RMSE", "MAE", "bias", "R^2", "CV RMSE", "CV R^2"};
  errors.numeric = {false, true, true, true, true, true, true};
  errors.rows.push_back(metric_row("before (model as given)", r.before.metrics));
  if (r.calibrated) errors.rows.push_back(metric_row("calibrated", r.calibrated->metrics));
  for (const auto& e : r.effects) errors.rows.push_back(metric_row("+ " + e.name, e.after));
  page.table(errors);
  if (r.calibrated) {
    std::string text = "Calibration: " + r.calibration_meaning + ":";
    for (const auto& p : r.calibrated->calibration)
      text += " " + p.name + " = " + significant(p.value, 4) + " ± " + significant(p.standard_error, 2) + " " + p.unit + ";";
    page.paragraph(text);
  }

  report::Table added;
  added.caption = "Effects added";
  added.header = {"effect", "parameters (final joint fit, ± 1 se)", "CV RMSE before", "CV RMSE after", "p"};
  added.numeric = {false, false, true, true, true};
  for (const auto& e : r.effects) {
    std::string params;
    for (const auto& p : e.parameters)
      params += p.name + " = " + significant(p.value, 4) + " ± " + significant(p.standard_error, 2) + " " + p.unit + "; ";
    added.rows.push_back({e.name, params, fixed(e.cv_rmse_before, 4), fixed(e.cv_rmse_after, 4), significant(e.p, 3)});
  }
  if (added.rows.empty()) added.note = "None: no effect lowered the cross-validated error enough to pay.";
  page.table(added);
  for (const auto& e : r.effects) page.paragraph(e.name + ": " + e.meaning + ". Signature: " + e.signature + ". Extends the model: " + e.extension + ".");

  report::Table rejected;
  rejected.caption = "Effects rejected";
  rejected.header = {"effect", "reason"};
  for (const auto& x : r.rejected) rejected.rows.push_back({x.name, x.reason});
  page.table(rejected);
  if (r.unexplained) {
    page.paragraph(r.unexplained->reason + ".");
    report::Table cells;
    cells.caption = "Residual (measured - predicted) per treatment, kN/cm";
    cells.header = {"speed km/h", "rake deg", "depth cm", "runs", "mean", "sd"};
    for (const auto& c : r.unexplained->residuals)
      cells.rows.push_back({significant(c.speed_kph), significant(c.rake_deg), significant(c.depth_cm),
                            std::to_string(c.runs), signed_fixed(c.mean_kN_per_cm, 4), fixed(c.sd_kN_per_cm, 4)});
    page.table(cells);
  }

  std::vector<std::pair<std::string, const Stage*>> stages = {{"before", &r.before}};
  if (r.calibrated) stages.emplace_back("calibrated", &*r.calibrated);
  for (std::size_t k = 0; k < r.steps.size(); ++k) stages.emplace_back("step " + std::to_string(k + 1) + " (+ " + r.effects[k].name + ")", &r.steps[k]);

  std::vector<double> depth, order;
  for (std::size_t i = 0; i < data.runs.size(); ++i) {
    depth.push_back(data.runs[i].treatment.depth_cm);
    order.push_back(data.has_run_order() ? *data.runs[i].run_order : static_cast<double>(i + 1));
  }
  int index = 0;
  for (const auto& [label, stage] : stages) {
    page.heading("Residuals: " + label, 3);
    const auto res = residuals(data, stage->predicted);
    const std::string stem = "stage" + std::to_string(index++);
    page.figure({stem + "_predicted", "Residual against prediction, " + label,
                 residual_plot(label, "predicted (kN/cm)", data, stage->predicted, res)});
    page.figure({stem + "_depth", "Residual against nominal depth, " + label,
                 residual_plot(label, "nominal depth (cm)", data, depth, res)});
    page.figure({stem + "_order", "Residual against " + std::string(data.has_run_order() ? "run order" : "row in file") + ", " + label,
                 residual_plot(label, data.has_run_order() ? "run order" : "row in file", data, order, res)});
  }
  return page.write(dir);
}

}  // namespace draftlab::loop
