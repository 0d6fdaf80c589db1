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
  const EepaParameters& ep = in.eepa;
  if (in.normal == NormalLaw::eepa) {
    require(ep.loading_stiffness >= 0, "eepa.loading_stiffness", "EEPA loading stiffness must be >= 0");
    require(ep.plasticity_ratio >= 0 && ep.plasticity_ratio < 1, "eepa.plasticity_ratio",
            "EEPA plasticity ratio must lie in [0, 1)");
    require(ep.adhesive_stiffness >= 0, "eepa.adhesive_stiffness", "EEPA adhesive stiffness must be >= 0");
    require(ep.constant_pull_off_N >= 0, "eepa.constant_pull_off_N", "EEPA constant pull-off force must be >= 0");
    require(ep.exponent == 1 || ep.exponent == 1.5, "eepa.exponent", "EEPA exponent n must be 1 or 1.5");
    require(ep.adhesion_exponent == 1 || ep.adhesion_exponent == 1.5, "eepa.adhesion_exponent",
            "EEPA adhesion exponent chi must be 1 or 1.5");
    require(in.cohesion == Cohesion::none, "cohesion", "EEPA carries its own adhesion: set no cohesion law beside it");
  }
  require(!(in.normal == NormalLaw::jkr && in.cohesion == Cohesion::sjkr), "cohesion",
          "JKR carries its own adhesion: set no cohesion law beside it");
  PairCoefficients c;
  const double Ea = a.youngs_modulus_Pa(), Eb = b.youngs_modulus_Pa();
  c.E_eff = 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / Ea + (1 - b.poisson_ratio * b.poisson_ratio) / Eb);
  c.G_eff = 1.0 / ((2 - a.poisson_ratio) / a.shear_modulus_Pa + (2 - b.poisson_ratio) / b.shear_modulus_Pa);
  c.damping = 2.0 * std::sqrt(5.0 / 6.0) * std::abs(restitution_beta(in.restitution));
  c.tangential_ratio = std::sqrt(4.0 * c.G_eff / c.E_eff);
  c.mu_s = in.static_friction;
  c.mu_r = in.rolling_friction;
  c.normal = in.normal;
  c.cohesion = in.cohesion;
  c.gamma = in.surface_energy_J_per_m2;
  c.k_cohesion = in.cohesion_energy_density_J_per_m3;
  c.rolling = in.rolling_friction > 0 ? in.rolling : Rolling::none;
  c.jkr_dashpot_from_overlap = in.jkr_dashpot_from_overlap;
  if (c.normal == NormalLaw::jkr && c.gamma == 0) c.normal = NormalLaw::hertz;
  if (c.normal == NormalLaw::jkr) c.jkr_c = std::sqrt(2.0 * std::numbers::pi * c.gamma / c.E_eff);
  if (c.cohesion == Cohesion::sjkr && c.k_cohesion == 0) c.cohesion = Cohesion::none;
  if (c.normal == NormalLaw::eepa) {
    c.eepa_k1 = ep.loading_stiffness;
    c.eepa_lambda_p = ep.plasticity_ratio;
    c.eepa_k2_over_k1 = 1.0 / (1.0 - ep.plasticity_ratio);
    c.eepa_k_adh = ep.adhesive_stiffness;
    c.eepa_f0 = ep.constant_pull_off_N;
    c.eepa_n_linear = ep.exponent == 1;
    c.eepa_chi_linear = ep.adhesion_exponent == 1;
  }
  return c;
}

Interaction frictionless_wall(double restitution) {
  Interaction in;
  in.restitution = restitution;
  in.static_friction = 0;
  in.rolling_friction = 0;
  in.rolling = Rolling::none;
  return in;
}

double rayleigh_time_step(double radius_m, const Material& m) {
  return std::numbers::pi * radius_m * std::sqrt(m.density_kg_per_m3 / m.shear_modulus_Pa) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

}  // namespace draftlab::dem
