#include "draftlab/models/mckyes_ali.hpp"

#include <cmath>
#include <limits>

#include "draftlab/core/units.hpp"

namespace draftlab::models {

McKyesAliResult mckyes_ali(const ToolCase& tool, const SoilSI& soil, FailureSearch search) {
  const double alpha = tool.rake_rad;
  const auto [lo, hi] = admissible_beta(alpha, soil.delta_rad, soil.phi_rad);
  auto factors_at = [&](double beta) {
    return mckyes_ali_factors(alpha, soil.delta_rad, soil.phi_rad, beta, tool.depth_m, tool.width_m);
  };
  // Both objectives grow without bound at the ends of the admissible interval; guard the
  // round-off that can make the denominator vanish there.
  auto guarded = [](double v) {
    return std::isfinite(v) && v > 0.0 ? v : std::numeric_limits<double>::max();
  };
  double beta = 0.0;
  if (search == FailureSearch::kMinimiseWeightFactor)
    beta = minimise_on([&](double b) { return guarded(factors_at(b).n_gamma); }, lo, hi);
  else
    beta = minimise_on([&](double b) { return guarded(wedge_force_N(factors_at(b), tool, soil)); }, lo, hi);
  McKyesAliResult out;
  out.factors = factors_at(beta);
  out.force_N = wedge_force_N(out.factors, tool, soil);
  out.draft_N = out.force_N * std::sin(alpha + soil.delta_rad);
  out.vertical_down_N = out.force_N * std::cos(alpha + soil.delta_rad);
  return out;
}

DraftPrediction mckyes_ali_prediction(const Treatment& treatment, const Soil& soil, FailureSearch search) {
  const auto r = mckyes_ali(tool_case(treatment), soil_si(soil), search);
  DraftPrediction p;
  p.draft_kN = units::N_to_kN(r.draft_N);
  p.details = {
      {"failure_angle_deg", units::rad_to_deg(r.factors.beta_rad)},
      {"rupture_distance_cm", units::m_to_cm(r.factors.rupture_distance_m)},
      {"crescent_angle_deg", units::rad_to_deg(r.factors.crescent_angle_rad)},
      {"N_gamma", r.factors.n_gamma},
      {"N_c", r.factors.n_c},
      {"N_q", r.factors.n_q},
      {"N_a", r.factors.n_a},
      {"vertical_down_kN", units::N_to_kN(r.vertical_down_N)},
  };
  return p;
}

std::string McKyesAliModel::name() const {
  return search_ == FailureSearch::kMinimiseWeightFactor ? "mckyes" : "mckyes-perumpral";
}

}  // namespace draftlab::models
