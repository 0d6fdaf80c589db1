#pragma once
// Each run's force trace from the store, with its median, the rolling resistance subtracted
// from it and the steady window (between the tine's entry and exit transients) marked, as
// daq/runs computes them. Read through the store's and daq/runs' public API.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "draftlab/report/html.hpp"
#include "draftlab/runs/summary.hpp"
#include "draftlab/store/store.hpp"

namespace draftlab::compare {

struct ForceTrace {
  store::Id run_id = 0;
  std::string title;                // "Run 3: block 1, 3 km/h, 30 deg, 15 cm"
  std::vector<double> time_s, kN;   // time since the run's start
  std::optional<double> median_kN;  // as daq/runs summarises the run
  std::optional<double> rolling_kN;
  std::optional<std::pair<double, double>> steady_s;  // [start, end] of the steady window
  std::string summary;                                // specific draft, or why there is none
};

std::vector<ForceTrace> force_traces(const store::Store& store, const runs::SummaryOptions& options = {});

// Readings as a line, the median (solid) and rolling resistance (dashed) as horizontal lines,
// the steady window shaded.
report::Figure trace_figure(const ForceTrace& trace);

}  // namespace draftlab::compare
