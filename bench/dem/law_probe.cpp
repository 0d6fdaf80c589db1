// The contact law's output over random geometries (JKR on soil-soil, soil-steel, the dashpot from
// the overlap), every figure printed in full: build it against two trees and compare, to tell a
// change of the law from a change of rounding (docs/studies/2026-12-22-jkr-solve.md). Columns:
// active, force_i xyz, torque_i xyz, normal force, tangential stiffness, shear history xy,
// touching, |Fn| + |F|, overlap / delta_c, |F|. From a tree's root, after a build:
//   g++ -std=c++20 -O2 -fno-math-errno -Idem/engine/include -Icore/include -I/usr/include/eigen3
//       bench/dem/law_probe.cpp dem/engine/src/material.cpp build/core/libdraftlab_core.a -o law_probe
//   ./law_probe > law.txt
#include <cstdio>
#include <random>

#include "draftlab/dem/contact/model.hpp"
#include "draftlab/dem/material.hpp"
using namespace draftlab::dem;
int main() {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  const Material soil{"soil", 1e7, 0.25, 1818}, steel{"steel", 7e10, 0.3, 7850};
  for (int m = 0; m < 4; ++m) {
    Interaction in{.restitution = 0.2,
                   .static_friction = 0.4,
                   .rolling_friction = 0.06,
                   .surface_energy_J_per_m2 = m == 3 ? 381.0 : 11.25 * (1 + m),
                   .rolling = Rolling::constant_torque,
                   .normal = NormalLaw::jkr};
    in.jkr_dashpot_from_overlap = m == 2;
    const PairCoefficients c = pair_coefficients(soil, m == 3 ? steel : soil, in);
    for (int i = 0; i < 20000; ++i) {
      contact::Geometry g;
      g.n = Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5).normalized();
      g.wall = i % 4 == 0;
      g.radius_i = 0.006 * (0.9 + 0.2 * U(rng));
      g.radius_j = g.wall ? 0 : 0.006 * (0.9 + 0.2 * U(rng));
      g.r_eff = g.wall ? g.radius_i : g.radius_i * g.radius_j / (g.radius_i + g.radius_j);
      const double dc = contact::jkr_overlap(c.E_eff, g.r_eff, c.gamma,
                                             contact::jkr_critical_contact_radius(c.E_eff, g.r_eff, c.gamma));
      g.overlap = dc * 1.02 + (0.03 * g.r_eff - dc * 1.02) * U(rng) * U(rng);
      g.m_eff = 1e-3;
      g.arm_i = g.radius_i - 0.5 * g.overlap;
      g.arm_j = g.wall ? 0 : g.radius_j - 0.5 * g.overlap;
      g.v_rel = Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5) * 0.1;
      g.omega_i = Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5) * 10;
      g.omega_j = Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5) * 10;
      g.dist = g.radius_i + g.radius_j - g.overlap;
      g.inv_dist = g.wall ? 0 : 1 / g.dist;
      Vec3 shear = Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5) * 1e-6, roll = Vec3::Zero();
      std::uint8_t touching = U(rng) < 0.8;
      double plastic = 0;
      contact::History h{&shear, &roll, &touching, &plastic};
      const contact::Result r = contact::evaluate(c, g, h, 5e-5);
      std::printf("%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %d %.17g %.17g %.17g\n",
                  r.active, r.force_i.x(), r.force_i.y(), r.force_i.z(), r.torque_i.x(), r.torque_i.y(),
                  r.torque_i.z(), r.normal_force, r.tangential_stiffness, shear.x(), shear.y(), touching,
                  std::abs(r.normal_force) + r.force_i.norm(), g.overlap / dc, r.force_i.norm());
    }
  }
}
