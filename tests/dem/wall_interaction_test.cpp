// Walls and meshes (a bin, a tine) take the interaction of their own material pair, not the
// soil's: friction, adhesion and the law are looked up per pair (System::set_interaction), and
// frictionless_wall() is a wall that only pushes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support.hpp"

namespace draftlab::dem {
namespace {

constexpr double kR = 0.004;

struct Bin {
  System system{Settings{.gravity = Vec3(0, 0, -9.81), .threads = 1}};
  int soil, steel, wall;
};

// Soil on soil: JKR and friction 0.5; soil on steel (the tine): friction 0.2, no adhesion; soil on
// the bin walls: frictionless and non-adhesive.
void interactions(Bin& b, const Interaction& soil_wall) {
  b.soil = b.system.add_material(testing::soil());
  b.steel = b.system.add_material(testing::steel());
  b.wall = b.system.add_material({"wall", 7e10, 0.3, 7850});
  Interaction soil_soil{.restitution = 0.3, .static_friction = 0.5, .rolling_friction = 0.05};
  soil_soil.normal = NormalLaw::jkr;
  soil_soil.surface_energy_J_per_m2 = 5;
  b.system.set_interaction(b.soil, b.soil, soil_soil);
  b.system.set_interaction(b.soil, b.steel, {.restitution = 0.5, .static_friction = 0.2});
  b.system.set_interaction(b.soil, b.wall, soil_wall);
  for (int m : {b.steel, b.wall})
    for (int k : {b.steel, b.wall}) b.system.set_interaction(m, k, {});
}

// A sphere sliding without spin on a mesh floor of steel slows at mu g with the soil-steel mu
// (0.2, not the soil's 0.5) while it slips (Coulomb; it slips until v = 5/7 v0, after
// 2 v0 / (7 mu g) = 73 ms here); one on a frictionless wall plane keeps its speed and spin.
TEST(WallInteraction, WallsAndMeshesUseTheirOwnFrictionNotTheSoils) {
  Bin b;
  interactions(b, frictionless_wall(0.5));
  b.system.add_plane({{0, 0, 0}, {0, 0, 1}}, b.wall, {}, "floor");
  TriangleMesh tray;
  tray.vertices = {{-1, 0.4, 0.3}, {1, 0.4, 0.3}, {1, 0.6, 0.3}, {-1, 0.6, 0.3}};
  tray.triangles = {{0, 1, 2}, {0, 2, 3}};
  b.system.add_mesh(tray, b.steel, {}, "tray");
  const double v0 = 0.5;
  const BodyId on_wall = b.system.add_sphere({0, 0, kR}, kR, b.soil, {v0, 0, 0});
  const BodyId on_steel = b.system.add_sphere({0, 0.5, 0.3 + kR}, kR, b.soil, {v0, 0, 0});
  b.system.set_time_step(0.1 * b.system.rayleigh_time_step());
  const double t = 0.03;
  b.system.run(static_cast<long>(t / b.system.time_step_s()));
  const double elapsed = b.system.time_s();
  EXPECT_GT(b.system.surface_contact_count(), 1u);  // both are on their floors
  const double slowed = v0 - b.system.velocity(on_steel).x();
  EXPECT_NEAR(slowed, 0.2 * 9.81 * elapsed, 0.03 * 0.2 * 9.81 * elapsed);
  EXPECT_NEAR(b.system.velocity(on_wall).x(), v0, 1e-12);
  EXPECT_LT(b.system.angular_velocity(on_wall).norm(), 1e-12);
  EXPECT_GT(b.system.angular_velocity(on_steel).norm(), 1.0);  // the tray's friction spins it up
}

// A sphere just touching a wall (overlap 1 nm, no gravity): with the soil's JKR as the soil-wall
// interaction it is pulled in (JKR attracts at touching); with frictionless_wall() the wall only
// pushes it away (Hertz), it is never pulled in.
TEST(WallInteraction, FrictionlessWallHoldsNoAdhesionThoughTheSoilIsCohesive) {
  for (bool smooth : {true, false}) {
    Bin b;
    Interaction sticky{.restitution = 0.3, .static_friction = 0.5};
    sticky.normal = NormalLaw::jkr;
    sticky.surface_energy_J_per_m2 = 5;
    interactions(b, smooth ? frictionless_wall() : sticky);
    b.system.set_gravity(Vec3::Zero());
    b.system.add_plane({{0, 0, 0}, {0, 0, 1}}, b.wall);
    const BodyId s = b.system.add_sphere({0, 0, kR - 1e-9}, kR, b.soil);
    b.system.set_time_step(0.1 * b.system.rayleigh_time_step());
    double lowest = 1;
    for (int k = 0; k < 200; ++k) {
      b.system.run(10);
      lowest = std::min(lowest, b.system.position(s).z());
    }
    if (smooth) {
      EXPECT_GE(lowest, kR - 1e-9);
      EXPECT_GT(b.system.velocity(s).z(), 0.0);
      EXPECT_EQ(b.system.surface_contact_count(), 0u);
    } else {
      // Pulled into the wall, towards JKR's zero-force overlap a0^2 / (3 R) = 1.0e-5 m here.
      EXPECT_LT(lowest, kR - 5e-6);
      EXPECT_EQ(b.system.surface_contact_count(), 1u);
    }
  }
}

TEST(WallInteraction, FrictionlessWallIsTheHertzLawAlone) {
  const PairCoefficients c = pair_coefficients(testing::soil(), testing::steel(), frictionless_wall(0.4));
  EXPECT_EQ(c.mu_s, 0.0);
  EXPECT_EQ(c.mu_r, 0.0);
  EXPECT_EQ(c.normal, NormalLaw::hertz);
  EXPECT_EQ(c.cohesion, Cohesion::none);
  EXPECT_EQ(c.rolling, Rolling::none);
  EXPECT_GT(c.damping, 0.0);  // e = 0.4 keeps its dashpot
}

}  // namespace
}  // namespace draftlab::dem
