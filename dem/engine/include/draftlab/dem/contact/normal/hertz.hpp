#pragma once
// Normal law: Hertz (no slip), as EDEM and LIGGGHTS define it (research/dem-anchors.md 2.1, 2.2):
//   Fn = 4/3 E* sqrt(R*) delta^3/2 = 4/3 E* a^3 / R*        with a = sqrt(R* delta)
//   Sn = 2 E* a,  Fn_d = -2 sqrt(5/6) beta sqrt(Sn m*) vn
// Written in terms of the contact radius a so that JKR can reuse the same stiffnesses. The contact
// exists while the surfaces overlap: its reach (largest gap it holds at) is 0.
#include <cmath>

namespace draftlab::dem::contact {

inline double hertz_elastic_force(double E_eff, double r_eff, double a) { return (4.0 / 3.0) * E_eff * a * a * a / r_eff; }
// The same for a Hertz contact, where a^2 = R* delta: 4/3 E* a delta, without a division.
inline double hertz_elastic_force_at_overlap(double E_eff, double a, double delta) { return (4.0 / 3.0) * E_eff * a * delta; }
inline double hertz_normal_stiffness(double E_eff, double a) { return 2.0 * E_eff * a; }

// Magnitude of the viscous coefficient 2 sqrt(5/6) |beta| sqrt(S m*), precomputed damping = 2 sqrt(5/6) |beta|.
inline double viscous_coefficient(double damping, double stiffness, double m_eff) {
  return damping * std::sqrt(stiffness * m_eff);
}

}  // namespace draftlab::dem::contact
