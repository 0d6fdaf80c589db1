#include "draftlab/loop/structure.hpp"

#include <set>

#include "draftlab/core/error.hpp"

namespace draftlab::loop {

ResidualStructure residual_structure(const stats::MeasuredDataset& data, const std::vector<double>& residuals) {
  ResidualStructure out;
  stats::Dataset d;
  std::vector<double> block, speed, rake, depth;
  for (const auto& r : data.runs) {
    block.push_back(r.treatment.block);
    speed.push_back(r.treatment.speed_kph);
    rake.push_back(r.treatment.rake_deg);
    depth.push_back(r.treatment.depth_cm);
  }
  d.add_variable("residual", residuals);
  std::vector<std::string> factors;
  auto add = [&](const std::string& name, const std::vector<double>& v, const std::string& column) {
    if (std::set<double>(v.begin(), v.end()).size() < 2) return;
    d.add_factor_from_numbers(name, v, column);
    factors.push_back(name);
  };
  add("block", block, "block");
  add("speed", speed, "speed_kph");
  add("rake", rake, "rake_deg");
  add("depth", depth, "depth_cm");
  d.source_file = data.file;
  if (factors.empty()) {
    out.anova_unavailable = "no design factor has two levels";
  } else {
    // Two-way interactions where the design allows them (a full factorial does); main effects
    // otherwise.
    try {
      out.anova = stats::glm_type3(d, "residual", stats::main_effects_and_two_way(factors));
      out.anova_terms = "main effects and two-way interactions";
    } catch (const InputError&) {
      try {
        std::vector<stats::Term> mains;
        for (const auto& f : factors) mains.push_back({f});
        out.anova = stats::glm_type3(d, "residual", mains);
        out.anova_terms = "main effects (the design does not allow the two-way interactions)";
      } catch (const InputError& e) {
        out.anova_unavailable = e.what();
      }
    }
  }
  for (const auto& c : data.covariates) {
    std::vector<double> x;
    for (std::size_t i = 0; i < data.runs.size(); ++i) x.push_back(data.covariate(i, c));
    try {
      out.regressions.push_back({c, stats::linear_regression(x, residuals)});
    } catch (const InputError&) {
      // A constant column explains nothing; it is left out.
    }
  }
  return out;
}

}  // namespace draftlab::loop
