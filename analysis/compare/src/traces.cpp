#include "draftlab/compare/traces.hpp"

#include <algorithm>
#include <cstdio>

#include "draftlab/runs/robust.hpp"

namespace draftlab::compare {

namespace {

std::string title_of(const store::RunRecord& r) {
  char buf[200];
  const auto& i = r.info;
  if (i.kind == "rolling") {
    std::snprintf(buf, sizeof buf, "Run %lld: rolling resistance (tine lifted)",
                  static_cast<long long>(r.id));
  } else {
    std::snprintf(buf, sizeof buf, "Run %lld: block %d, %g km/h, rake %g deg, depth %g cm",
                  static_cast<long long>(r.id), i.block.value_or(0), i.speed_kph.value_or(0.0),
                  i.rake_deg.value_or(0.0), i.depth_cm.value_or(0.0));
  }
  return buf;
}

std::string summary_of(const runs::RunSummary& s) {
  char buf[240];
  if (s.specific_draft_kN_per_cm) {
    std::snprintf(buf, sizeof buf, "median %.3f kN - rolling %.3f kN = %.3f kN: %.4f kN/cm (%zu readings)",
                  s.median_kN.value_or(0.0), s.rolling_kN.value_or(0.0), s.net_draft_kN.value_or(0.0),
                  *s.specific_draft_kN_per_cm, s.count);
    return buf;
  }
  if (s.median_kN) {
    std::snprintf(buf, sizeof buf, "median %.3f kN (%zu readings)%s%s", *s.median_kN, s.count,
                  s.problem.empty() ? "" : "; ", s.problem.c_str());
    return buf;
  }
  return s.problem.empty() ? "no readings" : s.problem;
}

}  // namespace

std::vector<ForceTrace> force_traces(const store::Store& store, const runs::SummaryOptions& options) {
  std::vector<ForceTrace> out;
  for (const auto& s : runs::summarise(store, options)) {
    ForceTrace t;
    t.run_id = s.run.id;
    t.title = title_of(s.run);
    t.median_kN = s.median_kN;
    t.rolling_kN = s.rolling_kN;
    t.summary = summary_of(s);
    const auto readings = store.readings(s.run.id);
    for (const auto& r : readings) {
      t.time_s.push_back(r.received_at_s - s.run.info.started_at_s);
      t.kN.push_back(r.kN);
    }
    if (!t.kN.empty()) {
      const double baseline = s.rolling_kN.value_or(0.0);
      const auto [first, last] = runs::steady_span(t.kN, baseline, options.trim_fraction);
      if (last > first) t.steady_s = std::make_pair(t.time_s[first], t.time_s[last - 1]);
    }
    out.push_back(std::move(t));
  }
  return out;
}

report::Figure trace_figure(const ForceTrace& t) {
  report::Figure f;
  f.name = "trace_run" + std::to_string(t.run_id);
  f.caption = t.title + ". " + t.summary + ".";
  f.size = {760, 300};
  f.plot.title = t.title;
  f.plot.x.label = "Time since the run's start (s)";
  f.plot.y.label = "Draft (kN)";
  f.plot.legend = report::LegendPlace::outside_right;
  double lo = 0.0, hi = 1.0;
  if (!t.kN.empty()) {
    lo = std::min(0.0, *std::min_element(t.kN.begin(), t.kN.end()));
    hi = *std::max_element(t.kN.begin(), t.kN.end());
  }
  if (t.steady_s) {
    report::Band steady;
    steady.label = "steady window";
    steady.x = {t.steady_s->first, t.steady_s->second};
    steady.low = {lo, lo};
    steady.high = {hi, hi};
    steady.colour = {150, 150, 150};
    steady.opacity = 0.22;
    f.plot.bands.push_back(steady);
  }
  report::Series readings = report::line_series("readings", t.time_s, t.kN, report::palette(3));
  readings.line_width_px = 1.0;
  if (readings.x.size() == 1) readings.marker = report::Marker::circle;
  f.plot.series.push_back(std::move(readings));
  char label[64];
  if (t.median_kN) {
    std::snprintf(label, sizeof label, "median %.3f kN", *t.median_kN);
    f.plot.references.push_back({label, *t.median_kN, 0.0, report::palette(4), report::Stroke::solid});
  }
  if (t.rolling_kN) {
    std::snprintf(label, sizeof label, "rolling resistance %.3f kN", *t.rolling_kN);
    f.plot.references.push_back({label, *t.rolling_kN, 0.0, report::palette(2), report::Stroke::dashed});
  }
  f.plot.y.min = lo;
  return f;
}

}  // namespace draftlab::compare
