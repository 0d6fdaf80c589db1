#pragma once
// Composition of the sub-models for one contact, chosen per material pair: Hertz-Mindlin normal
// and tangential, optional cohesion (JKR or SJKR) and optional rolling friction (constant torque or
// epsd2). The same function serves sphere-sphere, sphere-wall and sphere-triangle contacts: the
// caller supplies the geometry, this returns the force on i and the extra (rolling) torques.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "draftlab/dem/contact/hertz_mindlin.hpp"
#include "draftlab/dem/contact/jkr.hpp"
#include "draftlab/dem/contact/rolling_constant_torque.hpp"
#include "draftlab/dem/contact/rolling_epsd2.hpp"
#include "draftlab/dem/contact/sjkr.hpp"
#include "draftlab/dem/material.hpp"

namespace draftlab::dem::contact {

struct Geometry {
  Vec3 n;           // unit normal pointing from j (or the wall) towards i
  double overlap;   // delta: > 0 when the surfaces overlap
  double r_eff;     // R*
  double m_eff;     // m*
  double arm_i;     // sphere centre of i to the contact point
  double arm_j;     // same for j (0 for a wall)
  Vec3 v_rel;       // velocity of i's material point at the contact minus j's
  Vec3 omega_i;
  Vec3 omega_j;
  double sjkr_area; // contact area for SJKR, computed by the caller (sphere or wall formula)
};

// Per-contact memory carried from step to step.
struct History {
  Vec3* shear;
  Vec3* roll;
  std::uint8_t* touching;  // JKR: contact formed and not yet broken
};

struct Result {
  Vec3 force_i = Vec3::Zero();   // force on i (j gets the opposite)
  Vec3 torque_i = Vec3::Zero();  // rolling torques (the tangential force's moment is added by the caller)
  Vec3 torque_j = Vec3::Zero();
  double normal_force = 0;       // signed, positive = repulsive
  bool active = false;
};

inline void forget(History& h) {
  h.shear->setZero();
  h.roll->setZero();
  *h.touching = 0;
}

// Always inlined: it is the body of the force loop, and a call would pass the geometry and the
// result through memory.
[[gnu::always_inline]] inline Result evaluate(const PairCoefficients& c, const Geometry& g, History h, double dt) {
  Result out;
  double a = 0;           // contact radius
  double a_dashpot = 0;   // the radius the dashpots' stiffness is taken at
  double fn_elastic = 0;  // conservative normal force (Hertz or JKR)
  double fn_friction = 0; // the normal force the Coulomb and rolling limits see
  if (c.cohesion == Cohesion::jkr) {
    const double delta_c = jkr_critical_overlap(c.E_eff, g.r_eff, c.gamma);
    if (g.overlap >= 0) *h.touching = 1;
    if (!*h.touching || g.overlap < delta_c) {
      forget(h);
      return out;
    }
    a = jkr_contact_radius(c.E_eff, g.r_eff, c.gamma, g.overlap);
    fn_elastic = jkr_force(c.E_eff, g.r_eff, c.gamma, a);
    fn_friction = hertz_elastic_force(c.E_eff, g.r_eff, a);  // EDEM: friction sees the repulsive part only
    a_dashpot = c.jkr_dashpot_from_overlap ? std::sqrt(g.r_eff * std::max(g.overlap, 0.0)) : a;
  } else {
    if (g.overlap <= 0) {
      forget(h);
      return out;
    }
    a = std::sqrt(g.r_eff * g.overlap);
    a_dashpot = a;
    fn_elastic = hertz_elastic_force_at_overlap(c.E_eff, a, g.overlap);
  }
  out.active = true;
  const double vn = g.v_rel.dot(g.n);  // < 0 while approaching
  const Vec3 vt = g.v_rel - vn * g.n;
  const double St = mindlin_tangential_stiffness(c.G_eff, a);
  const double cn = viscous_coefficient(c.damping, hertz_normal_stiffness(c.E_eff, a_dashpot), g.m_eff);
  double fn = fn_elastic - cn * vn;
  if (c.cohesion == Cohesion::sjkr) fn -= c.k_cohesion * g.sjkr_area;
  if (c.cohesion != Cohesion::jkr) fn_friction = fn;  // LIGGGHTS: the total normal force
  out.normal_force = fn;
  const Vec3 ft = mindlin_tangential_force(*h.shear, g.n, vt, St, cn * c.tangential_ratio,
                                           c.mu_s * std::abs(fn_friction), dt);
  out.force_i = fn * g.n + ft;
  switch (c.rolling) {
    case Rolling::none:
      break;
    case Rolling::constant_torque: {
      const double fr = std::max(fn_elastic, 0.0);
      out.torque_i = constant_rolling_torque(c.mu_r, fr, g.arm_i, g.omega_i);
      out.torque_j = constant_rolling_torque(c.mu_r, fr, g.arm_j, g.omega_j);
      break;
    }
    case Rolling::epsd2: {
      out.torque_i = epsd2_rolling_torque(*h.roll, g.n, g.omega_i - g.omega_j, St, g.r_eff, c.mu_r, fn_friction, dt);
      out.torque_j = -out.torque_i;
      break;
    }
  }
  return out;
}

}  // namespace draftlab::dem::contact
