#include "draftlab/models/godwin_odogherty.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "draftlab/core/error.hpp"
#include "draftlab/core/units.hpp"

namespace draftlab::models {

namespace {

double cot(double x) { return std::cos(x) / std::sin(x); }

// Smallest positive root of a2 x^2 + a1 x + a0 with a2 > 0 and a0 < 0 (exactly one exists).
double positive_root(double a2, double a1, double a0) {
  const double disc = std::sqrt(a1 * a1 - 4.0 * a2 * a0);
  // The stable form avoids cancelling a1 against the root of the discriminant.
  return a1 >= 0.0 ? (-2.0 * a0) / (a1 + disc) : (-a1 + disc) / (2.0 * a2);
}

}  // namespace

LateralFactors brinch_hansen_deep_factors(double phi) {
  const double tan_phi = std::tan(phi);
  const double depth_factor = 1.58 + 4.09 * std::pow(tan_phi, 4);
  double n_c = 2.0 + std::numbers::pi;  // the phi -> 0 limit of (N_q - 1) cot phi
  if (phi > 1e-9) {
    const double t = std::tan(std::numbers::pi / 4.0 + phi / 2.0);
    const double n_q = std::exp(std::numbers::pi * tan_phi) * t * t;
    n_c = (n_q - 1.0) / tan_phi;
  }
  LateralFactors f;
  f.k_c = n_c * depth_factor;
  f.k_q = f.k_c * (1.0 - std::sin(phi)) * tan_phi;
  return f;
}

GodwinResult godwin_odogherty(const ToolCase& tool, const SoilSI& soil, double critical_depth_m_override) {
  const double alpha = tool.rake_rad;
  const double delta = soil.delta_rad;
  const double phi = soil.phi_rad;
  const auto [lo, hi] = admissible_beta(alpha, delta, phi);
  auto n_gamma = [&](double b) {
    const double v = wedge_factors_2d(alpha, delta, phi, b).n_gamma;
    return std::isfinite(v) && v > 0.0 ? v : std::numeric_limits<double>::max();
  };
  GodwinResult g;
  g.factors = wedge_factors_2d(alpha, delta, phi, minimise_on(n_gamma, lo, hi));
  const double beta = g.factors.beta_rad;
  g.rupture_ratio = cot(alpha) + cot(beta);
  const double k = g.rupture_ratio - (g.rupture_ratio - 1.0) / 3.0;  // crescent width per unit depth
  g.inertia_factor =
      (std::tan(beta) + cot(beta + phi)) / (g.factors.denominator * (1.0 + std::tan(beta) * cot(alpha)));
  g.lateral = brinch_hansen_deep_factors(phi);

  const double s = std::sin(alpha + delta);
  const double w = tool.width_m;
  const double a = soil.unit_weight_N_per_m3 * g.factors.n_gamma;  // per d^2
  const double b = soil.cohesion_Pa * g.factors.n_c + soil.adhesion_Pa * g.factors.n_a +
                   soil.surcharge_Pa * g.factors.n_q;  // per d
  auto crescent_static = [&](double d) { return (a * d * d + b * d) * (w + k * d) * s; };

  if (critical_depth_m_override >= 0.0) {
    g.critical_depth_m = critical_depth_m_override;
  } else {
    // d/dd of the static crescent force minus the lateral force per unit depth, a quadratic in d.
    const double a2 = 3.0 * a * k * s;
    const double a1 = 2.0 * (a * w + b * k) * s - g.lateral.k_q * soil.unit_weight_N_per_m3 * w;
    const double a0 = b * w * s - (g.lateral.k_q * soil.surcharge_Pa + g.lateral.k_c * soil.cohesion_Pa) * w;
    if (a0 >= 0.0)
      g.critical_depth_m = 0.0;  // the crescent is already the dearer mode at the surface
    else if (a2 <= 0.0)
      g.critical_depth_m = a1 > 0.0 ? -a0 / a1 : std::numeric_limits<double>::infinity();
    else
      g.critical_depth_m = positive_root(a2, a1, a0);
  }

  const double d = tool.depth_m;
  const double d_cr = std::min(d, g.critical_depth_m);
  g.effective_width_m = w + k * d_cr;
  g.crescent_draft_N = crescent_static(d_cr);
  g.inertia_draft_N = soil.density_kg_per_m3 * tool.speed_m_per_s * tool.speed_m_per_s * g.inertia_factor *
                      d_cr * (w + 0.6 * d_cr) * s;
  if (d > d_cr) {
    // Lateral failure acts in horizontal planes, so its force is already a draft.
    g.lateral_draft_N =
        w * (g.lateral.k_q * soil.unit_weight_N_per_m3 * (d * d - d_cr * d_cr) / 2.0 +
             (g.lateral.k_q * soil.surcharge_Pa + g.lateral.k_c * soil.cohesion_Pa) * (d - d_cr));
  }
  g.draft_N = g.crescent_draft_N + g.inertia_draft_N + g.lateral_draft_N;
  return g;
}

DraftPrediction godwin_odogherty_prediction(const Treatment& treatment, const Soil& soil) {
  double override_m = -1.0;
  if (auto it = soil.extra.find("critical_depth_cm"); it != soil.extra.end()) {
    if (!std::isfinite(it->second) || it->second < 0.0)
      throw InputError({"", std::nullopt, "extra.critical_depth_cm"}, "must be a depth >= 0 cm");
    override_m = units::cm_to_m(it->second);
  }
  const auto g = godwin_odogherty(tool_case(treatment), soil_si(soil), override_m);
  DraftPrediction p;
  p.draft_kN = units::N_to_kN(g.draft_N);
  p.details = {
      {"failure_angle_deg", units::rad_to_deg(g.factors.beta_rad)},
      {"rupture_ratio_m", g.rupture_ratio},
      {"effective_width_cm", units::m_to_cm(g.effective_width_m)},
      {"N_gamma", g.factors.n_gamma},
      {"N_c", g.factors.n_c},
      {"N_q", g.factors.n_q},
      {"N_a", g.factors.n_a},
      {"N_inertia", g.inertia_factor},
      {"K_q", g.lateral.k_q},
      {"K_c", g.lateral.k_c},
      {"critical_depth_cm", units::m_to_cm(g.critical_depth_m)},
      {"crescent_kN", units::N_to_kN(g.crescent_draft_N)},
      {"inertia_kN", units::N_to_kN(g.inertia_draft_N)},
      {"lateral_kN", units::N_to_kN(g.lateral_draft_N)},
  };
  return p;
}

}  // namespace draftlab::models
