#include "draftlab/dem/material.hpp"

#include <cmath>
#include <numbers>

#include "draftlab/core/error.hpp"

namespace draftlab::dem {
namespace {

void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw InputError({.field = field}, what);
}

void check_material(const Material& m) {
  require(m.shear_modulus_Pa > 0, "shear_modulus_Pa", "material '" + m.name + "': shear modulus must be > 0");
  require(m.poisson_ratio > -1 && m.poisson_ratio < 0.5, "poisson_ratio",
          "material '" + m.name + "': Poisson ratio must lie in (-1, 0.5)");
  require(m.density_kg_per_m3 > 0, "density_kg_per_m3", "material '" + m.name + "': density must be > 0");
}

}  // namespace

double restitution_beta(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

PairCoefficients pair_coefficients(const Material& a, const Material& b, const Interaction& in) {
  check_material(a);
  check_material(b);
  require(in.restitution > 0 && in.restitution <= 1, "restitution", "restitution must lie in (0, 1]");
  require(in.static_friction >= 0, "static_friction", "static friction must be >= 0");
  require(in.rolling_friction >= 0, "rolling_friction", "rolling friction must be >= 0");
  require(in.surface_energy_J_per_m2 >= 0, "surface_energy_J_per_m2", "surface energy must be >= 0");
  require(in.cohesion_energy_density_J_per_m3 >= 0, "cohesion_energy_density_J_per_m3",
          "cohesion energy density must be >= 0");
  PairCoefficients c;
  const double Ea = a.youngs_modulus_Pa(), Eb = b.youngs_modulus_Pa();
  c.E_eff = 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / Ea + (1 - b.poisson_ratio * b.poisson_ratio) / Eb);
  c.G_eff = 1.0 / ((2 - a.poisson_ratio) / a.shear_modulus_Pa + (2 - b.poisson_ratio) / b.shear_modulus_Pa);
  c.damping = 2.0 * std::sqrt(5.0 / 6.0) * std::abs(restitution_beta(in.restitution));
  c.tangential_ratio = std::sqrt(4.0 * c.G_eff / c.E_eff);
  c.mu_s = in.static_friction;
  c.mu_r = in.rolling_friction;
  c.cohesion = in.cohesion;
  c.gamma = in.surface_energy_J_per_m2;
  c.k_cohesion = in.cohesion_energy_density_J_per_m3;
  c.rolling = in.rolling_friction > 0 ? in.rolling : Rolling::none;
  c.jkr_dashpot_from_overlap = in.jkr_dashpot_from_overlap;
  if (c.cohesion == Cohesion::jkr && c.gamma == 0) c.cohesion = Cohesion::none;
  if (c.cohesion == Cohesion::sjkr && c.k_cohesion == 0) c.cohesion = Cohesion::none;
  return c;
}

double rayleigh_time_step(double radius_m, const Material& m) {
  return std::numbers::pi * radius_m * std::sqrt(m.density_kg_per_m3 / m.shear_modulus_Pa) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

}  // namespace draftlab::dem
