#pragma once
// Per-run summary: from stored readings to specific draft, as the thesis did it (5.3.1):
// the run's median, minus the rolling resistance (median of a dry run with the tine lifted),
// divided by the tool width.
#include <optional>
#include <string>
#include <vector>

#include "draftlab/store/store.hpp"

namespace draftlab::runs {

struct SummaryOptions {
  // Rolling resistance to subtract from every run; unset: the rolling run nearest in time.
  std::optional<double> rolling_kN;
  // Sliding-median filter over this many readings before the statistics (odd); 0: off.
  int filter_window = 0;
  // Drop the start and stop transients (see steady_span) before the statistics.
  bool trim_transients = false;
  double trim_fraction = 0.5;
  // Excluded runs (redone, skipped, set by an edit) are left out unless this is set; an
  // excluded rolling run is then never subtracted either.
  bool include_excluded = false;
  // Leave out the stale repeats of each flagged frozen stretch (the stretch's first reading is
  // kept). Off by default: the stream-health policy flags, it does not drop.
  bool drop_frozen = false;
};

struct RunSummary {
  store::RunRecord run;
  std::size_t count = 0;     // readings used
  std::size_t stored = 0;    // readings stored
  std::size_t rejected = 0;  // lines refused by the parser (first lines included)
  std::size_t trimmed = 0;   // readings dropped as transients
  std::size_t frozen_dropped = 0;  // stale readings left out (drop_frozen)
  std::size_t frozen_events = 0;   // frozen stretches flagged
  std::size_t dropouts = 0;
  std::optional<double> median_kN;
  std::optional<double> iqr_kN;
  std::optional<double> rolling_kN;         // subtracted (runs only)
  std::optional<store::Id> rolling_run;     // where it came from; unset when given
  std::optional<double> net_draft_kN;
  std::optional<double> specific_draft_kN_per_cm;
  std::string problem;  // why a value above is missing
  // The run's note and the operator's notes during and after it, in order.
  std::vector<std::string> notes;
};

// The median and spread of one run's readings under the options (filter, trimming).
struct Level {
  std::size_t count = 0;
  std::size_t trimmed = 0;
  std::optional<double> median_kN;
  std::optional<double> iqr_kN;
};
Level level_of(const std::vector<double>& kN, const SummaryOptions& options, double baseline_kN);

// A draft run's net and specific draft from its median and the rolling resistance (thesis
// 5.3.1): the one computation that `runs`, `export` and the live screen of `log` show.
// rolling_given: the rolling resistance was given by the user, so the display's tare (a NET
// reading) does not matter.
struct NetDraft {
  std::optional<double> net_draft_kN;
  std::optional<double> specific_draft_kN_per_cm;
  std::string problem;  // why they are missing
};
NetDraft net_draft(std::optional<double> median_kN, std::optional<double> rolling_kN, bool rolling_given,
                   bool all_gross, double width_cm);

// Summaries of every run in the store, rolling runs included, in run order (excluded runs
// left out unless options.include_excluded).
std::vector<RunSummary> summarise(const store::Store& store, const SummaryOptions& options = {});

// The rolling resistance a draft run starting at at_s is net of, as summarise finds it: the
// given one, or the median of the rolling run nearest in time.
struct Rolling {
  std::optional<double> kN;
  std::optional<store::Id> run;  // where it came from; unset when given or none
};
Rolling rolling_for(const store::Store& store, const SummaryOptions& options, double at_s);

// The rolling run whose start is nearest the given time (ties: the earlier); nullopt if none
// has a median.
std::optional<std::size_t> nearest_rolling(const std::vector<RunSummary>& summaries, double at_s);

}  // namespace draftlab::runs
