#pragma once
// Tangential law: Mindlin (no slip) with a Coulomb cap, as EDEM and LIGGGHTS define it
// (research/dem-anchors.md 2.1, 2.2):
//   St = 8 G* a,  Ft_d = -2 sqrt(5/6) beta sqrt(St m*) vt
//   Ft = -St s (s: accumulated tangential displacement), |Ft| <= mu_s |Fn|
// a: the contact radius the normal law reports.
#include <cmath>

#include "draftlab/dem/types.hpp"

namespace draftlab::dem::contact {

inline double mindlin_tangential_stiffness(double G_eff, double a) { return 8.0 * G_eff * a; }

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
