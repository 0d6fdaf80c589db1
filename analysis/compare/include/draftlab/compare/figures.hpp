#pragma once
// The thesis's figures drawn from a comparison: measured against predicted with the 1:1 line
// (Figure 5.3), specific draft against rake angle per depth at each speed (5.4, 5.5), against
// depth per rake angle (5.6-5.9) and against speed per rake angle (5.10-5.13). Measured points
// are the treatment means over the blocks (filled markers), predictions open markers.
#include <optional>
#include <vector>

#include "draftlab/compare/compare.hpp"
#include "draftlab/compare/statistics.hpp"
#include "draftlab/report/html.hpp"

namespace draftlab::compare {

// With a regression of measured on predicted: its line, the 95 % confidence band of the mean
// (shaded) and the 95 % prediction bounds of a single run (dotted).
report::Figure measured_against_predicted(
    const Comparison& comparison, const std::optional<stats::LinearRegression>& regression = std::nullopt);
// One figure per speed (rake on x, a series per depth), with the trend lines (rake_trends).
// model: named in each figure's title and legend. Measured means carry error bars of +-1 SD
// of their runs; the draft axis starts at 0 unless a value or bar lies below it.
std::vector<report::Figure> against_rake(const std::vector<TreatmentSummary>& cells, const std::string& model);
// One figure per rake angle (depth on x, a series per speed), with straight lines (depth_trends).
std::vector<report::Figure> against_depth(const std::vector<TreatmentSummary>& cells, const std::string& model);
// One figure per rake angle (speed on x, a series per depth), points joined.
std::vector<report::Figure> against_speed(const std::vector<TreatmentSummary>& cells, const std::string& model);

// The per-treatment table: levels, runs, measured mean and SD, predicted, difference, percent.
report::Table treatment_table(const std::vector<TreatmentSummary>& cells);

}  // namespace draftlab::compare
