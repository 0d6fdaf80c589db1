#pragma once
// Composition of the sub-models for one contact, chosen per material pair (PairCoefficients):
//   normal      contact/normal/      hertz.hpp, jkr.hpp, eepa.hpp   (one per pair, NormalLaw)
//   tangential  contact/tangential/  mindlin.hpp                    (Coulomb cap on |Fn| or, for
//                                                                    JKR, on its Hertz part)
//   cohesion    contact/cohesion/    sjkr.hpp                       (optional, added to a Hertz normal)
//   rolling     contact/rolling/     constant_torque.hpp, epsd2.hpp (optional, Rolling)
// The same function serves sphere-sphere, sphere-wall and sphere-triangle contacts: the caller
// supplies the geometry, this returns the force on i and the extra (rolling) torques.
//
// A new law touches: its header under contact/<kind>/ (formulas, its reach if it holds beyond
// contact, its history if any) and its test under tests/dem/; then here, one case in evaluate()
// and in reach(); in material.hpp/.cpp, its enum value, its Interaction parameters, their check
// and their PairCoefficients; checkpoint.cpp's kMagic (Interaction is written as bytes). A law
// with per-contact memory beyond History's (shear, roll, touching, plastic) also adds a column in
// system_impl.hpp's HistoryColumns (every copy, saved history and checkpoint visits that list)
// and its pointer in History below.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "draftlab/dem/contact/cohesion/sjkr.hpp"
#include "draftlab/dem/contact/normal/eepa.hpp"
#include "draftlab/dem/contact/normal/hertz.hpp"
#include "draftlab/dem/contact/normal/jkr.hpp"
#include "draftlab/dem/contact/rolling/constant_torque.hpp"
#include "draftlab/dem/contact/rolling/epsd2.hpp"
#include "draftlab/dem/contact/tangential/mindlin.hpp"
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
  // The shapes, for the laws that need more than the overlap (SJKR's intersection area).
  bool wall;        // j is a plane or a triangle
  double radius_i;
  double radius_j;  // 0 for a wall
  double dist;      // centre distance (sphere-sphere only)
  double inv_dist;  // 1 / dist (sphere-sphere only)
};

// Per-contact memory carried from step to step.
struct History {
  Vec3* shear;
  Vec3* roll;
  std::uint8_t* touching;  // JKR: contact formed and not yet broken
  double* plastic;         // EEPA: the plastic overlap to the power n (m^n)
};

struct Result {
  Vec3 force_i = Vec3::Zero();   // force on i (j gets the opposite)
  Vec3 torque_i = Vec3::Zero();  // rolling torques (the tangential force's moment is added by the caller)
  Vec3 torque_j = Vec3::Zero();
  double normal_force = 0;       // signed, positive = repulsive
  double tangential_stiffness = 0;  // St, for the time step's stability (System::contact_time_step_s)
  bool active = false;
};

inline void forget(History& h) {
  h.shear->setZero();
  h.roll->setZero();
  *h.touching = 0;
  *h.plastic = 0;
}

// The largest gap (negative overlap) at which a contact of this pair still acts, for a sphere
// pair of effective radius r_eff (the sphere's radius for a wall): what the neighbour lists must
// reach beyond touching. Only JKR holds beyond touching.
inline double reach(const PairCoefficients& c, double r_eff) {
  return c.normal == NormalLaw::jkr ? jkr_reach(c.E_eff, r_eff, c.gamma) : 0.0;
}

// The SJKR intersection area of the contact (sphere-sphere or sphere-wall formula), overlap > 0.
inline double sjkr_area(const Geometry& g) {
  return g.wall ? sjkr_area_wall(g.radius_i, g.overlap) : sjkr_area_spheres(g.dist, g.inv_dist, g.radius_i, g.radius_j);
}

// Always inlined: it is the body of the force loop, and a call would pass the geometry and the
// result through memory.
[[gnu::always_inline]] inline Result evaluate(const PairCoefficients& c, const Geometry& g, History h, double dt) {
  Result out;
  double a = 0;           // contact radius
  double fn_elastic = 0;  // conservative normal force (Hertz or JKR; EEPA's hysteretic force)
  double fn_friction = 0; // the normal force the Coulomb and rolling limits see
  double sn_dashpot = 0;  // the stiffness the normal dashpot is taken at
  if (c.normal == NormalLaw::jkr) {
    if (g.overlap >= 0) *h.touching = 1;
    if (!*h.touching) {
      forget(h);
      return out;
    }
    const JkrState k = jkr_state(c.jkr_c, g.r_eff, c.gamma, g.overlap);
    if (!k.holds) {  // past the critical separation
      forget(h);
      return out;
    }
    a = k.a;
    // The dashpot's radius: JKR's a, or Hertz's sqrt(R* delta) (material.hpp).
    const double a_dashpot = c.jkr_dashpot_from_overlap ? std::sqrt(g.r_eff * std::max(g.overlap, 0.0)) : a;
    fn_elastic = k.force;
    fn_friction = k.hertz_force;  // EDEM: friction sees the repulsive part only
    sn_dashpot = hertz_normal_stiffness(c.E_eff, a_dashpot);
  } else {
    if (g.overlap <= 0) {
      forget(h);
      return out;
    }
    a = std::sqrt(g.r_eff * g.overlap);
    if (c.normal == NormalLaw::eepa) {
      const double k1 =
          c.eepa_k1 > 0 ? c.eepa_k1 : eepa_loading_stiffness_from_modulus(c.E_eff, g.r_eff, c.eepa_n_linear);
      const EepaForce e = eepa_force(k1, k1 * c.eepa_k2_over_k1, c.eepa_lambda_p, c.eepa_k_adh, c.eepa_f0,
                                     c.eepa_n_linear, c.eepa_chi_linear, g.overlap, *h.plastic);
      *h.plastic = e.delta_p_n;
      fn_elastic = e.force;
      sn_dashpot = eepa_loading_slope(k1, g.overlap, c.eepa_n_linear);
    } else {
      fn_elastic = hertz_elastic_force_at_overlap(c.E_eff, a, g.overlap);
      sn_dashpot = hertz_normal_stiffness(c.E_eff, a);
    }
  }
  out.active = true;
  const double vn = g.v_rel.dot(g.n);  // < 0 while approaching
  const Vec3 vt = g.v_rel - vn * g.n;
  const double St = mindlin_tangential_stiffness(c.G_eff, a);
  out.tangential_stiffness = St;
  const double cn = viscous_coefficient(c.damping, sn_dashpot, g.m_eff);
  double fn = fn_elastic - cn * vn;
  if (c.cohesion == Cohesion::sjkr) fn -= c.k_cohesion * sjkr_area(g);
  if (c.normal != NormalLaw::jkr) fn_friction = fn;  // LIGGGHTS: the total normal force
  out.normal_force = fn;
  // The tangential dashpot keeps Hertz-Mindlin's ratio to the normal one, sqrt(St / Sn).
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
