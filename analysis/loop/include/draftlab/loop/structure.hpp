#pragma once
// Where a residual sits: a Type III ANOVA of the residuals on the design factors (main
// effects and two-way interactions, as the thesis's Table 5.4 ran on the measured draft) and a
// simple regression of the residuals on every other numeric column the dataset carries.
#include <optional>
#include <string>
#include <vector>

#include "draftlab/stats/measured_dataset.hpp"
#include "draftlab/stats/glm.hpp"
#include "draftlab/stats/regression.hpp"

namespace draftlab::loop {

struct CovariateFit {
  std::string column;
  stats::LinearRegression fit;
};

struct ResidualStructure {
  std::optional<stats::GlmResult> anova;
  std::string anova_terms;        // "block+speed+rake+depth + two-way", or what was fitted
  std::string anova_unavailable;  // why there is no ANOVA (empty when there is one)
  std::vector<CovariateFit> regressions;
};

ResidualStructure residual_structure(const stats::MeasuredDataset& data, const std::vector<double>& residuals_kN_per_cm);

}  // namespace draftlab::loop
