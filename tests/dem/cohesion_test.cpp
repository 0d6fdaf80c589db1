// JKR cohesion (EDEM's Hertz-Mindlin with JKR, stated pull-off) and LIGGGHTS's SJKR, against
// the JKR theory (Johnson, Kendall & Roberts 1971) and the SJKR definition.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "draftlab/core/error.hpp"
#include "draftlab/dem/contact/normal/jkr.hpp"
#include "draftlab/dem/contact/model.hpp"
#include "draftlab/dem/contact/cohesion/sjkr.hpp"
#include "support.hpp"

namespace draftlab::dem {
namespace {

using testing::make_system;
constexpr double kR = 0.004;
constexpr double kGamma = 5.0;  // thesis surface energy, J/m2 (Appendix C choice)

Interaction jkr(double e) {
  return {.restitution = e, .static_friction = 0.4, .rolling_friction = 0, .surface_energy_J_per_m2 = kGamma,
          .normal = NormalLaw::jkr};
}

// JKR is a normal law (NormalLaw::jkr), not a cohesion added to Hertz: its reach is the critical
// gap -delta_c, and a cohesion law beside it is refused.
TEST(Jkr, IsANormalLawWithItsOwnReach) {
  const Material soil{"soil", 1e7, 0.25, 1818};
  Interaction as_normal{.restitution = 0.3};
  as_normal.normal = NormalLaw::jkr;
  as_normal.surface_energy_J_per_m2 = kGamma;
  const PairCoefficients a = pair_coefficients(soil, soil, as_normal);
  EXPECT_EQ(a.normal, NormalLaw::jkr);
  EXPECT_EQ(a.cohesion, Cohesion::none);
  EXPECT_EQ(contact::reach(a, kR), -contact::jkr_critical_overlap(a.E_eff, kR, kGamma));
  EXPECT_GT(contact::reach(a, kR), 0.0);
  EXPECT_EQ(contact::reach(pair_coefficients(soil, soil, {}), kR), 0.0);  // Hertz acts only in contact
  as_normal.cohesion = Cohesion::sjkr;
  as_normal.cohesion_energy_density_J_per_m3 = 1e4;
  EXPECT_THROW(pair_coefficients(soil, soil, as_normal), InputError);
}

TEST(Jkr, ContactRadiusInvertsTheOverlapRelation) {
  // delta(a) = a^2/R - sqrt(2 pi gamma a / E*) must be inverted on the stable branch.
  const double E = 1.3333e7, R = 0.002;
  const double ac = contact::jkr_critical_contact_radius(E, R, kGamma);
  for (double a : {1.01 * ac, 2 * ac, 10 * ac, 100 * ac}) {
    const double d = contact::jkr_overlap(E, R, kGamma, a);
    EXPECT_NEAR(contact::jkr_contact_radius(E, R, kGamma, d), a, 1e-9 * a);
  }
  // The minimum of F(a) is the pull-off force -3/2 pi gamma R (JKR theory).
  double fmin = 0;
  for (double a = ac; a < 20 * ac; a += 1e-4 * ac) fmin = std::min(fmin, contact::jkr_force(E, R, kGamma, a));
  EXPECT_NEAR(fmin, -1.5 * std::numbers::pi * kGamma * R, 1e-6 * 1.5 * std::numbers::pi * kGamma * R);
}

// Two spheres pulled apart slowly (prescribed velocity, e = 1 so no dashpot): the most attractive
// force is the JKR pull-off 3/2 pi gamma R*, and the contact breaks at the critical separation.
TEST(Jkr, PullOffForceIsOnePointFivePiGammaR) {
  auto t = make_system(jkr(1.0));
  const double E = t.system.coefficients(t.soil, t.soil).E_eff, Rs = kR / 2;
  const double a0 = contact::jkr_equilibrium_contact_radius(E, Rs, kGamma);
  const double d0 = contact::jkr_overlap(E, Rs, kGamma, a0);
  const BodyId a = t.system.add_sphere({-kR + 0.5 * d0, 0, 0}, kR, t.soil);
  const BodyId b = t.system.add_sphere({kR - 0.5 * d0, 0, 0}, kR, t.soil);
  const double v = 1e-3;
  t.system.set_prescribed_velocity(a, {-0.5 * v, 0, 0});
  t.system.set_prescribed_velocity(b, {0.5 * v, 0, 0});
  t.system.set_time_step(0.05 * t.system.rayleigh_time_step());
  double fmin = 0, gap_at_break = 0;
  for (int i = 0; i < 20000; ++i) {
    t.system.step();
    if (t.system.contact_count() == 0) {
      gap_at_break = (t.system.position(b) - t.system.position(a)).norm() - 2 * kR;
      break;
    }
    fmin = std::min(fmin, t.system.contact_force(b).x());
  }
  const double pull_off = 1.5 * std::numbers::pi * kGamma * Rs;
  EXPECT_NEAR(-fmin, pull_off, 0.01 * pull_off);
  const double step_travel = v * t.system.time_step_s();
  EXPECT_NEAR(gap_at_break, -contact::jkr_critical_overlap(E, Rs, kGamma), 2 * step_travel);
}

// A cohesive pair brought just into contact (delta = 0) is pulled to the JKR equilibrium overlap
// (F(a0) = 0, a0^3 = 9 pi gamma R*^2 / (2 E*)) and stays there.
TEST(Jkr, PairAtRestSettlesAtEquilibriumOverlap) {
  auto t = make_system(jkr(0.3));
  const double E = t.system.coefficients(t.soil, t.soil).E_eff, Rs = kR / 2;
  const double d0 = contact::jkr_overlap(E, Rs, kGamma, contact::jkr_equilibrium_contact_radius(E, Rs, kGamma));
  const BodyId a = t.system.add_sphere({-kR, 0, 0}, kR, t.soil);
  const BodyId b = t.system.add_sphere({kR, 0, 0}, kR, t.soil);
  t.system.set_time_step(0.2 * t.system.rayleigh_time_step());
  t.system.run(20000);
  const double overlap = 2 * kR - (t.system.position(b) - t.system.position(a)).norm();
  EXPECT_NEAR(overlap, d0, 1e-3 * d0);
  EXPECT_LT(t.system.velocity(a).norm(), 1e-6);
  // Started at the equilibrium, it does not move at all.
  auto u = make_system(jkr(0.3));
  const BodyId c = u.system.add_sphere({-kR + 0.5 * d0, 0, 0}, kR, u.soil);
  const BodyId d = u.system.add_sphere({kR - 0.5 * d0, 0, 0}, kR, u.soil);
  u.system.set_time_step(0.2 * u.system.rayleigh_time_step());
  u.system.run(5000);
  EXPECT_NEAR(2 * kR - (u.system.position(d) - u.system.position(c)).norm(), d0, 1e-6 * d0);
}

TEST(Jkr, SeparatedSpheresDoNotAttract) {
  // JKR acts only once the surfaces have touched (EDEM: contact forms at delta = 0).
  auto t = make_system(jkr(0.3));
  const BodyId a = t.system.add_sphere({-kR - 2e-6, 0, 0}, kR, t.soil);
  t.system.add_sphere({kR + 2e-6, 0, 0}, kR, t.soil);
  t.system.set_time_step(0.2 * t.system.rayleigh_time_step());
  t.system.run(100);
  EXPECT_EQ(t.system.velocity(a).norm(), 0.0);
}

// LIGGGHTS sjkr: F = -k A with A the intersection circle of the two spheres. Static pair with
// prescribed positions: measured normal force = Hertz 4/3 E* sqrt(R*) delta^3/2 - k A.
TEST(Sjkr, ForceIsHertzMinusEnergyDensityTimesArea) {
  const double k = 5e4;
  auto t = make_system({.restitution = 0.5, .static_friction = 0.4, .cohesion = Cohesion::sjkr,
                        .cohesion_energy_density_J_per_m3 = k});
  const double delta = 2e-5, d = 2 * kR - delta;
  const BodyId a = t.system.add_sphere({-0.5 * d, 0, 0}, kR, t.soil);
  const BodyId b = t.system.add_sphere({0.5 * d, 0, 0}, kR, t.soil);
  t.system.set_prescribed_velocity(a, Vec3::Zero());
  t.system.set_prescribed_velocity(b, Vec3::Zero());
  t.system.set_time_step(0.2 * t.system.rayleigh_time_step());
  t.system.step();
  const double E = t.system.coefficients(t.soil, t.soil).E_eff, Rs = kR / 2;
  // Circle of intersection of equal spheres: radius^2 = R^2 - (d/2)^2.
  const double area = std::numbers::pi * (kR * kR - 0.25 * d * d);
  EXPECT_NEAR(contact::sjkr_area_spheres(d, kR, kR), area, 1e-9 * area);
  const double expected = 4.0 / 3.0 * E * std::sqrt(Rs) * std::pow(delta, 1.5) - k * area;
  EXPECT_NEAR(t.system.contact_force(b).x(), expected, 1e-9 * std::abs(expected));
}

}  // namespace
// A body's contact material changed in place (a layered bed's lower soil): two soil spheres
// just touching feel no force under Hertz (delta = 0); under JKR at delta = 0, a^3 = 2 pi gamma
// R*^2 / E*, so F = 4 E* a^3 / (3 R*) - sqrt(8 pi gamma E* a^3) = -4/3 pi gamma R* (attractive).
TEST(SetMaterial, ABodyTakesTheNewMaterialsLawAtTheNextStep) {
  auto [s, soil_id, steel_id] = make_system(Interaction{.restitution = 0.5, .static_friction = 0.4});
  const int sticky = s.add_material({"soil_layer", 1e7, 0.25, 1818});
  s.set_interaction(sticky, sticky, jkr(1.0));
  s.set_interaction(sticky, soil_id, jkr(1.0));
  s.set_interaction(sticky, steel_id, {});
  const BodyId a = s.add_sphere({0, 0, 0}, kR, soil_id);
  const BodyId b = s.add_sphere({2 * kR, 0, 0}, kR, soil_id);
  // A step short enough that the pull moves the spheres by a negligible overlap within it (the
  // force is taken after the step's drift: ~1e-7 of it at 1e-3 of the Rayleigh step).
  s.set_time_step(1e-3 * s.rayleigh_time_step());
  s.step();
  EXPECT_EQ(s.contact_force(a).x(), 0.0);  // Hertz at zero overlap
  EXPECT_EQ(s.set_material([&](const BodyState& x) { return x.id == b; }, sticky), 1u);
  s.step();
  const double pull_N = 4.0 / 3.0 * std::numbers::pi * kGamma * (kR / 2);
  EXPECT_NEAR(s.contact_force(a).x(), pull_N, 1e-6 * pull_N);  // pulled towards b: soil-layer pairs are JKR
  // Masses stay, so a material of another density is refused.
  const int heavy = s.add_material({"heavy", 1e7, 0.25, 2600});
  s.set_interaction(heavy, heavy, {});
  s.set_interaction(heavy, soil_id, {});
  s.set_interaction(heavy, sticky, {});
  s.set_interaction(heavy, steel_id, {});
  EXPECT_THROW(s.set_material([](const BodyState&) { return true; }, heavy), std::invalid_argument);
}

}  // namespace draftlab::dem

