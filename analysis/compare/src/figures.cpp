#include "draftlab/compare/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>

#include "draftlab/report/number.hpp"

namespace draftlab::compare {

namespace {

using report::Figure;
using report::Marker;
using report::Plot;
using report::Series;
using report::Stroke;

const char* kDraftLabel = "Specific draft (kN/cm)";

std::string num(double v) { return report::significant(v); }

// "3" -> "3", "2.5" -> "2p5": file names without dots.
std::string file_num(double v) {
  std::string s = num(v);
  std::replace(s.begin(), s.end(), '.', 'p');
  std::replace(s.begin(), s.end(), '-', 'm');
  return s;
}

// A legend entry with no points: shows the marker and the line of a measured/predicted pair.
Series legend_only(std::string label, report::Rgb colour, Marker marker, bool filled, Stroke line) {
  Series s;
  s.label = std::move(label);
  s.colour = colour;
  s.marker = marker;
  s.filled = filled;
  s.line = line;
  return s;
}

struct Grouping {
  std::function<double(const TreatmentSummary&)> panel;  // one figure per value
  std::function<double(const TreatmentSummary&)> group;  // one series per value
  std::function<double(const TreatmentSummary&)> x;
};

// The fitted curve of one series, over the range of its points.
const Trend* find_trend(const std::vector<Trend>* trends, double panel, double group, bool measured) {
  if (!trends) return nullptr;
  for (const auto& t : *trends)
    if (t.panel == panel && t.group == group && t.measured == measured && t.fit) return &t;
  return nullptr;
}

// Measured means and predictions for one panel, a colour per group. With trends, each series
// gets its fitted curve; without, its points are joined (two levels on x: the straight line).
Plot grouped_plot(double panel, const std::vector<const TreatmentSummary*>& cells, const Grouping& g,
                  const std::function<std::string(double)>& group_label, std::size_t colour_offset,
                  const std::vector<Trend>* trends, const std::string& model) {
  std::map<double, std::vector<const TreatmentSummary*>> groups;
  for (const auto* c : cells) groups[g.group(*c)].push_back(c);
  Plot plot;
  plot.legend = report::LegendPlace::outside_right;
  plot.y.label = kDraftLabel;
  std::size_t index = 0;
  double lowest = 0.0;
  for (auto& [value, members] : groups) {
    std::sort(members.begin(), members.end(), [&](auto* a, auto* b) { return g.x(*a) < g.x(*b); });
    const report::Rgb colour = report::palette(colour_offset + index++);
    Series measured, predicted;
    measured.colour = predicted.colour = colour;
    measured.line = Stroke::dashed;
    predicted.line = Stroke::solid;
    measured.marker = Marker::circle;
    predicted.marker = Marker::square;
    predicted.filled = false;
    for (const auto* c : members) {
      measured.x.push_back(g.x(*c));
      measured.y.push_back(c->measured_mean_kN_per_cm);
      measured.y_error.push_back(c->measured_sd_kN_per_cm.value_or(0.0));
      lowest = std::min({lowest, c->measured_mean_kN_per_cm - c->measured_sd_kN_per_cm.value_or(0.0),
                         c->predicted_kN_per_cm});
      predicted.x.push_back(g.x(*c));
      predicted.y.push_back(c->predicted_kN_per_cm);
    }
    const std::string label = group_label(value);
    plot.series.push_back(legend_only(label + " measured (mean +- SD)", colour, Marker::circle, true, Stroke::dashed));
    plot.series.push_back(legend_only(label + " " + model, colour, Marker::square, false, Stroke::solid));
    const double x0 = measured.x.front(), x1 = measured.x.back();
    for (auto* s : {&predicted, &measured}) {
      const bool is_measured = s == &measured;
      if (const Trend* t = find_trend(trends, panel, value, is_measured)) {
        const stats::PolynomialFit fit = *t->fit;
        plot.series.push_back(report::curve_series(
            "", [fit](double x) { return fit(x); }, x0, x1, colour, s->line));
        s->line = Stroke::none;
      }
    }
    plot.series.push_back(std::move(predicted));
    plot.series.push_back(std::move(measured));
  }
  // Draft from zero, as the thesis draws it, unless the data go below (a negative net draft).
  if (lowest >= 0.0) plot.y.min = 0.0;
  return plot;
}

std::vector<Figure> panels(const std::vector<TreatmentSummary>& cells, const Grouping& g,
                           const std::function<void(double, Figure&)>& describe,
                           const std::function<std::string(double)>& group_label, std::size_t colour_offset,
                           const std::vector<Trend>* trends, const std::string& model) {
  std::map<double, std::vector<const TreatmentSummary*>> by_panel;
  for (const auto& c : cells) by_panel[g.panel(c)].push_back(&c);
  std::vector<Figure> out;
  for (const auto& [value, members] : by_panel) {
    Figure f;
    f.plot = grouped_plot(value, members, g, group_label, colour_offset, trends, model);
    f.size = {760, 480};
    describe(value, f);
    f.plot.title += " (" + model + ")";
    f.caption += " Predictions: " + model + ". Error bars: +-1 SD of the runs of a treatment.";
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace

Figure measured_against_predicted(const Comparison& comparison,
                                  const std::optional<stats::LinearRegression>& regression) {
  Series points;
  points.label = "runs (" + std::to_string(comparison.pairs.size()) + ")";
  points.colour = report::palette(3);
  points.marker = Marker::circle;
  points.marker_size_px = 6.0;
  double hi = 0.0, axis_lo = 0.0;
  for (const auto& p : comparison.pairs) {
    points.x.push_back(p.prediction.predicted_kN_per_cm);
    points.y.push_back(p.run.measured_kN_per_cm);
    hi = std::max({hi, p.prediction.predicted_kN_per_cm, p.run.measured_kN_per_cm});
    axis_lo = std::min({axis_lo, p.prediction.predicted_kN_per_cm, p.run.measured_kN_per_cm});
  }
  Figure f;
  f.name = "measured_vs_predicted";
  f.caption =
      "Measured against predicted specific draft, one point per run, with the 1:1 line (thesis Figure 5.3).";
  f.size = {640, 600};
  f.plot.title = "Measured against " + comparison.model;
  f.plot.x.label = "Predicted specific draft (kN/cm), " + comparison.model;
  f.plot.y.label = "Measured specific draft (kN/cm)";
  // The same range on both axes, so the 1:1 line is the diagonal; from 0, or below where a
  // value is negative.
  const auto ticks = report::nice_ticks(axis_lo, hi > axis_lo ? hi : axis_lo + 1.0);
  f.plot.x.min = f.plot.y.min = ticks.front();
  f.plot.x.max = f.plot.y.max = ticks.back();
  f.plot.x.ticks = f.plot.y.ticks = ticks;
  f.plot.references.push_back({"1:1 (measured = predicted)", 0.0, 1.0, {90, 90, 90}, Stroke::dashed});
  if (regression) {
    char label[96];
    std::snprintf(label, sizeof label, "fit: measured = %.3f + %.3f predicted (R^2 %.3f)",
                  regression->intercept, regression->slope, regression->r2);
    f.plot.references.push_back(
        {label, regression->intercept, regression->slope, report::palette(4), Stroke::solid});
    // Bands over the predictions' range, where the regression says something.
    double lo = points.x.front(), x_hi = points.x.front();
    for (double x : points.x) {
      lo = std::min(lo, x);
      x_hi = std::max(x_hi, x);
    }
    std::vector<double> at;
    for (int i = 0; i <= 60; ++i) at.push_back(lo + (x_hi - lo) * i / 60.0);
    report::Band confidence, prediction;
    confidence.label = "95 % confidence band of the fit";
    prediction.label = "95 % prediction bounds of a run";
    confidence.colour = prediction.colour = report::palette(4);
    prediction.opacity = 0.0;
    prediction.edge = Stroke::dotted;
    for (const auto& b : stats::bands(*regression, at, 0.95)) {
      confidence.x.push_back(b.x);
      confidence.low.push_back(b.confidence_lower);
      confidence.high.push_back(b.confidence_upper);
      prediction.x.push_back(b.x);
      prediction.low.push_back(b.prediction_lower);
      prediction.high.push_back(b.prediction_upper);
    }
    f.plot.bands = {prediction, confidence};
    f.caption =
        "Measured against predicted specific draft, one point per run, with the 1:1 line, the regression of "
        "measured on predicted, its 95 % confidence band and the 95 % prediction bounds (thesis Figure 5.3).";
  }
  f.plot.series.push_back(std::move(points));
  f.plot.legend = report::LegendPlace::best;
  return f;
}

std::vector<Figure> against_rake(const std::vector<TreatmentSummary>& cells, const std::string& model) {
  const auto trends = rake_trends(cells);
  Grouping g{[](const TreatmentSummary& c) { return c.treatment.speed_kph; },
             [](const TreatmentSummary& c) { return c.treatment.depth_cm; },
             [](const TreatmentSummary& c) { return c.treatment.rake_deg; }};
  return panels(
      cells, g,
      [](double speed, Figure& f) {
        f.name = "draft_vs_rake_" + file_num(speed) + "kph";
        f.caption =
            "Specific draft against rake angle at " + num(speed) +
            " km/h, per depth: treatment means of the measured runs (filled, dashed cubic trend) and the "
            "predictions (open, solid cubic trend) (thesis Figures 5.4, 5.5).";
        f.plot.title = "Specific draft against rake angle at " + num(speed) + " km/h";
        f.plot.x.label = "Rake angle (deg)";
      },
      [](double depth) { return num(depth) + " cm"; }, 0, &trends, model);
}

std::vector<Figure> against_depth(const std::vector<TreatmentSummary>& cells, const std::string& model) {
  const auto trends = depth_trends(cells);
  Grouping g{[](const TreatmentSummary& c) { return c.treatment.rake_deg; },
             [](const TreatmentSummary& c) { return c.treatment.speed_kph; },
             [](const TreatmentSummary& c) { return c.treatment.depth_cm; }};
  return panels(
      cells, g,
      [](double rake, Figure& f) {
        f.name = "draft_vs_depth_rake" + file_num(rake);
        f.caption =
            "Specific draft against ripping depth at a rake angle of " + num(rake) +
            " deg, per speed: measured treatment means (filled, dashed least-squares line) and predictions "
            "(open, solid line) (thesis Figures 5.6-5.9).";
        f.plot.title = "Specific draft against depth, rake angle " + num(rake) + " deg";
        f.plot.x.label = "Depth (cm)";
      },
      [](double speed) { return num(speed) + " km/h"; }, 3, &trends, model);
}

std::vector<Figure> against_speed(const std::vector<TreatmentSummary>& cells, const std::string& model) {
  Grouping g{[](const TreatmentSummary& c) { return c.treatment.rake_deg; },
             [](const TreatmentSummary& c) { return c.treatment.depth_cm; },
             [](const TreatmentSummary& c) { return c.treatment.speed_kph; }};
  return panels(
      cells, g,
      [](double rake, Figure& f) {
        f.name = "draft_vs_speed_rake" + file_num(rake);
        f.caption =
            "Specific draft against operating speed at a rake angle of " + num(rake) +
            " deg, per depth: measured treatment means (filled, dashed) and predictions (open, solid) "
            "(thesis Figures 5.10-5.13).";
        f.plot.title = "Specific draft against speed, rake angle " + num(rake) + " deg";
        f.plot.x.label = "Speed (km/h)";
      },
      [](double depth) { return num(depth) + " cm"; }, 0, nullptr, model);
}

report::Table treatment_table(const std::vector<TreatmentSummary>& cells) {
  report::Table t;
  t.id = "per-treatment";
  t.caption = "Measured against predicted, per treatment";
  t.header = {"Speed (km/h)",
              "Rake (deg)",
              "Depth (cm)",
              "Width (cm)",
              "Runs",
              "Measured mean (kN/cm)",
              "Measured SD (kN/cm)",
              "Predicted (kN/cm)",
              "Difference (kN/cm)",
              "Difference (%)"};
  t.numeric.assign(t.header.size(), true);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto& c = cells[i];
    t.rows.push_back({num(c.treatment.speed_kph), num(c.treatment.rake_deg), num(c.treatment.depth_cm),
                      num(c.treatment.width_cm), std::to_string(c.runs),
                      report::fixed(c.measured_mean_kN_per_cm, 4),
                      c.measured_sd_kN_per_cm ? report::fixed(*c.measured_sd_kN_per_cm, 4) : "",
                      report::fixed(c.predicted_kN_per_cm, 4), report::signed_fixed(c.difference_kN_per_cm, 4),
                      c.difference_percent ? report::signed_fixed(*c.difference_percent, 1) : "n/a"});
    if (c.difference_percent && std::abs(*c.difference_percent) >= 10.0) t.flagged.push_back(i);
  }
  t.note =
      "Difference = measured mean - predicted; percent of the prediction. Shaded: |difference| >= 10 % of "
      "the "
      "prediction.";
  return t;
}

}  // namespace draftlab::compare
