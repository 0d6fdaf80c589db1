#pragma once
// The side-by-side report of `draftlab compare`: one self-contained HTML page with the
// figures, the per-treatment table and the statistics, and the figures as PNG/SVG files.
#include <filesystem>
#include <vector>

#include "draftlab/compare/compare.hpp"
#include "draftlab/compare/traces.hpp"
#include "draftlab/report/html.hpp"

namespace draftlab::compare {

// Needs a report::GuiSession alive (figures are painted as the page is built). With traces
// (from a store), a section with each run's force trace.
report::Page build_report(const Comparison& comparison, const std::vector<ForceTrace>& traces = {});

}  // namespace draftlab::compare
