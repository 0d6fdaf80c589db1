#pragma once
// Hertz-Mindlin (no slip), as EDEM and LIGGGHTS define it (research/dem-anchors.md 2.1, 2.2):
//   Fn = 4/3 E* sqrt(R*) delta^3/2 = 4/3 E* a^3 / R*        with a = sqrt(R* delta)
//   Sn = 2 E* a,  St = 8 G* a
//   Fn_d = -2 sqrt(5/6) beta sqrt(Sn m*) vn,  Ft_d = -2 sqrt(5/6) beta sqrt(St m*) vt
//   Ft = -St s (s: accumulated tangential displacement), |Ft| <= mu_s |Fn|
// Written in terms of the contact radius a so that JKR can reuse the same stiffnesses.
#include <cmath>

#include "draftlab/dem/types.hpp"

namespace draftlab::dem::contact {

inline double hertz_elastic_force(double E_eff, double r_eff, double a) { return (4.0 / 3.0) * E_eff * a * a * a / r_eff; }
// The same for a Hertz contact, where a^2 = R* delta: 4/3 E* a delta, without a division.
inline double hertz_elastic_force_at_overlap(double E_eff, double a, double delta) { return (4.0 / 3.0) * E_eff * a * delta; }
inline double hertz_normal_stiffness(double E_eff, double a) { return 2.0 * E_eff * a; }
inline double mindlin_tangential_stiffness(double G_eff, double a) { return 8.0 * G_eff * a; }

// Magnitude of the viscous coefficient 2 sqrt(5/6) |beta| sqrt(S m*), precomputed damping = 2 sqrt(5/6) |beta|.
inline double viscous_coefficient(double damping, double stiffness, double m_eff) {
  return damping * std::sqrt(stiffness * m_eff);
}

// Tangential force with history (LIGGGHTS tangential_model_history): the stored displacement is
// projected into the current tangent plane, incremented by vt dt, and limited by Coulomb; while
// sliding the dashpot is off and the spring holds exactly the friction force.
// shear: history (in/out); vt: tangential relative velocity of i w.r.t. j; returns force on i.
inline Vec3 mindlin_tangential_force(Vec3& shear, const Vec3& n, const Vec3& vt, double St, double ct,
                                     double friction_limit, double dt) {
  shear -= shear.dot(n) * n;
  shear += vt * dt;
  const Vec3 spring = -St * shear;
  const double spring2 = spring.squaredNorm();
  if (spring2 > friction_limit * friction_limit) {
    const Vec3 f = spring * (friction_limit / std::sqrt(spring2));
    shear = -f / St;
    return f;
  }
  return spring - ct * vt;
}

}  // namespace draftlab::dem::contact
