#pragma once
// The side-by-side report of `draftlab compare`: one self-contained HTML page with the
// figures, the per-treatment table and the statistics, and the figures as PNG/SVG files.
#include <filesystem>

#include "draftlab/compare/compare.hpp"
#include "draftlab/report/html.hpp"

namespace draftlab::compare {

// Needs a report::GuiSession alive (figures are painted as the page is built).
report::Page build_report(const Comparison& comparison);

}  // namespace draftlab::compare
