// Hertz-Mindlin normal contact against theory: restitution, Hertz contact time and peak force,
// energy conservation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support.hpp"

namespace draftlab::dem {
namespace {

using testing::make_system;

constexpr double kR = 0.004;  // thesis sphere radius (Table 5.6)

double sphere_mass(double r) { return testing::soil().density_kg_per_m3 * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// A sphere hits a steel floor at v0 without gravity; returns the rebound velocity ratio.
double wall_rebound(double e, double v0) {
  auto t = make_system({.restitution = e, .static_friction = 0, .rolling_friction = 0});
  const BodyId b = t.system.add_sphere({0, 0, kR + 1e-5}, kR, t.soil, {0, 0, -v0});
  t.system.add_plane({{0, 0, 0}, {0, 0, 1}}, t.steel);
  t.system.set_time_step(0.01 * t.system.rayleigh_time_step());
  bool touched = false;
  for (int i = 0; i < 200000; ++i) {
    t.system.step();
    if (t.system.surface_contact_count() > 0) touched = true;
    else if (touched) break;
  }
  EXPECT_TRUE(touched);
  return t.system.velocity(b).z() / v0;
}

// Two spheres approach head-on at +-v0/2; returns the ratio of separation to approach speed.
double pair_rebound(double e, double v0) {
  auto t = make_system({.restitution = e, .static_friction = 0, .rolling_friction = 0});
  const BodyId a = t.system.add_sphere({-kR - 1e-5, 0, 0}, kR, t.soil, {0.5 * v0, 0, 0});
  const BodyId b = t.system.add_sphere({kR + 1e-5, 0, 0}, kR, t.soil, {-0.5 * v0, 0, 0});
  t.system.set_time_step(0.01 * t.system.rayleigh_time_step());
  bool touched = false;
  for (int i = 0; i < 200000; ++i) {
    t.system.step();
    if (t.system.contact_count() > 0) touched = true;
    else if (touched) break;
  }
  EXPECT_TRUE(touched);
  return (t.system.velocity(b).x() - t.system.velocity(a).x()) / v0;
}

// Source: EDEM/LIGGGHTS damping 2 sqrt(5/6) beta sqrt(Sn m*), beta = ln e / sqrt(ln^2 e + pi^2),
// which for the Hertz spring gives a velocity-independent restitution equal to e (research/dem-anchors 2.1).
TEST(HertzMindlin, WallReboundRestitutionEqualsInput) {
  for (double e : {0.1, 0.2, 0.3, 0.5, 0.7, 0.9}) {
    const double measured = wall_rebound(e, 1.0);
    EXPECT_NEAR(measured, e, 0.01 * e) << "e = " << e;
  }
}

TEST(HertzMindlin, SphereReboundRestitutionEqualsInput) {
  for (double e : {0.1, 0.4, 0.9}) {
    const double measured = pair_rebound(e, 2.0);
    EXPECT_NEAR(measured, e, 0.01 * e) << "e = " << e;
  }
}

TEST(HertzMindlin, RestitutionDoesNotDependOnImpactSpeed) {
  // Same source: the Tsuji-type damping makes e independent of v0.
  EXPECT_NEAR(wall_rebound(0.3, 0.1), 0.3, 0.003);
  EXPECT_NEAR(wall_rebound(0.3, 3.0), 0.3, 0.003);
}

// Hertz (1882), elastic impact: delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),
// F_max = 4/3 E* sqrt(R*) delta_max^(3/2), t_c = 2 delta_max/v * integral_0^1 du/sqrt(1-u^(5/2))
// = (4/5) B(2/5, 1/2) delta_max / v = 2.9432 delta_max / v.
struct HertzPrediction {
  double duration_s, peak_force_N;
};
HertzPrediction hertz_impact(double E_eff, double r_eff, double m_eff, double v) {
  const double k = 4.0 / 3.0 * E_eff * std::sqrt(r_eff);
  const double delta = std::pow(5.0 * m_eff * v * v / (4.0 * k), 0.4);
  const double beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  return {0.8 * beta * delta / v, k * std::pow(delta, 1.5)};
}

TEST(HertzMindlin, WallImpactDurationAndPeakForceMatchHertz) {
  auto t = make_system({.restitution = 1.0, .static_friction = 0});
  const double v0 = 0.5;
  t.system.add_sphere({0, 0, kR + 1e-6}, kR, t.soil, {0, 0, -v0});
  const int floor = t.system.add_plane({{0, 0, 0}, {0, 0, 1}}, t.steel);
  const double dt = 0.005 * t.system.rayleigh_time_step();
  t.system.set_time_step(dt);
  int steps_in_contact = 0;
  double peak = 0;
  bool touched = false;
  for (int i = 0; i < 400000; ++i) {
    t.system.step();
    if (t.system.surface_contact_count() > 0) {
      touched = true;
      ++steps_in_contact;
      peak = std::max(peak, -t.system.surface_load(floor).force.z());  // the sphere pushes the floor down
    } else if (touched) {
      break;
    }
  }
  const double E_eff = t.system.coefficients(t.soil, t.steel).E_eff;
  const HertzPrediction h = hertz_impact(E_eff, kR, sphere_mass(kR), v0);
  EXPECT_NEAR(steps_in_contact * dt, h.duration_s, 0.02 * h.duration_s);
  EXPECT_NEAR(peak, h.peak_force_N, 0.02 * h.peak_force_N);
}

TEST(HertzMindlin, SpherePairImpactDurationAndPeakForceMatchHertz) {
  auto t = make_system({.restitution = 1.0, .static_friction = 0});
  const double v = 1.0;  // approach speed
  const BodyId a = t.system.add_sphere({-kR - 1e-6, 0, 0}, kR, t.soil, {0.5 * v, 0, 0});
  t.system.add_sphere({kR + 1e-6, 0, 0}, kR, t.soil, {-0.5 * v, 0, 0});
  const double dt = 0.005 * t.system.rayleigh_time_step();
  t.system.set_time_step(dt);
  int steps_in_contact = 0;
  double peak = 0;
  bool touched = false;
  for (int i = 0; i < 400000; ++i) {
    t.system.step();
    if (t.system.contact_count() > 0) {
      touched = true;
      ++steps_in_contact;
      peak = std::max(peak, std::abs(t.system.contact_force(a).x()));
    } else if (touched) {
      break;
    }
  }
  const double E_eff = t.system.coefficients(t.soil, t.soil).E_eff;
  const HertzPrediction h = hertz_impact(E_eff, kR / 2, sphere_mass(kR) / 2, v);
  EXPECT_NEAR(steps_in_contact * dt, h.duration_s, 0.02 * h.duration_s);
  EXPECT_NEAR(peak, h.peak_force_N, 0.02 * h.peak_force_N);
}

// Energy conservation of an elastic (e = 1), frictionless system: kinetic + gravitational +
// Hertz elastic energy is a constant of motion; velocity Verlet keeps it within 0.1 % over 1e5
// steps at 5 % of the Rayleigh step (each impact spans ~60 steps).
TEST(HertzMindlin, ElasticFrictionlessSystemConservesEnergy) {
  auto t = make_system({.restitution = 1.0, .static_friction = 0}, {0, 0, -9.81});
  t.system.add_box({-0.02, -0.02, 0}, {0.02, 0.02, 0.1}, t.steel, false);
  t.system.add_sphere({0, 0, 0.03}, kR, t.soil, {0.3, 0.1, 0});
  t.system.add_sphere({0.001, 0.0005, 0.05}, kR, t.soil, {-0.2, 0, 0});
  t.system.add_sphere({-0.01, 0.01, 0.02}, kR, t.soil, {0, -0.4, 0.2});
  t.system.set_time_step(0.05 * t.system.rayleigh_time_step());
  auto energy = [&] { return t.system.kinetic_energy_J() + t.system.potential_energy_J() + t.system.elastic_energy_J(); };
  t.system.step();
  const double e0 = energy();
  double worst = 0;
  std::size_t contacts_seen = 0;
  for (int i = 0; i < 1000; ++i) {
    t.system.run(100);
    contacts_seen += t.system.contact_count() + t.system.surface_contact_count();
    worst = std::max(worst, std::abs(energy() - e0) / e0);
  }
  EXPECT_GT(contacts_seen, 0u);
  EXPECT_LT(worst, 1e-3);
}

}  // namespace
}  // namespace draftlab::dem
