// Rigid clumps: mass properties against the analytic composite body; torque-free rotation
// against Euler's solution for a symmetric top.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "draftlab/core/error.hpp"
#include "support.hpp"

namespace draftlab::dem {
namespace {

constexpr double kR = 0.004;
constexpr double kRho = 1818;
const double kM = kRho * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;  // one sphere

Vec3 sorted(Vec3 v) {
  std::sort(v.data(), v.data() + 3);
  return v;
}

// Parallel axis theorem: three spheres on the x axis at -d, 0, d:
// I_xx = 3 (2/5 m r^2), I_yy = I_zz = 3 (2/5 m r^2) + 2 m d^2.
TEST(Clump, ThreeSpheresInALineHaveAnalyticInertia) {
  const double d = 2 * kR;
  const ClumpTemplate c = make_clump({{{-d, 0, 0}, kR}, {{0, 0, 0}, kR}, {{d, 0, 0}, kR}}, kRho);
  EXPECT_NEAR(c.mass_kg, 3 * kM, 1e-12 * kM);
  EXPECT_NEAR(c.centre_of_mass.norm(), 0.0, 1e-15);
  const double own = 3 * 0.4 * kM * kR * kR;
  const Vec3 expected = sorted(Vec3(own, own + 2 * kM * d * d, own + 2 * kM * d * d));
  EXPECT_TRUE(c.principal_inertia.isApprox(expected, 1e-10)) << c.principal_inertia.transpose();
}

// Equilateral triangle of side d, spheres at distance d/sqrt(3) from the centre:
// I_zz = 3 (2/5 m r^2) + m d^2, I_xx = I_yy = 3 (2/5 m r^2) + m d^2 / 2 (perpendicular axes).
TEST(Clump, EquilateralTriangleHasAnalyticInertiaAndCentre) {
  const double d = 1.5 * kR;  // overlapping spheres: the composite body counts each whole
  std::vector<ClumpSphere> s;
  const Vec3 shift(0.01, -0.02, 0.003);
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * std::numbers::pi * k / 3 + 0.3;
    s.push_back({shift + Vec3(d / std::sqrt(3.0) * std::cos(a), d / std::sqrt(3.0) * std::sin(a), 0), kR});
  }
  const ClumpTemplate c = make_clump(s, kRho);
  EXPECT_TRUE(c.centre_of_mass.isApprox(shift, 1e-12));
  const double own = 3 * 0.4 * kM * kR * kR;
  const Vec3 expected(own + 0.5 * kM * d * d, own + 0.5 * kM * d * d, own + kM * d * d);
  EXPECT_TRUE(c.principal_inertia.isApprox(expected, 1e-10)) << c.principal_inertia.transpose();
  // The spheres sit at d/sqrt(3) from the centre of mass in the principal frame.
  for (const auto& sp : c.spheres) EXPECT_NEAR(sp.position.norm(), d / std::sqrt(3.0), 1e-15);
}

// Union volume of two overlapping equal spheres: 2 V - lens, lens = pi (4r + d)(2r - d)^2 / 12.
TEST(Clump, UnionVolumeOfOverlappingSpheresMatchesLensFormula) {
  const double d = kR;
  const ClumpTemplate c = make_clump({{{0, 0, 0}, kR}, {{d, 0, 0}, kR}}, kRho, ClumpMass::union_volume);
  const double v = 2 * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR -
                   std::numbers::pi * (4 * kR + d) * (2 * kR - d) * (2 * kR - d) / 12;
  EXPECT_NEAR(c.volume_m3, v, 0.005 * v);
  EXPECT_NEAR(c.mass_kg, kRho * v, 0.005 * kRho * v);
  EXPECT_NEAR(c.centre_of_mass.x(), d / 2, 1e-3 * kR);
}

TEST(Clump, RejectsEmptyOrInvalidSpheres) {
  EXPECT_THROW(make_clump({}, kRho), InputError);
  EXPECT_THROW(make_clump({{{0, 0, 0}, -1}}, kRho), InputError);
  EXPECT_THROW(make_clump({{{0, 0, 0}, kR}}, 0), InputError);
}

// Torque-free symmetric top (I1 = I2 = I, I3): the angular momentum L is constant, the symmetry
// axis keeps its angle to L and precesses about L at the rate |L| / I (Landau & Lifshitz, Mechanics 33).
TEST(Clump, FreeRotationConservesAngularMomentumAndPrecessesAsEulerPredicts) {
  auto t = testing::make_system({.restitution = 0.5, .static_friction = 0.5});
  const double d = 2 * kR;
  std::vector<ClumpSphere> s;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * std::numbers::pi * k / 3;
    s.push_back({Vec3(d / std::sqrt(3.0) * std::cos(a), d / std::sqrt(3.0) * std::sin(a), 0), kR});
  }
  const ClumpTemplate c = make_clump(s, kRho);
  const double I = c.principal_inertia.x(), I3 = c.principal_inertia.z();
  ASSERT_NEAR(c.principal_inertia.y(), I, 1e-12 * I);
  const Quat q0 = c.principal_frame;
  const Vec3 w0(20.0, 0.0, 35.0);  // rad/s in the world, body z is the symmetry axis at q0
  const BodyId b = t.system.add_clump(c, Vec3::Zero(), q0, t.soil, Vec3::Zero(), q0 * w0);
  t.system.set_time_step(0.2 * t.system.rayleigh_time_step());
  auto L_of = [&] {
    const Mat3 R = t.system.orientation(b).toRotationMatrix();
    return Vec3(R * c.principal_inertia.asDiagonal() * R.transpose() * t.system.angular_velocity(b));
  };
  const Vec3 L0 = L_of();
  const double E0 = t.system.kinetic_energy_J();
  const Vec3 axis0 = q0 * Vec3::UnitZ();
  const Vec3 Lhat = L0.normalized();
  const double T = 0.1;
  t.system.run(static_cast<long>(std::round(T / t.system.time_step_s())));
  const double elapsed = t.system.time_s();
  EXPECT_TRUE(L_of().isApprox(L0, 1e-10));
  EXPECT_NEAR(t.system.kinetic_energy_J(), E0, 1e-6 * E0);
  const Vec3 axis = t.system.orientation(b) * Vec3::UnitZ();
  EXPECT_NEAR(axis.dot(Lhat), axis0.dot(Lhat), 1e-6);
  // Precession angle of the axis about L.
  auto perp = [&](const Vec3& v) { return Vec3(v - v.dot(Lhat) * Lhat).normalized(); };
  const Vec3 p0 = perp(axis0), p1 = perp(axis);
  const double angle = std::atan2(Lhat.dot(p0.cross(p1)), p0.dot(p1));
  const double expected = std::remainder(L0.norm() / I * elapsed, 2 * std::numbers::pi);
  EXPECT_NEAR(angle, expected, 1e-3);
  (void)I3;
}

}  // namespace
}  // namespace draftlab::dem
