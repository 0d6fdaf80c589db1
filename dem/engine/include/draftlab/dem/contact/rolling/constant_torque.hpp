#pragma once
// Rolling law: EDEM's standard rolling friction (Sakaguchi et al. 1993): a constant torque
// against each body's own rotation, tau_i = -mu_r Fn R_i omega_i/|omega_i|, R_i the distance from the sphere centre to
// the contact point. Below a tiny rate the direction is undefined and no torque is applied.
#include "draftlab/dem/types.hpp"

namespace draftlab::dem::contact {

inline Vec3 constant_rolling_torque(double mu_r, double normal_force, double arm, const Vec3& omega) {
  const double w = omega.norm();
  if (w < 1e-12 || normal_force <= 0) return Vec3::Zero();
  return omega * (-mu_r * normal_force * arm / w);
}

}  // namespace draftlab::dem::contact
