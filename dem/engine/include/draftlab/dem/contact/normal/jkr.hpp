#pragma once
// Normal law: JKR, which replaces Hertz (it is not a cohesion force added to it), as EDEM's
// "Hertz-Mindlin with JKR" describes it, with the surface energy gamma normalised so that the
// pull-off force is EDEM's stated F_pullout = -3/2 pi gamma R*:
//   F(a)     = 4 E* a^3 / (3 R*) - sqrt(8 pi gamma E*) a^3/2         (positive = repulsive)
//   delta(a) = a^2 / R* - sqrt(2 pi gamma a / E*)
// (EDEM's page prints the attraction as 4 sqrt(pi gamma E*) a^3/2 and delta with 4 pi gamma; that
// curve's minimum is -3 pi gamma R*, twice its own stated pull-off, so we keep the stated pull-off:
// the printed form corresponds to gamma = work of adhesion / 2.)
// The contact forms at delta = 0 and is kept while the gap is smaller than the critical separation,
// the end of the stable branch d delta/d a = 0: a_c^3 = pi gamma R*^2 / (8 E*), where the force is
// -5/9 of the pull-off (displacement-controlled JKR separation).
#include <algorithm>
#include <cmath>
#include <numbers>

namespace draftlab::dem::contact {

inline double jkr_attraction_coefficient(double E_eff, double gamma) {
  return std::sqrt(8.0 * std::numbers::pi * gamma * E_eff);
}

inline double jkr_force(double E_eff, double r_eff, double gamma, double a) {
  return (4.0 / 3.0) * E_eff * a * a * a / r_eff - jkr_attraction_coefficient(E_eff, gamma) * a * std::sqrt(a);
}

inline double jkr_overlap(double E_eff, double r_eff, double gamma, double a) {
  return a * a / r_eff - std::sqrt(2.0 * std::numbers::pi * gamma * a / E_eff);
}

inline double jkr_critical_contact_radius(double E_eff, double r_eff, double gamma) {
  return std::cbrt(std::numbers::pi * gamma * r_eff * r_eff / (8.0 * E_eff));
}

// Most negative overlap (largest gap) at which a JKR contact still holds.
inline double jkr_critical_overlap(double E_eff, double r_eff, double gamma) {
  return jkr_overlap(E_eff, r_eff, gamma, jkr_critical_contact_radius(E_eff, r_eff, gamma));
}

// Zero-force (equilibrium) contact radius a0^3 = 9 pi gamma R*^2 / (2 E*).
inline double jkr_equilibrium_contact_radius(double E_eff, double r_eff, double gamma) {
  return std::cbrt(9.0 * std::numbers::pi * gamma * r_eff * r_eff / (2.0 * E_eff));
}

// The law's reach: the largest gap (negative overlap) a formed contact holds at, -delta_c. It grows
// with R*, so the neighbour lists take it at the largest sphere.
inline double jkr_reach(double E_eff, double r_eff, double gamma) { return -jkr_critical_overlap(E_eff, r_eff, gamma); }

inline double jkr_pull_off_force(double r_eff, double gamma) { return 1.5 * std::numbers::pi * gamma * r_eff; }

// Contact radius on the stable branch for an overlap delta >= critical overlap. With a = x^2 the
// relation is the quartic x^4/R - c x - delta = 0 (c = sqrt(2 pi gamma / E*)), convex in x, so Newton
// from a start right of the root converges monotonically.
inline double jkr_contact_radius(double E_eff, double r_eff, double gamma, double delta) {
  const double c = std::sqrt(2.0 * std::numbers::pi * gamma / E_eff);
  double x = std::max(std::sqrt(std::sqrt(2.0 * r_eff * std::max(delta, 0.0))), std::cbrt(2.0 * c * r_eff));
  for (int it = 0; it < 50; ++it) {
    const double x3 = x * x * x;
    const double f = x3 * x / r_eff - c * x - delta;
    const double df = 4.0 * x3 / r_eff - c;
    const double step = f / df;
    x -= step;
    if (std::abs(step) <= 1e-15 * x) break;
  }
  return x * x;
}

}  // namespace draftlab::dem::contact
