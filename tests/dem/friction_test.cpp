// Sliding and rolling friction against Newtonian mechanics.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support.hpp"

namespace draftlab::dem {
namespace {

using testing::make_system;
constexpr double kR = 0.004;
constexpr double kG = 9.81;

// Three spheres in an equilateral triangle lying flat: a clump that cannot roll, so on a slope it
// either sticks or slides (a single sphere would roll at any angle).
ClumpTemplate flat_triangle() {
  const double d = 2 * kR;  // touching spheres
  std::vector<ClumpSphere> s;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * std::numbers::pi * k / 3;
    s.push_back({Vec3(d / std::sqrt(3.0) * std::cos(a), d / std::sqrt(3.0) * std::sin(a), 0), kR});
  }
  return make_clump(s, testing::soil().density_kg_per_m3);
}

// Rests the clump on a floor under vertical gravity, then tilts gravity by theta (the same as
// tilting the floor) and returns the distance slid along the slope in `seconds`.
double slide_distance(double mu, double theta, double seconds) {
  auto t = make_system({.restitution = 0.2, .static_friction = mu, .rolling_friction = 0}, {0, 0, -kG});
  t.system.add_plane({{0, 0, 0}, {0, 0, 1}}, t.steel);
  const BodyId c = t.system.add_clump(flat_triangle(), {0, 0, kR}, Quat::Identity(), t.soil);
  t.system.set_time_step(0.2 * t.system.rayleigh_time_step());
  t.system.run(static_cast<long>(0.05 / t.system.time_step_s()));  // settle onto the floor
  t.system.set_gravity(kG * Vec3(std::sin(theta), 0, -std::cos(theta)));
  const double x0 = t.system.position(c).x();
  t.system.run(static_cast<long>(seconds / t.system.time_step_s()));
  return t.system.position(c).x() - x0;
}

// Coulomb: a block on a slope sticks while tan(theta) < mu_s and otherwise slides with
// a = g (sin theta - mu_s cos theta).
TEST(Friction, ClumpSticksBelowFrictionAngle) {
  const double mu = 0.4, theta = std::atan(mu) - 2 * std::numbers::pi / 180;
  // Elastic tangential creep of the Mindlin springs is micrometres; sliding 0.2 s would be centimetres.
  EXPECT_LT(std::abs(slide_distance(mu, theta, 0.2)), 1e-5);
}

TEST(Friction, ClumpSlidesAboveFrictionAngleWithCoulombAcceleration) {
  const double mu = 0.4, theta = std::atan(mu) + 3 * std::numbers::pi / 180, T = 0.2;
  const double a = kG * (std::sin(theta) - mu * std::cos(theta));
  EXPECT_NEAR(slide_distance(mu, theta, T), 0.5 * a * T * T, 0.02 * 0.5 * a * T * T);
}

// A sphere rolling without slip on a floor under a constant rolling torque mu_r Fn R: with
// I = 2/5 m R^2 the deceleration is a = mu_r g R^2 / (R^2 + I/m) = 5/7 mu_r g, so it stops after
// s = v0^2 / (2 a) = 7 v0^2 / (10 mu_r g). The epsd2 spring saturates at the same torque while rolling.
double rolling_distance(Rolling model, double mu_r, double v0) {
  auto t = make_system({.restitution = 0.2, .static_friction = 0.5, .rolling_friction = mu_r, .rolling = model},
                       {0, 0, -kG});
  t.system.add_plane({{0, 0, 0}, {0, 0, 1}}, t.steel);
  const BodyId b = t.system.add_sphere({0, 0, kR}, kR, t.soil);
  t.system.set_time_step(0.2 * t.system.rayleigh_time_step());
  t.system.run(static_cast<long>(0.02 / t.system.time_step_s()));  // rest on the floor
  // Roll: omega_y = v0 / R moves the contact point at zero speed.
  auto u = make_system({.restitution = 0.2, .static_friction = 0.5, .rolling_friction = mu_r, .rolling = model},
                       {0, 0, -kG});
  u.system.add_plane({{0, 0, 0}, {0, 0, 1}}, u.steel);
  const double z = t.system.position(b).z();
  const BodyId r = u.system.add_sphere({0, 0, z}, kR, u.soil, {v0, 0, 0}, {0, v0 / kR, 0});
  u.system.set_time_step(t.system.time_step_s());
  const double x0 = u.system.position(r).x();
  for (long i = 0; i < 2000000; ++i) {
    u.system.step();
    if (u.system.velocity(r).x() <= 0) break;
  }
  return u.system.position(r).x() - x0;
}

TEST(RollingFriction, ConstantTorqueStopsAtPredictedDistance) {
  const double mu_r = 0.06, v0 = 0.1;
  const double s = 7 * v0 * v0 / (10 * mu_r * kG);
  EXPECT_NEAR(rolling_distance(Rolling::constant_torque, mu_r, v0), s, 0.02 * s);
}

TEST(RollingFriction, Epsd2StopsAtPredictedDistance) {
  const double mu_r = 0.06, v0 = 0.1;
  const double s = 7 * v0 * v0 / (10 * mu_r * kG);
  EXPECT_NEAR(rolling_distance(Rolling::epsd2, mu_r, v0), s, 0.02 * s);
}

TEST(RollingFriction, WithoutRollingFrictionASphereKeepsRolling) {
  // Same set-up, mu_r = 0: pure rolling loses nothing (no slip, no torque).
  auto t = make_system({.restitution = 0.2, .static_friction = 0.5, .rolling_friction = 0}, {0, 0, -kG});
  t.system.add_plane({{0, 0, 0}, {0, 0, 1}}, t.steel);
  const double z = kR - 1.12e-6;  // near the static overlap, so the landing is gentle
  const BodyId r = t.system.add_sphere({0, 0, z}, kR, t.soil, {0.1, 0, 0}, {0, 0.1 / kR, 0});
  t.system.set_time_step(0.2 * t.system.rayleigh_time_step());
  t.system.run(5000);
  EXPECT_NEAR(t.system.velocity(r).x(), 0.1, 1e-3);
}

}  // namespace
}  // namespace draftlab::dem
