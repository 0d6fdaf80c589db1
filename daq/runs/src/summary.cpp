#include "draftlab/runs/summary.hpp"

#include <cmath>

#include "draftlab/core/units.hpp"
#include "draftlab/runs/robust.hpp"

namespace draftlab::runs {

Level level_of(const std::vector<double>& kN, const SummaryOptions& options, double baseline_kN) {
  Level level;
  std::vector<double> values = kN;
  if (options.filter_window > 1 && !values.empty()) values = sliding_median(values, options.filter_window);
  if (options.trim_transients && !values.empty()) {
    auto [first, last] = steady_span(values, baseline_kN, options.trim_fraction);
    level.trimmed = values.size() - (last - first);
    values = std::vector<double>(values.begin() + static_cast<std::ptrdiff_t>(first),
                                 values.begin() + static_cast<std::ptrdiff_t>(last));
  }
  level.count = values.size();
  if (!values.empty()) {
    level.median_kN = median(values);
    level.iqr_kN = interquartile_range(values);
  }
  return level;
}

std::optional<std::size_t> nearest_rolling(const std::vector<RunSummary>& summaries, double at_s) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < summaries.size(); ++i) {
    const auto& s = summaries[i];
    if (s.run.info.kind != "rolling" || !s.median_kN) continue;
    const double d = std::fabs(s.run.info.started_at_s - at_s);
    if (!best || d < std::fabs(summaries[*best].run.info.started_at_s - at_s)) best = i;
  }
  return best;
}

namespace {

RunSummary measure(const store::Store& store, const store::RunRecord& run, const SummaryOptions& options,
                   double baseline_kN, bool& all_gross) {
  RunSummary s;
  s.run = run;
  if (!run.info.note.empty()) s.notes.push_back(run.info.note);
  const auto readings = store.readings(run.id);
  std::vector<bool> keep(readings.size(), true);
  std::vector<std::pair<double, double>> frozen;  // [start, end] of each flagged stretch
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::size_t open_stretch = kNone;  // the frozen stretch not yet ended
  for (const auto& e : store.events(run.id)) {
    if (e.kind == "rejected") ++s.rejected;
    if (e.kind == "dropout") ++s.dropouts;
    if (e.kind == "note" && !e.detail.empty()) s.notes.push_back(e.detail);
    if (e.kind == "frozen") {
      ++s.frozen_events;
      frozen.emplace_back(e.at_s - e.duration_s, HUGE_VAL);
      open_stretch = frozen.size() - 1;
    }
    if (e.kind == "frozen_end" && open_stretch != kNone) {
      frozen[open_stretch].second = e.at_s;
      open_stretch = kNone;
    }
  }
  if (options.drop_frozen) {
    // In each stretch (arrival times carry a millisecond of slack: an event's times and a
    // reading's are taken apart), the longest block of identical values is the stale one.
    constexpr double kSlack_s = 1e-3;
    for (const auto& [from, to] : frozen) {
      std::size_t best_at = 0, best_len = 0;
      for (std::size_t i = 0; i < readings.size();) {
        const double t = readings[i].received_at_s;
        if (t < from - kSlack_s || t > to + kSlack_s) {
          ++i;
          continue;
        }
        std::size_t j = i + 1;
        while (j < readings.size() && readings[j].kN == readings[i].kN && readings[j].received_at_s <= to + kSlack_s) ++j;
        if (j - i > best_len) {
          best_at = i;
          best_len = j - i;
        }
        i = j;
      }
      for (std::size_t k = best_at + 1; k < best_at + best_len; ++k)
        if (keep[k]) {
          keep[k] = false;
          ++s.frozen_dropped;
        }
    }
  }
  std::vector<double> kN;
  all_gross = true;
  for (std::size_t i = 0; i < readings.size(); ++i) {
    if (!keep[i]) continue;
    kN.push_back(readings[i].kN);
    all_gross = all_gross && readings[i].mode == "gross";
  }
  s.stored = readings.size();
  auto level = level_of(kN, options, baseline_kN);
  s.count = level.count;
  s.trimmed = level.trimmed;
  s.median_kN = level.median_kN;
  s.iqr_kN = level.iqr_kN;
  if (!s.median_kN) s.problem = "no readings";
  return s;
}

}  // namespace

NetDraft net_draft(std::optional<double> median_kN, std::optional<double> rolling_kN, bool rolling_given,
                   bool all_gross, double width_cm) {
  NetDraft d;
  if (!median_kN)
    d.problem = "no readings";
  else if (!rolling_kN)
    d.problem = "no rolling run to subtract (log one, or give the rolling resistance)";
  else if (!all_gross && !rolling_given)
    d.problem = "readings are not all GROSS: the display's tare is unknown, give the rolling resistance";
  else {
    d.net_draft_kN = *median_kN - *rolling_kN;
    d.specific_draft_kN_per_cm = units::specific_draft_kN_per_cm(*d.net_draft_kN, width_cm);
  }
  return d;
}

namespace {
std::vector<store::RunRecord> runs_in_use(const store::Store& store, const SummaryOptions& options) {
  std::vector<store::RunRecord> runs;
  for (auto& r : store.runs())
    if (options.include_excluded || !r.excluded) runs.push_back(std::move(r));
  return runs;
}
}  // namespace

Rolling rolling_for(const store::Store& store, const SummaryOptions& options, double at_s) {
  if (options.rolling_kN) return {options.rolling_kN, std::nullopt};
  std::vector<RunSummary> rolling;
  for (const auto& run : runs_in_use(store, options)) {
    if (run.info.kind != "rolling") continue;
    bool g = true;
    rolling.push_back(measure(store, run, options, 0.0, g));
  }
  if (auto j = nearest_rolling(rolling, at_s)) return {rolling[*j].median_kN, rolling[*j].run.id};
  return {};
}

std::vector<RunSummary> summarise(const store::Store& store, const SummaryOptions& options) {
  const auto runs = runs_in_use(store, options);
  std::vector<RunSummary> out(runs.size());
  std::vector<bool> gross(runs.size());
  // Rolling runs first: a draft run's transients are trimmed relative to its rolling level.
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].info.kind != "rolling") continue;
    bool g = true;
    out[i] = measure(store, runs[i], options, 0.0, g);
    gross[i] = g;
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].info.kind == "rolling") continue;
    std::optional<double> rolling = options.rolling_kN;
    std::optional<store::Id> rolling_run;
    if (!rolling) {
      if (auto j = nearest_rolling(out, runs[i].info.started_at_s)) {
        rolling = out[*j].median_kN;
        rolling_run = out[*j].run.id;
      }
    }
    bool g = true;
    auto s = measure(store, runs[i], options, rolling.value_or(0.0), g);
    s.rolling_kN = rolling;
    s.rolling_run = rolling_run;
    if (s.median_kN) {
      const auto d = net_draft(s.median_kN, rolling, options.rolling_kN.has_value(), g, runs[i].info.width_cm);
      s.net_draft_kN = d.net_draft_kN;
      s.specific_draft_kN_per_cm = d.specific_draft_kN_per_cm;
      s.problem = d.problem;
    }
    out[i] = std::move(s);
  }
  return out;
}

}  // namespace draftlab::runs
