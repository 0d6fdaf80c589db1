// Static friction held over time: the Mindlin spring's history must survive everything the engine
// does between two steps (neighbour-list rebuilds, the reordering of spheres they bring, removals
// that shift the spheres, checkpoint copies), or a sustained tangential load slides when Coulomb
// says it sticks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <random>

#include "support.hpp"

namespace draftlab::dem {
namespace {

constexpr double kR = 0.004;
constexpr double kG = 9.81;

// A packing of frictional, cohesionless spheres (radii 0.8-1.2 R) settled in a box under gravity.
System settled_packing(double mu, double skin_m) {
  Settings st;
  st.threads = 1;
  st.skin_m = skin_m;
  System s(st);
  const int soil = s.add_material(testing::soil());
  const int steel = s.add_material(testing::steel());
  s.set_interaction(soil, soil, {.restitution = 0.2, .static_friction = mu, .rolling_friction = 0});
  s.set_interaction(soil, steel, {.restitution = 0.2, .static_friction = mu, .rolling_friction = 0});
  s.set_interaction(steel, steel, {});
  s.add_box({-0.03, -0.03, 0}, {0.03, 0.03, 0.3}, steel);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.0008, 0.0008);
  for (int k = 0; k < 160; ++k) {
    const int i = k % 5, j = (k / 5) % 5, layer = k / 25;
    s.add_sphere({-0.024 + 0.012 * i + jitter(rng), -0.024 + 0.012 * j + jitter(rng), 0.006 + 0.011 * layer},
                 kR * (0.8 + 0.4 * (k % 5) / 4.0), soil);
  }
  s.set_time_step(0.2 * s.rayleigh_time_step());
  s.run(static_cast<long>(0.25 / s.time_step_s()));
  return s;
}

std::map<BodyId, Vec3> forces(const System& s) {
  std::map<BodyId, Vec3> f;
  for (const BodyState& b : s.bodies()) f[b.id] = s.contact_force(b.id);
  return f;
}

// A rebuild reorders the spheres and lists the pairs anew; the history carried by the spheres'
// tags must give the same forces as lists that never changed (round-off aside: the sums run in
// another order).
TEST(FrictionHistory, ARebuildChangesNoContactForce) {
  const System packing = settled_packing(0.5, 0);
  const auto file = std::filesystem::path(DRAFTLAB_BINARY_DIR) / "tests" / "dem" / "friction_history.dlckpt";
  packing.write_checkpoint(file);
  System kept = System::read_checkpoint(file), rebuilt = System::read_checkpoint(file);
  rebuilt.request_rebuild();
  kept.run(1);
  rebuilt.run(1);
  ASSERT_EQ(rebuilt.neighbour_rebuilds(), kept.neighbour_rebuilds() + 1);
  const auto a = forces(kept), b = forces(rebuilt);
  double largest = 0;
  for (const auto& [id, f] : a) largest = std::max(largest, f.norm());
  ASSERT_GT(largest, 1e-3);  // the packing is loaded (a sphere weighs ~4e-3 N)
  for (const auto& [id, f] : a) EXPECT_LT((f - b.at(id)).norm(), 1e-9 * largest) << "body " << id;
}

// A sphere in a cage of six fixed ones (overlap delta each, friction 0.5, restitution 0.2) turning
// about a cage axis: four contacts load its rotation, a mode of w^2 = 4 St arm^2 / I and damping
// ratio zeta = 2 ct arm^2 / (I w), ct = 2 sqrt(5/6) |beta| sqrt(St m) (Hertz-Mindlin, fixed
// neighbours: m* = m). Velocity Verlet with the dashpot at the half-step velocity is stable for
// w dt < 2 (sqrt(1 + zeta^2) - zeta) (the recurrence x'' = (2 - a - b) x' - (1 - a) x, a = 2 zeta w dt,
// b = (w dt)^2, inside the unit circle: Jury's conditions). The engine's contact step must lie
// below that limit, and a step 30 % above the limit must spin the sphere up (the instability that
// made frictional lab samples as weak as frictionless ones), while one at the engine's step lets
// the spin die.
double cage_spin_after(double dt_over_engine_step, double& engine_step, double& exact_limit) {
  const double delta = 2e-4, mu = 0.5, e = 0.2;
  auto t = testing::make_system({.restitution = e, .static_friction = mu, .rolling_friction = 0});
  System& s = t.system;
  const BodyId centre = s.add_sphere({0, 0, 0}, kR, t.soil, Vec3::Zero(), {0, 0, 1.0});
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {-1.0, 1.0}) {
      Vec3 x = Vec3::Zero();
      x[axis] = side * (2 * kR - delta);
      s.set_prescribed_velocity(s.add_sphere(x, kR, t.soil), Vec3::Zero());
    }
  s.set_time_step(1e-7);
  s.step();  // the contacts' stiffness is known after a force pass
  engine_step = s.contact_time_step_s();
  const Material m = testing::soil();
  const double G_eff = m.shear_modulus_Pa / (2 * (2 - m.poisson_ratio));
  const double a = std::sqrt(kR / 2 * delta), St = 8 * G_eff * a;
  const double mass = m.density_kg_per_m3 * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR, I = 0.4 * mass * kR * kR;
  const double arm = kR - delta / 2;
  const double beta = std::abs(std::log(e) / std::sqrt(std::log(e) * std::log(e) + std::numbers::pi * std::numbers::pi));
  const double ct = 2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(St * mass);
  const double w = std::sqrt(4 * St * arm * arm / I), zeta = 2 * ct * arm * arm / (I * w);
  exact_limit = 2 * (std::sqrt(1 + zeta * zeta) - zeta) / w;
  s.set_time_step(dt_over_engine_step * engine_step);
  s.run(3000);
  return s.angular_velocity(centre).norm();
}

TEST(ContactTimeStep, BelowTheCagedSpheresStabilityLimit) {
  double engine_step = 0, limit = 0;
  cage_spin_after(1.0, engine_step, limit);
  EXPECT_LT(engine_step, limit);
  EXPECT_GT(engine_step, 0.8 * limit);  // conservative, not useless
}

TEST(ContactTimeStep, AtItTheSpinDiesAboveTheLimitItGrows) {
  double engine_step = 0, limit = 0;
  EXPECT_LT(cage_spin_after(1.0, engine_step, limit), 1e-6);  // from 1 rad/s
  const double above = 1.3 * limit / engine_step;
  EXPECT_GT(cage_spin_after(above, engine_step, limit), 10.0);
}

}  // namespace
}  // namespace draftlab::dem