namespace draftlab::dem {

// The JKR dashpot's stiffness: from the JKR contact radius a by default, from the overlap with
// jkr_dashpot_from_overlap (Hertz-Mindlin's S_n = 2 E* sqrt(R* delta)). A pair approaching at
// 0.1 m/s at the zero-force contact radius of the fast soil: the normal force less its elastic
// part is the dashpot, 2 sqrt(5/6) |beta| sqrt(S_n m*) v (EDEM's Hertz-Mindlin damping).
TEST(Jkr, DashpotStiffnessFromTheContactRadiusOrTheOverlap) {
  const Material soil{"soil", 1e7, 0.25, 1818};
  Interaction in{.restitution = 0.2, .static_friction = 0.4, .surface_energy_J_per_m2 = 48.8,
                 .normal = NormalLaw::jkr};
  const double r_eff = 0.00625, m_eff = 0.0075, v = 0.1;
  for (bool from_overlap : {false, true}) {
    in.jkr_dashpot_from_overlap = from_overlap;
    const PairCoefficients c = pair_coefficients(soil, soil, in);
    const double a0 = contact::jkr_equilibrium_contact_radius(c.E_eff, r_eff, c.gamma);
    const double delta0 = contact::jkr_overlap(c.E_eff, r_eff, c.gamma, a0);
    ASSERT_GT(delta0, 0.0);
    Vec3 shear = Vec3::Zero(), roll = Vec3::Zero();
    std::uint8_t touching = 1;
    const contact::Geometry g{.n = Vec3::UnitZ(), .overlap = delta0, .r_eff = r_eff, .m_eff = m_eff,
                              .arm_i = 0.0125, .arm_j = 0.0125, .v_rel = Vec3(0, 0, -v),
                              .omega_i = Vec3::Zero(), .omega_j = Vec3::Zero(), .wall = false,
                              .radius_i = 0.0125, .radius_j = 0.0125, .dist = 0.025, .inv_dist = 40};
    double plastic = 0;
    const contact::Result r = contact::evaluate(c, g, {&shear, &roll, &touching, &plastic}, 1e-6);
    const double radius = from_overlap ? std::sqrt(r_eff * delta0) : a0;
    const double dashpot = 2 * std::sqrt(5.0 / 6.0) * std::abs(restitution_beta(0.2)) *
                           std::sqrt(2 * c.E_eff * radius * m_eff) * v;
    // The elastic part is zero at a0 (to rounding), so the whole normal force is the dashpot's.
    EXPECT_NEAR(r.normal_force, dashpot, 1e-6 * dashpot) << "from overlap " << from_overlap;
    if (!from_overlap) {
      // At the zero-force contact delta0 = a0^2 / (3 R*) (JKR), so a0 = sqrt(3 R* delta0): the
      // default damps 3^(1/4) times as hard as the overlap's stiffness would (material.hpp).
      EXPECT_NEAR(a0 / std::sqrt(r_eff * delta0), std::sqrt(3.0), 1e-9);
    }
  }
}

}  // namespace draftlab::dem
