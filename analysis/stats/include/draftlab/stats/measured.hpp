#pragma once
// The analyses `draftlab stats` runs on a measured dataset (DESIGN.md: block, speed_kph,
// rake_deg, depth_cm, measured_kN_per_cm, optional predicted_kN_per_cm), and their
// rendering as the JSON and as SPSS-like text tables.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "draftlab/core/csv.hpp"
#include "draftlab/stats/dataset.hpp"
#include "draftlab/stats/glm.hpp"
#include "draftlab/stats/measured_dataset.hpp"
#include "draftlab/stats/normality.hpp"
#include "draftlab/stats/paired_t.hpp"
#include "draftlab/stats/regression.hpp"

namespace draftlab::stats {

inline constexpr const char* kMeasuredColumn = "measured_kN_per_cm";
inline constexpr const char* kPredictedColumn = "predicted_kN_per_cm";

// The measured dataset as the analyses' frame: factors block, speed, rake, depth (from block,
// speed_kph, rake_deg, depth_cm); variables measured_kN_per_cm, predicted_kN_per_cm when every
// run has one, the four treatment columns by their CSV names, and every other column whose
// cells are all numbers (MeasuredDataset::numeric_columns).
Dataset analysis_frame(const MeasuredDataset& measured);
// measured_dataset() then analysis_frame(), refusing (InputError naming file, line and column)
// a missing block column or an empty block or predicted_kN_per_cm cell, which the reader allows.
Dataset read_measured_dataset(const csv::Table& table);

// The factors of the thesis design, in the order terms are named.
std::vector<std::string> design_factors();

struct MeasuredAnalysis {
  std::size_t n = 0;
  std::vector<GroupKs> normality;                        // per block, then all; measured then predicted
  std::vector<std::pair<std::string, GlmResult>> anova;  // by variable
  std::optional<PairedT> paired;                         // measured - predicted; absent without predicted
  std::optional<LinearRegression> regression;            // measured on predicted; absent without predicted
  std::string not_available;  // why paired / regression are absent, empty when present
};

// K-S per block and overall, the GLM with the given terms (default: main effects and all
// two-way interactions of block, speed, rake, depth), and, when the dataset has
// predicted_kN_per_cm, the paired t-test and regression of measured on predicted. Errors
// from the analyses come back as InputError naming the file and column.
MeasuredAnalysis analyse_measured(const Dataset& data, const std::vector<Term>& terms = {});

// The JSON: {"n", "normality": [...], "anova": {...}, "paired_t", "regression"}.
std::string to_json(const MeasuredAnalysis& analysis);

// SPSS-like text tables, values to SPSS's printed precision.
std::string to_text(const MeasuredAnalysis& analysis);
std::string ks_table_text(const std::vector<GroupKs>& rows);
std::string anova_table_text(const GlmResult& glm);
std::string paired_t_text(const PairedT& t, const std::string& a_name, const std::string& b_name);
std::string regression_text(const LinearRegression& fit, const std::string& y_name,
                            const std::string& x_name);
std::string polynomial_text(const PolynomialFit& fit);

// JSON objects of single results, for callers that assemble their own documents.
std::string ks_json(const GroupKs& row);
std::string glm_json(const GlmResult& glm);
std::string paired_t_json(const PairedT& t);
std::string regression_json(const LinearRegression& fit);
std::string polynomial_json(const PolynomialFit& fit);

}  // namespace draftlab::stats
