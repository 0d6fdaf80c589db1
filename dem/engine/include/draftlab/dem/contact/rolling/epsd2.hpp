#pragma once
// Rolling law: LIGGGHTS's rolling_friction epsd2 (Iwashita & Oda 1998): an elastic-plastic
// rolling spring without dashpot. The spring torque accumulates k_r (omega_rel minus its twist part) dt with
// k_r = k_t R*^2 (k_t the Mindlin tangential stiffness) and is capped at mu_r |Fn| R*.
// Returns the torque on i (j receives the opposite); roll is the stored torque (in/out).
#include <cmath>

#include "draftlab/dem/types.hpp"

namespace draftlab::dem::contact {

inline Vec3 epsd2_rolling_torque(Vec3& roll, const Vec3& n, const Vec3& omega_rel, double kt, double r_eff,
                                 double mu_r, double normal_force, double dt) {
  const Vec3 w_t = omega_rel - omega_rel.dot(n) * n;
  roll += (kt * r_eff * r_eff * dt) * w_t;
  const double limit = mu_r * std::abs(normal_force) * r_eff;
  const double m2 = roll.squaredNorm();
  if (m2 > limit * limit) roll *= limit / std::sqrt(m2);
  return -roll;
}

}  // namespace draftlab::dem::contact
