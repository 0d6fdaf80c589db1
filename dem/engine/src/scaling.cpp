#include "draftlab/dem/scaling.hpp"

#include <cmath>

#include "draftlab/core/error.hpp"

namespace draftlab::dem {

Interaction scale_interaction(const Interaction& in, double d0, double d) {
  if (!(d0 > 0) || !(d > 0) || !std::isfinite(d0) || !std::isfinite(d))
    throw InputError({.field = "particle_diameter_m"}, "particle diameters must be > 0 to scale an interaction");
  const double s = d / d0;
  Interaction out = in;
  out.surface_energy_J_per_m2 = in.surface_energy_J_per_m2 * s;
  EepaParameters& e = out.eepa;
  e.loading_stiffness = in.eepa.loading_stiffness * std::pow(s, 2.0 - in.eepa.exponent);
  e.adhesive_stiffness = in.eepa.adhesive_stiffness * std::pow(s, 2.0 - in.eepa.adhesion_exponent);
  e.constant_pull_off_N = in.eepa.constant_pull_off_N * s * s;
  return out;
}

}  // namespace draftlab::dem
