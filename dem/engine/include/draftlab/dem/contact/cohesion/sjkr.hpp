#pragma once
// Cohesion law: LIGGGHTS's simplified JKR ("cohesion sjkr"): an attraction F = k A while the
// surfaces overlap, k the cohesion energy density (J/m3), A the area of the intersection circle of the two spheres:
//   sphere-sphere A = pi/4 (d-Ri-Rj)(d+Ri-Rj)(d-Ri+Rj)(d+Ri+Rj) / d^2 (taken positive)
//   sphere-wall   A = pi (R^2 - (R-delta)^2)
// added to the normal law's force while the surfaces overlap (its reach is 0).
#include <numbers>

namespace draftlab::dem::contact {

inline double sjkr_area_spheres(double d, double ri, double rj) {
  return -std::numbers::pi / 4.0 * ((d - ri - rj) * (d + ri - rj) * (d - ri + rj) * (d + ri + rj)) / (d * d);
}

// The same with 1/d known (the force loop has it), saving a division.
inline double sjkr_area_spheres(double d, double inv_d, double ri, double rj) {
  return -std::numbers::pi / 4.0 * ((d - ri - rj) * (d + ri - rj) * (d - ri + rj) * (d + ri + rj)) * (inv_d * inv_d);
}

inline double sjkr_area_wall(double r, double delta) {
  const double h = r - delta;
  return std::numbers::pi * (r * r - h * h);
}

}  // namespace draftlab::dem::contact
