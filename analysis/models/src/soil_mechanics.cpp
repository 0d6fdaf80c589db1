#include "draftlab/models/soil_mechanics.hpp"

#include <algorithm>
#include <numbers>

#include "draftlab/core/error.hpp"
#include "draftlab/core/units.hpp"

namespace draftlab::models {

namespace {
double cot(double x) { return std::cos(x) / std::sin(x); }
}  // namespace

ToolCase tool_case(const Treatment& treatment) {
  return {units::cm_to_m(treatment.working_depth_cm()), units::cm_to_m(treatment.width_cm),
          units::deg_to_rad(treatment.rake_deg), units::kph_to_m_per_s(treatment.speed_kph)};
}

std::optional<SoilProblem> find_soil_problem(const Soil& soil) {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!(finite(soil.bulk_density_kg_per_m3) && soil.bulk_density_kg_per_m3 > 0.0 &&
        soil.bulk_density_kg_per_m3 < 3000.0))
    return SoilProblem{"bulk_density_kg_per_m3", "must be in (0, 3000) kg/m3"};
  if (!(finite(soil.cohesion_kPa) && soil.cohesion_kPa >= 0.0))
    return SoilProblem{"cohesion_kPa", "must be >= 0 kPa"};
  if (!(finite(soil.friction_angle_deg) && soil.friction_angle_deg >= 0.0 && soil.friction_angle_deg < 60.0))
    return SoilProblem{"friction_angle_deg", "must be in [0, 60) degrees"};
  const double delta = soil.soil_metal_friction_deg();
  if (!(finite(delta) && delta >= 0.0 && delta < 60.0))
    return SoilProblem{"soil_metal_friction_angle_deg", "must be in [0, 60) degrees"};
  if (!(finite(soil.adhesion_kPa) && soil.adhesion_kPa >= 0.0))
    return SoilProblem{"adhesion_kPa", "must be >= 0 kPa"};
  if (!(finite(soil.surcharge_kPa) && soil.surcharge_kPa >= 0.0))
    return SoilProblem{"surcharge_kPa", "must be >= 0 kPa"};
  if (soil.texture_class < 1 || soil.texture_class > 3)
    return SoilProblem{"texture_class", "must be 1 (fine), 2 (medium) or 3 (coarse), as in ASABE D497"};
  for (const auto& [name, value] : soil.extra)
    if (!finite(value)) return SoilProblem{"extra." + name, "must be a finite number"};
  return std::nullopt;
}

void validate_soil(const Soil& soil, const std::string& file) {
  if (auto p = find_soil_problem(soil)) throw InputError({file, std::nullopt, p->field}, p->why);
}

SoilSI soil_si(const Soil& soil) {
  validate_soil(soil);
  SoilSI s;
  s.density_kg_per_m3 = soil.bulk_density_kg_per_m3;
  s.unit_weight_N_per_m3 = soil.bulk_density_kg_per_m3 * units::kStandardGravity_m_per_s2;
  s.cohesion_Pa = soil.cohesion_kPa * 1000.0;
  s.phi_rad = units::deg_to_rad(soil.friction_angle_deg);
  s.delta_rad = units::deg_to_rad(soil.soil_metal_friction_deg());
  s.adhesion_Pa = soil.adhesion_kPa * 1000.0;
  s.surcharge_Pa = soil.surcharge_kPa * 1000.0;
  return s;
}

// Horizontal and vertical equilibrium of the wedge (McKyes 1985, eqs. 4.x): eliminating the
// soil reaction on the failure plane leaves each load divided by the same denominator.
WedgeFactors wedge_factors_2d(double alpha, double delta, double phi, double beta) {
  WedgeFactors f;
  f.beta_rad = beta;
  const double cot_bp = cot(beta + phi);
  f.denominator = std::cos(alpha + delta) + std::sin(alpha + delta) * cot_bp;
  const double length_ratio = cot(alpha) + cot(beta);  // r / d
  f.n_gamma = length_ratio / (2.0 * f.denominator);
  f.n_c = (1.0 + cot(beta) * cot_bp) / f.denominator;
  f.n_q = length_ratio / f.denominator;
  f.n_a = (1.0 - cot(alpha) * cot_bp) / f.denominator;
  return f;
}

// McKyes and Ali (1977): each side crescent is bounded in plan by a circular arc of radius r
// about the top corner of the tool face and reaches sideways as far as the tool tip, so
// cos(rho) = (d cot alpha) / r [derived here from that geometry; McKyes and Ali's own
// expression for rho was not found in the stored sources]. Its lateral reach is r sin(rho);
// the crescents add (r/w) sin(rho) to the surcharge and cohesion terms and, being pyramids over
// the triangle of area r^2 sin(rho) / 2, (2r/3w) sin(rho) to the weight term.
WedgeFactors mckyes_ali_factors(double alpha, double delta, double phi, double beta, double depth_m,
                                double width_m) {
  WedgeFactors f = wedge_factors_2d(alpha, delta, phi, beta);
  const double r = depth_m * (cot(alpha) + cot(beta));
  f.rupture_distance_m = r;
  f.crescent_angle_rad = std::acos(std::clamp(depth_m * cot(alpha) / r, -1.0, 1.0));
  const double spread = r / width_m * std::sin(f.crescent_angle_rad);
  f.n_gamma = r / (2.0 * depth_m) * (1.0 + 2.0 * spread / 3.0) / f.denominator;
  f.n_c = (1.0 + cot(beta) * cot(beta + phi)) * (1.0 + spread) / f.denominator;
  f.n_q = r / depth_m * (1.0 + spread) / f.denominator;
  // Adhesion acts on the tool face only, which the crescents do not touch.
  return f;
}

std::pair<double, double> admissible_beta(double alpha, double delta, double phi) {
  const double hi = std::min(std::numbers::pi / 2.0, std::numbers::pi - alpha - delta - phi);
  if (hi <= 1e-6)
    throw InputError({"", std::nullopt, "rake_deg"},
                     "rake + soil-tool friction + internal friction leave no admissible failure angle");
  const double margin = 1e-6;
  return {margin, hi - margin};
}

}  // namespace draftlab::models
